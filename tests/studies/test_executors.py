"""The Dask LocalCluster of :func:`loopsqueal.studies.dask_executor` (issue 15, memory per worker).

A Dask worker's statistical profiler keeps its last 1000 one-second cycles; on a study's chunks each
cycle held ~90 KB, so every worker grew by ~90 MB over its first 17 minutes and then stayed there
(``benchmarks/bench_dask.py``, 10^5 cases). The LocalCluster runs its workers without it (no dashboard
shows the profiles). Reference: the worker's own configuration and periodic callbacks, and its profile
history after a task longer than a cycle (one entry per second with the profiler on). The batched
comms' message logs are kept short for the same reason (the scheduler's and client's slow growth).
"""

from __future__ import annotations

import os
import time

import pytest

pytest.importorskip("distributed")

from loopsqueal.studies import dask_executor  # noqa: E402


def _profiler_state(dask_worker):
    import dask

    return (
        dask.config.get("distributed.worker.profile.enabled"),
        sorted(dask_worker.periodic_callbacks),
        len(dask_worker.profile_history),
    )


def test_local_cluster_workers_keep_no_profile_history():
    with dask_executor(n_local=1) as ex:
        ex.submit(time.sleep, 2.5).result()
        (state,) = ex.client.run(_profiler_state).values()
    enabled, callbacks, history = state
    assert enabled is False
    assert "profile" not in callbacks and "profile-cycle" not in callbacks
    assert history == 0


def _comm_logs(address, dask_scheduler=None, dask_worker=None):
    """Lengths and bounds of the message logs of this process's open batched comms to or from the
    scheduler at ``address`` (not those an earlier test's cluster may have left to the collector)."""
    import gc

    import dask

    def ours(b):
        comm = getattr(b, "comm", None)
        return comm is not None and not comm.closed() and address in (comm.local_address, comm.peer_address)

    logs = [
        (len(o.recent_message_log), o.recent_message_log.maxlen)
        for o in gc.get_objects()
        if type(o).__name__ == "BatchedSend" and ours(o)
    ]
    return dask.config.get("distributed.admin.low-level-log-length"), logs


def test_local_cluster_comm_logs_stay_short_over_many_chunks():
    """Each batched comm keeps its last ``low-level-log-length`` messages (1000 by default, ~2 KB a
    chunk's task message): that was the scheduler's and client's slow growth over a 10^5-case run
    (~0.1 MB per 1000 cases until every log was full). Reference: the logs themselves, in the
    scheduler's process, in this client and in a worker, after 300 chunks through the cluster."""
    from loopsqueal.studies.executors import _LOCAL_CLUSTER_CONFIG

    bound = _LOCAL_CLUSTER_CONFIG["distributed.admin.low-level-log-length"]
    with dask_executor(n_local=1) as ex:
        for k in range(300):
            assert ex.submit(int, k).result() == k
        address = ex.client.scheduler.address
        _, here = _comm_logs(address)  # the LocalCluster's scheduler runs in this process, with the client
        (worker,) = ex.client.run(_comm_logs, address).values()
        on_scheduler = ex.client.run_on_scheduler(_comm_logs, address)
        transitions = ex.client.run_on_scheduler(lambda dask_scheduler: dask_scheduler.transition_log.maxlen)
    assert worker[0] == bound and transitions == bound
    for logs in (here, worker[1], on_scheduler[1]):
        assert logs and all(n <= bound and maxlen == bound for n, maxlen in logs), logs
    assert max(n for n, _ in here) == bound  # 300 chunks filled them: the bound is what holds them


def test_local_cluster_workers_keep_glibcs_trim_threshold():
    """Dask's default ``MALLOC_TRIM_THRESHOLD_=65536`` made a worker hand its heap back after every
    numpy temporary above 64 KB and fault it in again: ~3 100 minor page faults a Sprinter case
    (26 ms a case became 37-50). Reference: the worker's environment and its own page-fault count
    over a loop of 0.5 MB temporaries (glibc's dynamic threshold keeps them in the heap)."""

    def faults_over_temporaries():
        import resource

        import numpy as np

        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        for _ in range(200):
            a = np.ones(65536)  # 0.5 MB
            a += 1.0
        after = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        return os.environ.get("MALLOC_TRIM_THRESHOLD_"), after - before

    with dask_executor(n_local=1) as ex:
        ex.submit(faults_over_temporaries).result()  # the heap grows to the temporaries' size once
        env, faults = ex.submit(faults_over_temporaries).result()
    assert env is None
    assert faults < 200  # ~128 pages a temporary (25 600 faults) when the heap is trimmed each time
