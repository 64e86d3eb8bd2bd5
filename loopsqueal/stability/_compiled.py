"""Internal: the certificate's pair tests (:func:`._adaptive._pair_tests`) compiled with numba.

A study case runs the tests some fifteen times, on a few hundred intervals of six eigenvalues each
(issue 15). In numpy that is some thirty calls on arrays of ``k x 6 x 6`` entries each time, about a
tenth of a Sprinter case. No library offers the test. The complex moduli stay numpy's, three calls
(numpy's SIMD modulus and libm's ``hypot`` differ in the last bit); numba compiles the rest entry by
entry: the minima (the first one, as ``argmin``), sizes, quotients and comparisons in the same order,
so the steps and passes are those of the numpy expressions to the bit
(``tests/stability/test_compiled.py`` compares the two, ties and repeated eigenvalues included).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["pair_tests"]


@njit(cache=True)
def _size(x, modulus, to_beyond, floor, beyond, use_beyond):
    """``max(|x|, floor)`` and, with ``beyond``, at least the distance to the ray ``[beyond, +inf)``
    (``to_beyond`` = ``|x - beyond|``, numpy's)."""
    size = max(modulus, floor)
    if use_beyond:
        to_ray = abs(x.imag) if x.real >= beyond else to_beyond
        size = max(size, to_ray)
    return size


@njit(cache=True)
def _pass(x, y, d, beyond):
    """Whether eigenvalue ``x``, nearest ``y`` at the other end at distance ``d``, may dip across the
    real axis beyond ``beyond`` and back (same side at both ends, nearer the axis than ``d``)."""
    same_side = np.sign(x.imag) == np.sign(y.imag)
    near = min(abs(x.imag), abs(y.imag)) < d
    right = max(x.real, y.real) + d >= beyond
    return same_side and near and right


@njit(cache=True)
def _kernel(a, b, dist, mods, floor, beyond, use_beyond, near_axis, steps, passes):
    k, m = a.shape
    mod_a, mod_b, ray_a, ray_b = mods
    d_ab = np.empty(m)
    j_ab = np.empty(m, dtype=np.int64)
    d_ba = np.empty(m)
    j_ba = np.empty(m, dtype=np.int64)
    for q in range(k):
        for i in range(m):
            d_ab[i] = np.inf
            d_ba[i] = np.inf
        for i in range(m):
            for j in range(m):
                d = dist[q, i, j]
                if d < d_ab[i]:  # the first of equal minima, as argmin
                    d_ab[i] = d
                    j_ab[i] = j
                if d < d_ba[j]:
                    d_ba[j] = d
                    j_ba[j] = i
        s_a = 0.0
        s_b = 0.0
        for i in range(m):
            s_a = max(s_a, d_ab[i] / _size(a[q, i], mod_a[q, i], ray_a[q, i], floor, beyond, use_beyond))
            s_b = max(s_b, d_ba[i] / _size(b[q, i], mod_b[q, i], ray_b[q, i], floor, beyond, use_beyond))
        steps[q] = max(s_a, s_b)
        if near_axis:
            hit = False
            for i in range(m):
                hit = hit or _pass(a[q, i], b[q, j_ab[i]], d_ab[i], beyond)
                hit = hit or _pass(b[q, i], a[q, j_ba[i]], d_ba[i], beyond)
            passes[q] = hit


def pair_tests(a, b, floor: float, beyond: float | None, near_axis: bool):
    """Steps and passes of :func:`._adaptive._pair_tests` for end eigenvalues ``a``, ``b`` (k, m).

    Parameters
    ----------
    a, b : numpy.ndarray of complex, shape (k, m)
        The eigenvalues at the left and right ends of ``k`` intervals.
    floor : float
        Size floor [-].
    beyond : float or None
        The ray's start; None: sizes are floored moduli only, and no passes.
    near_axis : bool
        Also test the passes (with ``beyond`` only).

    Returns
    -------
    steps : numpy.ndarray, shape (k,)
        Largest relative move per interval [-].
    passes : numpy.ndarray of bool, shape (k,), or None
        The near-axis passes, or None when not asked for.
    """
    a = np.ascontiguousarray(a, dtype=complex)
    b = np.ascontiguousarray(b, dtype=complex)
    with_passes = beyond is not None and near_axis
    steps = np.empty(a.shape[0])
    passes = np.zeros(a.shape[0], dtype=np.bool_)
    dist = np.abs(a[:, :, None] - b[:, None, :])  # (k, m left, m right)
    at = 0.0 if beyond is None else float(beyond)
    mods = (
        np.abs(a),
        np.abs(b),
        *((np.abs(a - at), np.abs(b - at)) if beyond is not None else (a.real,) * 2),
    )
    _kernel(a, b, dist, mods, float(floor), at, beyond is not None, with_passes, steps, passes)
    return steps, (passes if with_passes else None)
