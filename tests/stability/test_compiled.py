"""The certificate's compiled pair tests (:mod:`loopsqueal.stability._compiled`) against the numpy
expressions they compile, written out here as the reference: one distance matrix of the two ends'
eigenvalues, its minima and first arg-minima, the sizes floored and measured against the ray
``[beyond, +inf)``, and the near-axis passes. The kernel does the same operations entry by entry, so
the results are equal to the bit (``assert_array_equal``), ties and repeated eigenvalues included."""

import numpy as np
import pytest

from loopsqueal.stability._adaptive import _pair_tests


def _sizes_reference(x, floor, beyond):
    size = np.maximum(np.abs(x), floor)
    if beyond is None:
        return size
    to_ray = np.where(x.real >= beyond, np.abs(x.imag), np.abs(x - beyond))
    return np.maximum(size, to_ray)


def _pair_tests_reference(a, b, floor, beyond, near_axis):
    dist = np.abs(a[:, :, None] - b[:, None, :])
    d_ab, d_ba = dist.min(axis=2), dist.min(axis=1)
    steps = np.maximum(
        (d_ab / _sizes_reference(a, floor, beyond)).max(axis=1),
        (d_ba / _sizes_reference(b, floor, beyond)).max(axis=1),
    )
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


def _ends(kind, rng, k, m):
    a = rng.normal(0.0, 1.5, (k, m)) + 1j * rng.normal(0.0, 1.5, (k, m))
    b = a + (rng.normal(0.0, 0.4, (k, m)) + 1j * rng.normal(0.0, 0.4, (k, m))) * rng.uniform(0, 2, (k, 1))
    if kind == "repeated":  # exact zeros and repeated eigenvalues (a rank-deficient Q): tied minima
        a[:, : m // 2] = 0.0
        b[:, : m // 2] = 0.0
        a[:, -1] = a[:, -2] if m > 1 else 0.0
    elif kind == "on the axis":  # real eigenvalues, on the ray and left of it, signs of zero
        a = np.round(a.real, 1) + 0j
        b = np.round(b.real, 1) - 0j
        b[::3] = b[::3] + 1j * np.abs(a[::3]).max() * 0.01
    return a, b


@pytest.mark.parametrize("kind", ["random", "repeated", "on the axis"])
@pytest.mark.parametrize("beyond, near_axis", [(None, True), (1.0, True), (1.0, False), (0.3, True)])
@pytest.mark.parametrize("m", [1, 2, 6, 9])
def test_compiled_pair_tests_are_the_numpy_expressions_to_the_bit(kind, beyond, near_axis, m):
    rng = np.random.default_rng(m)
    a, b = _ends(kind, rng, 300, m)
    steps, passes = _pair_tests(a, b, 0.5, beyond, near_axis=near_axis)
    ref_steps, ref_passes = _pair_tests_reference(a, b, 0.5, beyond, near_axis)
    np.testing.assert_array_equal(steps, ref_steps)
    if ref_passes is None:
        assert passes is None
    else:
        np.testing.assert_array_equal(passes, ref_passes)
        if kind == "random" and m > 1:
            assert 0 < passes.sum() < passes.size  # both outcomes exercised


def test_no_intervals_give_empty_results():
    steps, passes = _pair_tests(np.zeros((0, 6), complex), np.zeros((0, 6), complex), 0.5, 1.0)
    assert steps.shape == passes.shape == (0,)
