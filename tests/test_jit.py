"""Tests of loopsqueal._jit: numba's cache used where it can be, compilation without it where not."""

from __future__ import annotations

import numba

from loopsqueal import _jit


def _add(x, y):
    return x + y


def test_cached_where_possible_and_compiled_without_a_cache_directory(monkeypatch):
    """With a writable cache the dispatcher caches; where numba finds no cache directory (it raises
    at decoration, as for a read-only install without a user cache) the function still compiles."""
    cached = _jit.cached_njit(_add)
    assert cached(2, 3) == 5 and cached._cache.__class__.__name__ != "NullCache"
    real = numba.njit

    def no_locator(*args, **kwargs):
        if kwargs.get("cache"):
            raise RuntimeError("cannot cache function '_add': no locator available for file 'x.py'")
        return real(*args, **kwargs)

    monkeypatch.setattr(_jit, "njit", no_locator)
    plain = _jit.cached_njit(_add)
    assert plain(2, 3) == 5 and plain._cache.__class__.__name__ == "NullCache"
