"""Tests of loopsqueal._signals: an interrupt during a block of bookkeeping is raised when it ends.

Reference: the signal really sent to this process (``os.kill``), the handlers installed before and
after, and what the block completed."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

from loopsqueal._signals import deferred_interrupts


def _wait_for_handler():
    for _ in range(100):  # CPython runs a Python handler at the next bytecode boundary
        time.sleep(0.001)


def test_sigint_inside_the_block_is_raised_after_it():
    before = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    done = []
    try:
        with pytest.raises(KeyboardInterrupt):
            with deferred_interrupts():
                os.kill(os.getpid(), signal.SIGINT)
                _wait_for_handler()
                done.append("written")
                done.append("counted")
        assert done == ["written", "counted"]  # both halves ran before the interrupt
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, before)


def test_sigterm_runs_the_installed_handler_once_and_nothing_without_a_signal():
    class Stop(Exception):
        pass

    calls = []

    def handler(signum, frame):
        calls.append(signum)
        raise Stop

    before = signal.signal(signal.SIGTERM, handler)
    try:
        with deferred_interrupts():
            pass
        assert calls == []
        with pytest.raises(Stop), deferred_interrupts():
            os.kill(os.getpid(), signal.SIGTERM)
            os.kill(os.getpid(), signal.SIGTERM)
            _wait_for_handler()
        assert calls == [signal.SIGTERM]
        assert signal.getsignal(signal.SIGTERM) is handler
    finally:
        signal.signal(signal.SIGTERM, before)


def test_outside_the_main_thread_the_block_just_runs():
    seen = []

    def work():
        with deferred_interrupts():
            seen.append(signal.getsignal(signal.SIGINT))

    t = threading.Thread(target=work)
    t.start()
    t.join()
    assert seen == [signal.getsignal(signal.SIGINT)]
