"""Tests of loopsqueal._jit: numba's cache used where it can be, compilation without it where not, and
interrupts raised as themselves."""

from __future__ import annotations

import signal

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


def _mask_now():
    return signal.pthread_sigmask(signal.SIG_BLOCK, [])


@pytest.mark.skipif(not hasattr(signal, "pthread_sigmask"), reason="no signal masks here")
def test_signals_are_held_only_where_a_python_handler_could_raise(monkeypatch):
    """Held under the command's handlers (Python's own SIGINT handler raises KeyboardInterrupt); not
    in a study's worker, which ignores SIGINT and leaves SIGTERM at its default: there no handler can
    run in Python, and the two mask changes (~3 us) are skipped. Reference: the thread's own mask."""
    old = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        held = _jit.call_compiled(_mask_now)
        assert {signal.SIGINT, signal.SIGTERM} <= held
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        assert not {signal.SIGINT, signal.SIGTERM} & _jit.call_compiled(_mask_now)
        signal.signal(signal.SIGTERM, lambda *a: None)
        assert {signal.SIGINT, signal.SIGTERM} <= _jit.call_compiled(_mask_now)
        assert not {signal.SIGINT, signal.SIGTERM} & _mask_now()  # released after the call
    finally:
        for s, h in old.items():
            signal.signal(s, h)
