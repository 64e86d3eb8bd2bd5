"""Issue 14: a study's data are bit-identical whatever runs it -- one worker, two local workers, a Dask
LocalCluster -- including the last place (``xarray.Dataset.identical``).

The cause of the old last-place differences: the BLAS thread count. A threaded OpenBLAS rounds
differently from a one-thread one (``sirio-two-contact-inner``, seed 230, case 1: the max-eig and loci
crossings move in the last place with NumPy's BLAS on two threads), and the chunks ran on whatever
thread count the process had -- the user's ``OPENBLAS_NUM_THREADS`` in the command's own process
(``--workers 1``), one thread in the pool workers, the default on a remote Dask worker. Now every
chunk runs with exactly one BLAS thread in every library. References: the same command line over
three executors, and the thread count seen from inside a chunk.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from loopsqueal.studies import run_study


def test_one_blas_thread_inside_every_chunk(one_contact_case):
    """Inside the in-process executor (--workers 1), under a process whose BLAS runs two threads."""
    from threadpoolctl import threadpool_info, threadpool_limits

    import loopsqueal.studies.executors as ex

    seen = []
    real = ex.chunk_task

    def probe(*args, **kwargs):
        seen.append({i["filepath"]: i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})
        return real(*args, **kwargs)

    import scipy.linalg  # noqa: F401 - both BLAS libraries loaded, so both are set to two threads

    with threadpool_limits(limits=2, user_api="blas"), pytest.MonkeyPatch.context() as mp:
        mp.setattr(ex, "chunk_task", probe)
        run_study(one_contact_case, 2, seed=0, workers=1, chunk_size=1)
    assert len(seen) == 2 and all(set(s.values()) == {1} for s in seen), seen


_DRIVER = """
import json
from loopsqueal.studies import dask_executor, run_study

args = dict(n_cases=2, seed=230, criteria=("max-eig", "loci"))
ref = run_study("sirio-two-contact-inner", workers=1, **args).dataset
pool = run_study("sirio-two-contact-inner", workers=2, **args).dataset
with dask_executor(n_local=2) as ex:
    address = str(getattr(getattr(ex, "client", None), "scheduler", None) and ex.client.scheduler.address)
    dask = run_study("sirio-two-contact-inner", executor=ex, **args).dataset
print(json.dumps({"n": ref.sizes["instability"], "pool": bool(pool.identical(ref)),
                  "dask": bool(dask.identical(ref)), "address": address}))
"""


def test_identical_data_over_one_worker_two_workers_and_dask():
    # a user's OPENBLAS_NUM_THREADS=2 used to reach the in-process chunks (workers=1) only -- the pool
    # and the LocalCluster workers were started with one thread -- and a crossing of seed 230 then
    # differed in the last place; one interpreter runs the three executors (the case loads once)
    proc = subprocess.run(
        [sys.executable, "-c", _DRIVER],
        capture_output=True,
        text=True,
        timeout=300,
        env=dict(os.environ, OPENBLAS_NUM_THREADS="2", OMP_NUM_THREADS="2", MPLBACKEND="Agg"),
    )
    assert proc.returncode == 0, proc.stderr
    got = json.loads(proc.stdout.strip().splitlines()[-1])
    assert got["n"] > 0
    assert got["pool"] and got["dask"], got
    assert got["address"].startswith("tcp://127.0.0.1:")  # the LocalCluster listens on loopback only
