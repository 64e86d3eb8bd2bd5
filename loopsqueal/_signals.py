"""Internal: a block of bookkeeping that Ctrl-C or SIGTERM cannot cut in half.

A study's parent writes each finished chunk's part and counts it. An interrupt raised between the
two (the command line turns SIGINT and SIGTERM into ``KeyboardInterrupt``) reported one chunk fewer
than the parts on disk. Raised inside scipy's NetCDF writer it also left a half-built file object,
whose finaliser printed "Exception ignored ... AttributeError" under the command's one-line stop
message (``tests/cli/test_interrupt_lock.py``, about one run in three once the workers were forked).
Inside :func:`deferred_interrupts` the two signals are only recorded. At its end the handler that
was installed runs, so the interrupt is raised as itself once the block has finished.

Blocking the signals with ``pthread_sigmask`` does not do this: the kernel delivers a process's
signal to any thread that does not block it (the process pool's threads), and CPython then runs the
Python handler in the main thread at once.
"""

from __future__ import annotations

import contextlib
import signal
import threading

__all__ = ["deferred_interrupts"]

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def deferred_interrupts():
    """Inside: SIGINT and SIGTERM, where Python handles them, are recorded and handled at the end.

    Outside the main thread (where no Python signal handler runs) the block runs as it is.

    Yields
    ------
    None
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    got: list = []

    def record(signum, frame):
        got.append((signum, frame))

    saved = {}
    for sig in _SIGNALS:
        old = signal.getsignal(sig)
        if callable(old):
            saved[sig] = old
            signal.signal(sig, record)
    try:
        yield
    finally:
        for sig, old in saved.items():
            signal.signal(sig, old)
        if got:
            signum, frame = got[0]
            saved[signum](signum, frame)  # raises as it would have inside the block
