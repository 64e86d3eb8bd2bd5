"""Tests of loopsqueal.stability._crossings: the reported crossing is the bracket's point on the real axis."""

from __future__ import annotations

import numpy as np
from random_loops import random_loop

from loopsqueal.stability import characteristic_loci_response, max_eigenvalue_response
from loopsqueal.stability.maxeig import largest_eigenvalue


def test_steep_crossing_is_kept_and_reported_at_its_root():
    """Random loop 187 has a steep max-eigenvalue crossing near 4681.53 Hz (a mode with zeta = 1.8e-4:
    Im lambda changes by ~23 per Hz, so a 1e-9-wide bracket end still has |Im| ~ 1e-4). Illinois' last
    iterate may be that stale end; the reported point must be the evaluated one nearest the real axis,
    so the crossing is kept. Reference: lambda_max recomputed at the reported frequency is real to
    1e-9 of its modulus, and both criteria find it."""
    loop = random_loop(187)
    band = (0.0, 1.5 * loop.wheel_freq_hz.max())
    results = (max_eigenvalue_response(loop, band_hz=band), characteristic_loci_response(loop, band_hz=band))
    for res in results:
        near = np.flatnonzero(np.abs(res.crossing_freq_hz - 4681.526) < 0.01)
        assert near.size == 1
        lam = largest_eigenvalue(loop.open_loop(res.crossing_freq_hz[near]))[0]
        assert abs(lam.imag) <= 1e-9 * abs(lam)  # on the real axis (see docstring)
        assert res.crossing_value[near[0]] > 1.0  # beyond +1: an instability
