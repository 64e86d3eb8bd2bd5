"""Issue 14: Dask faults. A run whose workers all die fails within the stated time with a message (its
parts kept) and resumes later; a worker killed mid-run is survived with unchanged data. Dask listens
on 127.0.0.1 only.

References: the process table (workers killed with SIGKILL, as the OOM killer or an operator would),
the clock (``--worker-timeout-s`` plus the 1 s poll), and the uninterrupted serial run
(``Dataset.identical``).
"""

from __future__ import annotations

import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

psutil = pytest.importorskip("psutil")
pytest.importorskip("distributed")

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "cli"))
from cli_helpers import alive, cli_argv, env, kill_all, parts_of, wait_for  # noqa: E402

from loopsqueal.cli import main  # noqa: E402
from loopsqueal.studies import dask_executor, open_results, run_study  # noqa: E402

CASE = "sprinter-check-rail"
N_CASES = 120  # the killed run's cases (chunks of 10)


def _port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def _dask(*args) -> subprocess.Popen:
    code = "import sys; from distributed.cli.dask_{0} import main; sys.exit(main())"
    kind = args[0]
    return subprocess.Popen(
        [sys.executable, "-c", code.format(kind), *args[1:]],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env(OMP_NUM_THREADS=1, OPENBLAS_NUM_THREADS=1),
    )


def _worker(address: str) -> subprocess.Popen:
    return _dask("worker", address, "--no-nanny", "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard")


def _n_workers(address: str) -> int:
    from distributed import Client

    with Client(address, timeout="10s", set_as_default=False) as c:
        return len(c.nthreads())


def test_all_workers_dead_fails_within_the_stated_time_then_resumes(tmp_path):
    address = f"tcp://127.0.0.1:{_port()}"
    procs = [_dask("scheduler", "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1], "--no-dashboard")]
    out = tmp_path / "out"
    try:
        procs += [_worker(address), _worker(address)]
        wait_for(lambda: _safe_count(address) == 2, 60, "two workers to join")
        # long enough that the workers die mid-run: 12 chunks of 10 cases (with 4 chunks, ~0.5 s each
        # since issue 15, the chunks in flight could finish while the run wrote its first part)
        argv = ["run", CASE, "--cases", str(N_CASES), "--criteria", "max-eig", "--out", str(out)]
        argv += ["--scheduler", address, "--worker-timeout-s", "3"]
        run = subprocess.Popen(
            cli_argv(*argv), stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env()
        )
        procs.append(run)
        wait_for(lambda: parts_of(out), 60, "the first finished chunk", run, step=0.02)
        for w in procs[1:3]:
            w.kill()
        t_kill = time.monotonic()
        _, err = run.communicate(timeout=60)
        took = time.monotonic() - t_kill
        assert run.returncode == 1
        (line,) = err.strip().splitlines()
        assert "no Dask worker for 3 s" in line and "kept in" in line and line.endswith("--resume")
        assert 3.0 <= took < 3.0 + 6.0  # the stated time, plus the poll and the scheduler's notice
        kept = len(parts_of(out))
        assert 1 <= kept < N_CASES // 10 and not (out / "results.nc").exists()  # not every chunk
        # later: a worker is back and --resume finishes the run
        procs.append(_worker(address))
        wait_for(lambda: _safe_count(address) == 1, 60, "the new worker to join")
        assert main([*argv, "--resume"]) == 0
    finally:
        kill_all(alive([psutil.Process(p.pid) for p in procs if p.poll() is None]))
        for p in procs:
            p.wait(timeout=30)
    assert open_results(out).n_cases == N_CASES


def _safe_count(address: str) -> int:
    try:
        return _n_workers(address)
    except OSError:
        return -1


def test_a_worker_killed_mid_run_is_survived_with_the_same_data(tmp_path):
    import os

    out = tmp_path / "out"
    killed = []
    with dask_executor(n_local=2) as ex:
        assert ex.client.scheduler.address.startswith("tcp://127.0.0.1:")  # loopback only
        pids = ex.client.run(os.getpid)  # worker address -> process id
        assert len(pids) == 2 and all(w.startswith("tcp://127.0.0.1:") for w in pids)

        def kill_one_worker():
            wait_for(lambda: parts_of(out), 120, "the first finished chunk", step=0.02)
            pid = next(iter(pids.values()))
            psutil.Process(pid).kill()  # mid-run: its chunk is lost with it; the nanny starts another
            killed.append(pid)

        killer = threading.Thread(target=kill_one_worker, daemon=True)
        killer.start()
        got = run_study(CASE, 30, seed=3, executor=ex, out_dir=out, criteria=("max-eig",))
        killer.join(timeout=60)
    assert killed, "no worker was killed"
    ref = run_study(CASE, 30, seed=3, workers=1, criteria=("max-eig",))
    assert got.dataset.identical(ref.dataset)
