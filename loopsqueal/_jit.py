"""Internal: numba's ``njit`` with its on-disk cache where it can be, and compiled calls that Ctrl-C or
SIGTERM interrupt cleanly.

* numba caches compiled code beside the module or, where that is read-only, in the user's cache
  directory; where neither can be written its ``cache=True`` raises at decoration.
  :func:`cached_njit` then compiles at first use in every process instead of failing. Every compiled
  function of the package is made by it (the time domain's step, the frequency criteria's kernels).
* A signal that arrives while a compiled function runs has its Python handler run when numba boxes
  the result (the command line turns SIGTERM and Ctrl-C into ``KeyboardInterrupt``): CPython then
  reports ``SystemError: CPUDispatcher(...) returned a result with an exception set``, the
  interrupt as its cause, and the command stopped with an internal error instead of its "stopped by
  SIGTERM" line (seen in ``tests/cli/test_interrupt_lock.py``). :func:`call_compiled` holds
  SIGINT and SIGTERM for the call (``pthread_sigmask``; they are handled as it returns, in Python)
  where either has a Python handler -- a study's workers have none, and skip the ~3 us a call -- and,
  where a signal still slips through, raises the interrupt itself.
"""

from __future__ import annotations

import signal

from numba import njit

try:  # the C module under ``signal``: its calls skip the enum conversions (~0.1 us a call, not ~2)
    import _signal as _raw_signal
except ImportError:  # pragma: no cover - not CPython
    _raw_signal = signal

__all__ = ["cached_njit", "call_compiled"]

#: Signals held while a compiled function runs (delivered when it returns).
_HELD = (int(signal.SIGINT), int(signal.SIGTERM))
_CAN_HOLD = hasattr(signal, "pthread_sigmask")


def _python_handler_installed() -> bool:
    """True when SIGINT or SIGTERM has a Python handler (one that can raise while numba boxes)."""
    return any(callable(_raw_signal.getsignal(s)) for s in _HELD)


def cached_njit(fn):
    """``numba.njit(fn)``, cached on disk where a cache directory is writable.

    Parameters
    ----------
    fn : callable
        A function numba can compile in nopython mode.

    Returns
    -------
    numba dispatcher
        The compiled function (compiled at its first call, or loaded from the cache).
    """
    try:
        return njit(cache=True)(fn)
    except RuntimeError:  # "cannot cache function ...: no locator available for file ..."
        return njit(cache=False)(fn)


def call_compiled(fn, *args):
    """Return ``fn(*args)`` for a compiled ``fn``; an interrupt that arrived during the call is raised
    as itself, not as the ``SystemError`` CPython wraps it in (module docstring).

    Parameters
    ----------
    fn : numba dispatcher
        The compiled function.
    *args
        Its arguments.

    Returns
    -------
    object
        What ``fn`` returns.
    """
    # a worker (SIGINT ignored, SIGTERM by default) has no handler to hold: ~3 us saved a call
    hold = _CAN_HOLD and _python_handler_installed()
    before = _raw_signal.pthread_sigmask(signal.SIG_BLOCK, _HELD) if hold else None
    try:
        return fn(*args)
    except SystemError as exc:
        cause = exc.__cause__ or exc.__context__
        if isinstance(cause, (KeyboardInterrupt, SystemExit)):
            raise cause from None
        raise
    finally:
        if hold:
            _raw_signal.pthread_sigmask(signal.SIG_SETMASK, before)  # a held signal is handled now
