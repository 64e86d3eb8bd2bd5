"""Issue 15: the local worker pool forks where that is safe, and a forked worker is a clean worker.

A forked worker starts with its parent's imports and loaded case (~1 s of a 450-case study on two
workers), but it also inherits what a spawned one never had: the command's SIGTERM handler (which
raises in Python), the run's lock descriptor, and any thread-held lock. References: the signal
dispositions and descriptors seen from inside a worker, the lock seen from a second descriptor in the
parent (``flock`` conflicts between open file descriptions, so the parent's lock is still held after
the worker closed its copy), and a spawned pool's results (``Dataset.identical``).
"""

from __future__ import annotations

import fcntl
import os
import signal
import subprocess
import sys
import threading

import pytest

import loopsqueal.studies.executors as ex
from loopsqueal.studies import run_study
from loopsqueal.studies.rundir import LOCK_NAME, run_lock

linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="workers fork on Linux only")


@linux
def test_forks_only_while_no_other_python_thread_runs():
    # a fresh interpreter: in this one an earlier test may have left a thread (Dask's event loop)
    probe = (
        "import threading; import loopsqueal.studies.executors as ex; a = ex._start_method(); "
        "e = threading.Event(); t = threading.Thread(target=e.wait); t.start(); b = ex._start_method(); "
        "e.set(); t.join(); print(a, b, ex._start_method())"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    # spawn while the thread runs: it could hold a lock at the instant of the fork
    assert out.stdout.split() == ["fork", "spawn", "fork"]
    stop = threading.Event()
    t = threading.Thread(target=stop.wait, daemon=True)
    t.start()
    try:
        assert ex._start_method() == "spawn"
    finally:
        stop.set()
        t.join()


def _worker_view(fds):
    import loopsqueal.studies.rundir as rundir

    def closed(fd):
        try:
            os.fstat(fd)
        except OSError:
            return True
        return False

    return (
        signal.getsignal(signal.SIGTERM) == signal.SIG_DFL,
        signal.getsignal(signal.SIGINT) == signal.SIG_IGN,
        dict(rundir._HELD),
        [closed(fd) for fd in fds],
    )


@linux
def test_a_forked_worker_drops_the_commands_handlers_and_the_run_lock(tmp_path, monkeypatch):
    import loopsqueal.studies.rundir as rundir

    monkeypatch.setattr(ex, "_start_method", lambda: "fork")  # whatever threads earlier tests left

    def handler(signum, frame):  # the command's own: raise in Python
        raise RuntimeError("the command's SIGTERM handler ran in a worker")

    old = signal.signal(signal.SIGTERM, handler)
    try:
        with run_lock(tmp_path):
            fds = [fd for fd, _depth in rundir._HELD.values()]
            pool = ex._process_pool(1)
            try:
                term_default, int_ignored, held, closed = pool.submit(_worker_view, fds).result(timeout=60)
            finally:
                pool.shutdown(wait=True)
            assert term_default and int_ignored
            assert held == {} and closed == [True] * len(fds)
            # the parent still holds its lock: a second open file description cannot take it
            with open(tmp_path / LOCK_NAME, "rb") as f, pytest.raises(BlockingIOError):
                fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    finally:
        signal.signal(signal.SIGTERM, old)


@linux
def test_forked_and_spawned_pools_give_identical_data(one_contact_case, monkeypatch):
    args = dict(n_cases=4, seed=3, workers=2, chunk_size=1, criteria=("max-eig", "loci"))
    monkeypatch.setattr(ex, "_start_method", lambda: "fork")
    forked = run_study(one_contact_case, **args).dataset
    monkeypatch.setattr(ex, "_start_method", lambda: "spawn")
    spawned = run_study(one_contact_case, **args).dataset
    assert forked.sizes["case"] == 4
    assert forked.identical(spawned)
