"""Internal: the interval tests of the certified refinement (:func:`._adaptive._pair_tests`), compiled.

Why it is written here
----------------------
Each round of :func:`._adaptive.refine_grid` tests every new interval: the distance of each eigenvalue
at one end to the nearest at the other, relative to its size, and the near-axis pass. In numpy that is
some forty operations on ``(k, m, m)`` temporaries per call, twice a round, ~0.3 ms a call for the
few dozen intervals of a round -- 10 % of a Sprinter study (issue 15), nearly all of it interpretation.
The same arithmetic in one compiled loop costs a few microseconds. The definitions are those of
:func:`._adaptive._pair_tests` (its docstring) and the operations the same, in the same order, but
for the distances: libm's ``hypot`` here, numpy's own loop for ``abs`` of a complex array there,
which differ in the last bit for about a third of the values. The steps therefore agree to an ulp
or two, and a grid can differ only where a step lies within that of the threshold 0.5:
``tests/stability/test_pair_kernel.py`` checks the steps to 4 ulps and the passes exactly against
the numpy formulation, on the study's eigenvalues and on random, real, tied and on-ray ones.
"""

from __future__ import annotations

import numpy as np

from loopsqueal._jit import cached_njit, call_compiled

__all__ = ["pair_tests"]


def _sign(x):
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


def _size(x, floor, beyond, with_ray):
    size = max(abs(x), floor)
    if with_ray:
        to_ray = abs(x.imag) if x.real >= beyond else abs(x - beyond)
        size = max(size, to_ray)
    return size


def _kernel(a, b, floor, beyond, with_ray, want_passes):
    k, m = a.shape
    steps = np.zeros(k)
    passes = np.zeros(k, dtype=np.bool_)
    d_ab = np.empty(m)
    d_ba = np.empty(m)
    j_ab = np.empty(m, dtype=np.int64)
    i_ba = np.empty(m, dtype=np.int64)
    for q in range(k):
        for i in range(m):
            d_ab[i] = np.inf
        for j in range(m):
            d_ba[j] = np.inf
        for i in range(m):
            for j in range(m):
                d = abs(a[q, i] - b[q, j])
                if d < d_ab[i]:
                    d_ab[i] = d
                    j_ab[i] = j
                if d < d_ba[j]:
                    d_ba[j] = d
                    i_ba[j] = i
        worst_a = 0.0
        worst_b = 0.0
        for i in range(m):
            worst_a = max(worst_a, d_ab[i] / _size(a[q, i], floor, beyond, with_ray))
            worst_b = max(worst_b, d_ba[i] / _size(b[q, i], floor, beyond, with_ray))
        steps[q] = max(worst_a, worst_b)
        if not want_passes:
            continue
        hit = False
        for i in range(m):
            for side in range(2):
                if side == 0:
                    x, y, d = a[q, i], b[q, j_ab[i]], d_ab[i]
                else:
                    x, y, d = b[q, i], a[q, i_ba[i]], d_ba[i]
                if (
                    _sign(x.imag) == _sign(y.imag)
                    and min(abs(x.imag), abs(y.imag)) < d
                    and max(x.real, y.real) + d >= beyond
                ):
                    hit = True
        passes[q] = hit
    return steps, passes


_sign = cached_njit(_sign)
_size = cached_njit(_size)
_kernel = cached_njit(_kernel)


def pair_tests(a, b, floor: float, beyond: float | None, near_axis: bool):
    """Steps and near-axis passes of the intervals with end eigenvalues ``a``, ``b`` (module docstring).

    Parameters
    ----------
    a, b : numpy.ndarray, shape (k, m), complex
        Eigenvalues at the left and right ends of ``k`` intervals, in any order.
    floor : float
        Size floor [-].
    beyond : float or None
        Only crossings beyond this value are wanted (sizes and passes as ``_pair_tests``); None: all.
    near_axis : bool
        Compute the passes (only with ``beyond``).

    Returns
    -------
    steps : numpy.ndarray, shape (k,)
        Largest relative move in each interval [-].
    passes : numpy.ndarray of bool, shape (k,), or None
        Intervals that may hide two crossings beyond ``beyond``; None without ``beyond`` or
        ``near_axis``.
    """
    a = np.ascontiguousarray(a, dtype=np.complex128)
    b = np.ascontiguousarray(b, dtype=np.complex128)
    with_ray = beyond is not None
    want = with_ray and near_axis
    steps, passes = call_compiled(
        _kernel, a, b, float(floor), float(beyond) if with_ray else 0.0, with_ray, want
    )
    return steps, (passes if want else None)
