"""Issue 14: a run stopped by SIGINT, SIGTERM or SIGKILL loses nothing and leaves no process behind;
one run per --out; memory bounded by the chunk, not by --cases.

These run ``loopsqueal run`` as a subprocess, as a user would, and signal it. References: the
process table (psutil: every descendant of the run, the pool workers and multiprocessing's resource
tracker included, must be gone), the run directory (finished parts kept, the lock released) and an
uninterrupted run (the resumed results equal it, ``Dataset.identical``).
"""

from __future__ import annotations

import logging
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

psutil = pytest.importorskip("psutil")

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cli_helpers import alive, cli_argv, env, kill_all, parts_of, wait_for  # noqa: E402

from loopsqueal.cli import main  # noqa: E402
from loopsqueal.studies import open_results  # noqa: E402

CASE = "sprinter-check-rail"  # about 0.1 s a case: a chunk of 10 takes about a second


def _default_sigint() -> None:
    # a terminal's process takes Ctrl-C; a test run started in the background by a non-interactive shell
    # inherits SIGINT ignored (POSIX), and so would the command, which then ran to its end
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(out: Path, *extra) -> subprocess.Popen:
    """``loopsqueal run`` in its own session (a process group a terminal's Ctrl-C would reach)."""
    return subprocess.Popen(
        cli_argv("run", CASE, "--out", out, *extra),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env(),
        start_new_session=True,
        preexec_fn=_default_sigint,
    )


def _tree(proc) -> list:
    root = psutil.Process(proc.pid)
    return [root, *root.children(recursive=True)]


def test_sigint_to_the_process_group_stops_cleanly_and_resume_finishes(tmp_path, monkeypatch):
    out = tmp_path / "out"
    # 100 cases: ten chunks, so that the signal lands while chunks are still being computed (with 30 the
    # faster study of issue 15 sometimes had every chunk in before the first part was seen)
    n_cases, n_chunks = 100, 10
    proc = _start(out, "--cases", str(n_cases), "--workers", "2", "--criteria", "max-eig")
    procs = []
    try:
        wait_for(lambda: parts_of(out), 60, "the first finished chunk", proc, step=0.02)
        procs = _tree(proc)
        assert len(procs) >= 3  # the run and its two workers (and a spawned pool's resource tracker)
        os.killpg(proc.pid, signal.SIGINT)  # as Ctrl-C in a terminal: the workers get it too
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 130
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in err, err  # the workers printed nothing either
        assert lines[0].startswith("loopsqueal run: stopped by SIGINT; ")
        kept = parts_of(out)
        assert f"{10 * len(kept)} of {n_cases} cases finished and kept in {out / 'parts'}" in lines[0]
        wait_for(lambda: not alive(procs), 10, "the workers to be gone")
        assert not (out / ".loopsqueal.lock").exists()
    finally:
        kill_all(alive(procs))
    # the line's own command continues the run, computing only the chunks that are missing
    argv = shlex.split(re.search(r"continue with: (.*)$", lines[0]).group(1))
    assert argv[0] == "loopsqueal" and argv[-1] == "--resume"
    import loopsqueal.studies.montecarlo as mc

    calls = []
    real = mc.run_chunk
    monkeypatch.setattr(mc, "run_chunk", lambda *a, **k: calls.append(a[2]) or real(*a, **k))
    assert main([*argv[1:], "--workers", "1"]) == 0
    assert len(calls) == n_chunks - len(kept)
    assert open_results(out).n_cases == n_cases and not (out / "parts").exists()


def test_sigkill_leaves_no_process_and_the_stale_lock_is_taken_over(tmp_path, caplog):
    out = tmp_path / "out"
    # 150 cases: with forked workers (no start-up of their own) 30 cases were all computed by the time
    # the parent, importing xarray for its first part, had written it
    argv = ["run", CASE, "--cases", "150", "--criteria", "max-eig", "--out", str(out)]
    proc = _start(out, *argv[2:-2], "--workers", "2")
    procs = []
    try:
        wait_for(lambda: parts_of(out), 60, "the first finished chunk", proc, step=0.02)
        procs = _tree(proc)
        assert len(procs) >= 3
        proc.kill()  # SIGKILL: no handler runs in the run itself
        proc.communicate(timeout=30)  # (and closes the pipes)
        took = wait_for(lambda: not alive(procs), 10, "every child of the killed run to die")
        assert took < 5  # workers die with their parent (they used to live on under PID 1)
    finally:
        kill_all(alive(procs))
    lock = out / ".loopsqueal.lock"
    assert lock.exists() and str(proc.pid) in lock.read_text()  # left by the dead run
    with caplog.at_level(logging.WARNING, logger="loopsqueal"):
        assert main([*argv, "--workers", "1", "--resume"]) == 0
    assert "took over the stale lock" in caplog.text and f"PID {proc.pid}" in caplog.text
    assert (out / "results.nc").is_file() and not lock.exists()


def test_memory_bound_lock_and_sigterm_on_a_run_of_ten_million_cases(tmp_path, capsys):
    """``--cases 10**7`` used to list every case index before one case ran (0.6 GB; 4.8 GB for 10**8);
    now the chunks are drawn as they are sent, and the run computes from the start in flat memory.
    While it runs, a second run on its directory is refused naming it; SIGTERM then stops it."""
    out = tmp_path / "out"
    t0 = time.monotonic()
    proc = _start(out, "--cases", str(10**7), "--workers", "1", "--criteria", "max-eig")
    procs = []
    try:
        wait_for(lambda: parts_of(out), 60, "the first finished chunk", proc, step=0.05)
        n_parts = len(parts_of(out))
        for extra in ([], ["--resume"]):
            assert main(["run", CASE, "--cases", "400", "--workers", "1", "--out", str(out), *extra]) == 2
            (line,) = capsys.readouterr().err.strip().splitlines()
            assert f"PID {proc.pid} on host {socket.gethostname()!r}" in line and "--out" in line
        assert len(parts_of(out)) >= n_parts  # the refused runs deleted nothing
        time.sleep(max(0.0, 10.0 - (time.monotonic() - t0)))
        assert proc.poll() is None, proc.stderr.read()
        procs = _tree(proc)
        rss = sum(p.memory_info().rss for p in alive(procs))
        assert rss < 500e6, f"RSS {rss / 1e6:.0f} MB after 10 s"
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        kill_all(alive(procs or [psutil.Process(proc.pid)]) if proc.poll() is None else [])
    assert proc.returncode == 143
    (line,) = err.strip().splitlines()
    assert line.startswith("loopsqueal run: stopped by SIGTERM; ") and line.endswith("--resume")
    assert f"of {10**7} cases finished" in line
    assert parts_of(out) and not (out / "results.nc").exists() and not (out / ".loopsqueal.lock").exists()
