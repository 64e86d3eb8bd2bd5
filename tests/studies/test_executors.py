"""The Dask LocalCluster of :func:`loopsqueal.studies.dask_executor` (issue 15, memory per worker).

A Dask worker's statistical profiler keeps its last 1000 one-second cycles; on a study's chunks each
cycle held ~90 KB, so every worker grew by ~90 MB over its first 17 minutes and then stayed there
(``benchmarks/bench_dask.py``, 10^5 cases). The LocalCluster runs its workers without it (no dashboard
shows the profiles). Reference: the worker's own configuration and periodic callbacks, and its profile
history after a task longer than a cycle (one entry per second with the profiler on).
"""

from __future__ import annotations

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
