"""Tests of loopsqueal.stability._pair_kernel: the refinement's interval tests, compiled.

Reference: the numpy formulation of the tests (:func:`_numpy_pair_tests` below, the code
``_adaptive._pair_tests`` ran before it was compiled, kept here as the definition). The kernel does
the same operations in the same order but takes the distances by libm's ``hypot`` where numpy's
``abs`` of a complex array has its own loop (the last bit differs for about a third of them): the
steps are compared to 4 ulps (a relative move is a distance over a size, a few roundings), the
passes exactly.
"""

from __future__ import annotations

import numpy as np
import pytest

from loopsqueal.stability._adaptive import ABSOLUTE_FLOOR
from loopsqueal.stability._pair_kernel import pair_tests

ULPS = 4 * np.finfo(float).eps  # module docstring


def _numpy_sizes(x, floor, beyond):
    size = np.maximum(np.abs(x), floor)
    if beyond is None:
        return size
    to_ray = np.where(x.real >= beyond, np.abs(x.imag), np.abs(x - beyond))
    return np.maximum(size, to_ray)


def _numpy_pair_tests(a, b, floor, beyond=None, *, near_axis=True):
    dist = np.abs(a[:, :, None] - b[:, None, :])
    d_ab, d_ba = dist.min(axis=2), dist.min(axis=1)
    step_a = (d_ab / _numpy_sizes(a, floor, beyond)).max(axis=1)
    steps = np.maximum(step_a, (d_ba / _numpy_sizes(b, floor, beyond)).max(axis=1))
    if beyond is None or not near_axis:
        return steps, None
    passes = np.zeros(a.shape[0], dtype=bool)
    for x, y, d, j in ((a, b, d_ab, dist.argmin(axis=2)), (b, a, d_ba, dist.argmin(axis=1))):
        yj = np.take_along_axis(y, j, axis=1)
        same_side = np.sign(x.imag) == np.sign(yj.imag)
        near = np.minimum(np.abs(x.imag), np.abs(yj.imag)) < d
        right = np.maximum(x.real, yj.real) + d >= beyond
        passes |= np.any(same_side & near & right, axis=1)
    return steps, passes


def _random_ends(seed, k=500, m=6):
    rng = np.random.default_rng(seed)
    a = 1.5 * (rng.standard_normal((k, m)) + 1j * rng.standard_normal((k, m)))
    b = a + rng.exponential(0.3, (k, 1)) * (rng.standard_normal((k, m)) + 1j * rng.standard_normal((k, m)))
    # unfriendly: real eigenvalues (sign 0), a repeated one (tied distances), points on the ray
    a[:50, 0] = a[:50, 0].real
    a[50:100, -1] = 1.0 + 0.5 * np.arange(50)
    if m > 1:
        b[:50, 1] = b[:50, 0]
    return a, b


@pytest.mark.parametrize("beyond", [None, 1.0, 0.0])
@pytest.mark.parametrize("near_axis", [True, False])
@pytest.mark.parametrize("m", [1, 3, 6])
def test_equal_to_the_numpy_formulation(beyond, near_axis, m):
    """Random ends (with real, repeated and on-ray eigenvalues): the same steps and passes, exactly."""
    a, b = _random_ends(m, m=m)
    steps, passes = pair_tests(a, b, ABSOLUTE_FLOOR, beyond, near_axis)
    ref_steps, ref_passes = _numpy_pair_tests(a, b, ABSOLUTE_FLOOR, beyond, near_axis=near_axis)
    assert np.allclose(steps, ref_steps, rtol=ULPS, atol=0.0)
    if ref_passes is None:
        assert passes is None
    else:
        assert np.array_equal(passes, ref_passes)
        assert 0 < passes.sum() < passes.size  # the draw exercises both outcomes


def test_equal_on_the_study_loci():
    """The eigenvalues of a Sprinter case on its seed grid (the refinement's first test)."""
    from loopsqueal.loop import build_loop
    from loopsqueal.loop.case import CASE_DIR
    from loopsqueal.stability.grid import mode_aware_grid
    from loopsqueal.studies import load_uncertain_case
    from loopsqueal.studies.batch_contacts import build_contacts
    from loopsqueal.studies.evaluate import load_context

    case = load_uncertain_case(CASE_DIR / "sprinter-check-rail.toml")
    ctx = load_context(case, None)
    det = case.case_dict(case.sample(3, 0))
    v0 = det["loop"]["v0_m_s"]
    loop = build_loop(ctx.wheel, build_contacts([det], [v0])[0], v0, rail=ctx.rail)
    ev = np.linalg.eigvals(loop.open_loop(mode_aware_grid(loop, ctx.band_hz, points_per_mode=4)))
    for beyond in (None, 1.0):
        got = pair_tests(ev[:-1], ev[1:], ABSOLUTE_FLOOR, beyond, True)
        ref = _numpy_pair_tests(ev[:-1], ev[1:], ABSOLUTE_FLOOR, beyond)
        assert np.allclose(got[0], ref[0], rtol=ULPS, atol=0.0)
        assert (got[1] is None and ref[1] is None) or np.array_equal(got[1], ref[1])
