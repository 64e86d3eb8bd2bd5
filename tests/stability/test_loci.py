"""Tests of loopsqueal.stability.loci.track_eigenvalues: batched matching equals step-by-step tracking."""

from __future__ import annotations

import numpy as np
import pytest
from random_loops import random_loop
from scipy.optimize import linear_sum_assignment

from loopsqueal.stability import mode_aware_grid, track_eigenvalues


def sequential_tracking(ev):
    """Second method: the loci followed step by step, locus-numbered (the algorithm before batching)."""
    ev = np.array(ev, dtype=complex)
    n, m = ev.shape
    dist = np.abs(ev[1:, None, :] - ev[:-1, :, None])
    local = np.argmin(dist, axis=2)
    part = np.sort(dist, axis=2)
    ambiguous = np.any(part[:, :, 1] < 3.0 * part[:, :, 0], axis=1)
    one_to_one = np.all(np.sort(local, axis=1) == np.arange(m), axis=1)
    cum = np.empty((n, m), dtype=int)
    cum[0] = np.arange(m)
    for k in range(n - 1):
        if not (ambiguous[k] or not one_to_one[k]):
            cum[k + 1] = local[k][cum[k]]
            continue
        prev = ev[k][cum[k]]
        pred = 2.0 * prev - ev[k - 1][cum[k - 1]] if k >= 1 else prev
        cost = np.abs(ev[k + 1][None, :] - pred[:, None]) + np.abs(ev[k + 1][None, :] - prev[:, None])
        rows, cols = linear_sum_assignment(cost)
        cum[k + 1] = cols[np.argsort(rows)]
    return np.take_along_axis(ev, cum, axis=1)


@pytest.mark.parametrize("seed", range(16))
def test_batched_tracking_equals_sequential_tracking_on_random_loops(seed):
    """Eigenvalues of Q of random loops with 1-3 contacts (m = 3, 6, 9: enumerated assignments and
    the Hungarian fallback) on their mode-aware grids; the same assignment is chosen, so equal exactly."""
    loop = random_loop(seed)
    raw = np.linalg.eigvals(loop.open_loop(mode_aware_grid(loop)))
    np.testing.assert_array_equal(track_eigenvalues(raw), sequential_tracking(raw))


@pytest.mark.parametrize("m", [2, 3, 4, 5, 7])
def test_batched_tracking_equals_sequential_tracking_on_shuffled_crossing_curves(m):
    """Synthetic loci that cross and cluster (long runs of ambiguous steps), shuffled per step as
    LAPACK may return them: equal to the sequential tracking exactly, and each locus is continuous."""
    rng = np.random.default_rng(m)
    t = np.linspace(0.0, 1.0, 300)[:, None]
    curves = np.exp(2j * np.pi * (np.arange(m) / m + t * (1 + np.arange(m)))) * (0.3 + 0.03 * np.arange(m))
    curves = curves + 0.02 * np.sin(40 * t)  # near-touching passes
    raw = np.take_along_axis(curves, np.argsort(rng.random(curves.shape), axis=1), axis=1)
    got = track_eigenvalues(raw)
    np.testing.assert_array_equal(got, sequential_tracking(raw))
    start = [int(np.flatnonzero(curves[0] == v)[0]) for v in got[0]]  # the loci start in raw order
    follows = np.abs(got - curves[:, start]) <= 1e-12
    assert np.mean(follows) > 0.9  # continuous: the loci follow the true curves nearly everywhere
