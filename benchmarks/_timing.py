"""Shared helpers of the benchmark scripts: one BLAS thread and best-of-N wall-clock timing."""

from __future__ import annotations

import os
import time

__all__ = ["single_thread", "best_of", "reference_unit"]


def single_thread() -> None:
    """Pin numpy's BLAS to one thread (call before importing numpy) so figures are per core."""
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def best_of(fn, repeat: int = 3) -> float:
    """Return the shortest wall-clock time [s] of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def reference_unit(repeat: int = 3) -> float:
    """Seconds numpy's eigvals takes for 90 000 random complex 6x6 matrices on one core (best of
    ``repeat``): the reference unit of issue 15, in which figures compare across machines and loads."""
    import numpy as np

    rng = np.random.default_rng(0)
    a = rng.standard_normal((90_000, 6, 6)) + 1j * rng.standard_normal((90_000, 6, 6))
    return best_of(lambda: np.linalg.eigvals(a), repeat)
