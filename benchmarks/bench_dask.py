"""Scale-out on Dask (issue 15): throughput on LocalClusters of 1 and 2 workers, memory over a long run,
the per-chunk cost of the scheduler, and what they predict for 100 workers.

1. ``throughput``: one study (default 120 Sprinter cases, max-eig + loci) on a LocalCluster of 1 and of 2
   single-threaded worker processes, the cluster started (and the rail tabulated in every worker by a
   warm-up chunk) before the clock starts; the parallel efficiency ``(rate_2 / rate_1) / 2``.
2. ``memory``: a long study (default 10^4 cases of the cheap two-mode-wheel, rigid-rail test family of
   ``tests/studies/study_cases.py`` -- a case costs milliseconds, so the run stresses the scheduling and
   the result store, not the physics) written to ``results.zarr`` on a LocalCluster of 2 workers; the
   resident memory of every worker, of the scheduler and of this (client) process sampled every second.
3. ``overhead``: the round trip of an empty chunk through the scheduler with the study's window of chunks
   in flight: the client's and scheduler's cost per chunk.

The report ends with the estimate for 100 workers: each chunk of ``c`` cases costs a worker ``c t`` (the
measured time per case) and the client / scheduler ``o`` (the measured overhead per chunk, serial), so
100 workers finish ``min(100 / (c t), 1 / o)`` chunks per second, and the scheduler stays under 1 % of
the time when ``100 o / (c t) <= 0.01``, i.e. ``c >= 10^4 o / t``.

Run: ``python benchmarks/bench_dask.py [--cases N] [--memory-cases N] [--memory-case NAME]
[--skip-memory | --memory-only]``; ``--memory-case sprinter-check-rail`` makes the long run one of the
main job's physics (about 15 ms of the two cores a case).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "studies"))

from loopsqueal.studies import dask_executor, run_study  # noqa: E402

CRITERIA = ("max-eig", "loci")


def _rss() -> int:
    import psutil

    return int(psutil.Process().memory_info().rss)


def throughput(name: str, n: int) -> dict:
    rates = {}
    for workers in (1, 2):
        with dask_executor(n_local=workers) as ex:
            ex.client.run(lambda: None)
            run_study(name, 2 * workers, seed=1, executor=ex, criteria=CRITERIA, chunk_size=1)  # warm-up
            t0 = time.perf_counter()
            run_study(name, n, seed=0, executor=ex, criteria=CRITERIA)
            wall = time.perf_counter() - t0
        rates[workers] = n / wall
        print(
            f"LocalCluster {workers} worker(s): {n} cases of {name} in {wall:6.1f} s = "
            f"{n / wall:5.2f} cases/s "
            f"({wall / n * workers * 1e3:5.0f} ms per case per worker); load {os.getloadavg()[0]:.1f}",
            flush=True,
        )
    eff = rates[2] / rates[1] / 2.0
    print(f"parallel efficiency on 2 workers: {100 * eff:.0f} %", flush=True)
    return {"rate_1": rates[1], "rate_2": rates[2], "t_case_s": 1.0 / rates[1]}


def memory(n: int, tmp: Path, case_name=None) -> None:
    from study_cases import ONE_CONTACT, write_case

    case = write_case(tmp, ONE_CONTACT) if case_name is None else case_name
    label = "the two-mode-wheel test family" if case_name is None else case_name
    samples = []
    stop = threading.Event()
    with dask_executor(n_local=2) as ex:
        client = ex.client

        def sample():
            t0 = time.perf_counter()
            while not stop.is_set():
                try:
                    w = client.run(_rss)
                    s = client.run_on_scheduler(_rss)
                    samples.append((time.perf_counter() - t0, sorted(w.values()), s, _rss()))
                except Exception:  # noqa: BLE001 - a sample missed while the cluster is busy
                    pass
                stop.wait(1.0)

        th = threading.Thread(target=sample, daemon=True)
        th.start()
        t0 = time.perf_counter()
        run_study(case, n, seed=0, executor=ex, out_dir=tmp / "long", results_format="zarr", chunk_size=50)
        wall = time.perf_counter() - t0
        stop.set()
        th.join()
    print(f"{n} cases of {label} on 2 workers, results.zarr: {wall:.1f} s", flush=True)
    if not samples:
        print("  no memory sample taken")
        return
    mb = 1.0 / 2**20
    quantiles = (0.1, 0.25, 0.5, 0.75, 1.0)
    picks = [samples[int(q * (len(samples) - 1))] for q in quantiles]
    for (t, w, s, c), q in zip(picks, ("10 %", "25 %", "50 %", "75 %", "end"), strict=True):
        print(
            f"  at {q:>4s} of the run ({t:6.1f} s): workers {', '.join(f'{x * mb:.0f}' for x in w)} MB, "
            f"scheduler {s * mb:.0f} MB, client {c * mb:.0f} MB",
            flush=True,
        )
    # growth from 50 % to 75 % of the run, per 1000 cases: the first half holds the warm-up of every
    # cache, and the last sample follows the end of the run (the store consolidated, the summary read)
    (t_a, w_a, s_a, _), (t_b, w_b, s_b, _) = picks[2], picks[3]
    per_k = 1000.0 / (n * (t_b - t_a) / wall) if t_b > t_a else float("nan")
    growth = ", ".join(f"{(b - a) * mb * per_k:+.2f}" for a, b in zip(w_a, w_b, strict=True))
    print(
        f"  second half: workers {growth} MB, scheduler {(s_b - s_a) * mb * per_k:+.2f} MB per 1000 cases",
        flush=True,
    )


def overhead(n_tasks: int = 400) -> float:
    from concurrent.futures import FIRST_COMPLETED, wait

    with dask_executor(n_local=2) as ex:
        ex.client.run(lambda: None)
        window = ex.window()
        pending = set()
        t0 = time.perf_counter()
        submitted = 0
        while submitted < n_tasks or pending:
            while submitted < n_tasks and len(pending) < window:
                pending.add(ex.submit(int, submitted))
                submitted += 1
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                f.result()
        o = (time.perf_counter() - t0) / n_tasks
    print(f"empty chunks through the scheduler (window {window}): {o * 1e3:.2f} ms per chunk", flush=True)
    return o


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", default="sprinter-check-rail")
    parser.add_argument("--cases", type=int, default=120)
    parser.add_argument("--memory-cases", type=int, default=10_000)
    parser.add_argument("--skip-memory", action="store_true")
    parser.add_argument("--memory-only", action="store_true", help="only the long run (e.g. 10^5 cases)")
    parser.add_argument(
        "--memory-case",
        default=None,
        help="a bundled study for the long run (default: the cheap two-mode-wheel test family)",
    )
    args = parser.parse_args()
    if args.memory_only:
        with tempfile.TemporaryDirectory() as tmp:
            memory(args.memory_cases, Path(tmp), args.memory_case)
        return
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}", flush=True)
    thr = throughput(args.case, args.cases)
    o = overhead()
    t = thr["t_case_s"]
    for c in (10, 50, 100):
        rate = min(100.0 / (c * t), 1.0 / o) * c
        print(
            f"100 workers, chunks of {c:3d}: ~{rate:7.0f} cases/s; "
            f"scheduler share {100 * 100 * o / (c * t):5.2f} %",
            flush=True,
        )
    print(
        f"chunk size keeping the scheduler under 1 % on 100 workers: >= {1e4 * o / t:.0f} cases", flush=True
    )
    if not args.skip_memory:
        with tempfile.TemporaryDirectory() as tmp:
            memory(args.memory_cases, Path(tmp), args.memory_case)


if __name__ == "__main__":
    main()
