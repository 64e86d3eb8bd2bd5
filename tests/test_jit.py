"""Tests of loopsqueal._jit: numba's cache used where it can be, compilation without it where not, and
interrupts raised as themselves."""

from __future__ import annotations

import numba
import pytest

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


@pytest.mark.parametrize("interrupt", [KeyboardInterrupt("SIGTERM"), SystemExit(143)])
def test_an_interrupt_during_a_compiled_call_is_raised_as_itself(interrupt):
    """What CPython raises when a signal's handler ran while numba boxed a result -- a SystemError whose
    cause is the interrupt -- comes out as the interrupt; any other SystemError is left alone."""

    def boxed_with_interrupt():
        try:
            raise interrupt
        except BaseException as cause:
            raise SystemError("CPUDispatcher(f) returned a result with an exception set") from cause

    with pytest.raises(type(interrupt)) as caught:
        _jit.call_compiled(boxed_with_interrupt)
    assert caught.value is interrupt

    def other():
        raise SystemError("another")

    with pytest.raises(SystemError, match="another"):
        _jit.call_compiled(other)
    assert _jit.call_compiled(_jit.cached_njit(_add), 1, 2) == 3
