"""Internal: eigenvalues of stacks of small complex matrices, compiled with numba.

Why it is written here
----------------------
The frequency criteria take the eigenvalues of ``Q(j omega)`` -- 6 x 6 for two contacts -- at about a
thousand frequencies per loop, and a study does it for every case: numpy's ``eigvals`` (LAPACK's
``zgeev``, one call per matrix) was 35-40 % of a Sprinter study's time (issue 15). For a matrix that
small, ``zgeev`` spends most of its ~15-20 us outside the arithmetic: the workspace and block-size
queries, the general balancing with permutations, the Schur-form bookkeeping of ``zhseqr`` and
``zlahqr``, all of it paid per matrix. numpy and scipy offer no batched small-matrix eigensolver, and
numba's ``np.linalg.eigvals`` calls the same ``zgeev`` (measured: as slow). The algorithm below is the
textbook one, compiled with numba, for eigenvalues only (no Schur vectors), about 2.5 times faster on
the study's matrices:

1. balancing by diagonal similarity with powers of two (Parlett & Reinsch, 1969; LAPACK ``zgebal``'s
   scaling step, with ``cabs1`` norms): the loop matrices mix units (spin rows are ~1e-6 of the
   force rows), and an unbalanced matrix loses the small eigenvalues' accuracy;
2. reduction to upper Hessenberg form by Householder reflections (Golub & Van Loan, *Matrix
   Computations*, 4th ed., Algorithm 7.4.2);
3. the implicitly shifted single-shift QR iteration on the active block, with Wilkinson's shift, LAPACK
   ``zlahqr``'s deflation test on each subdiagonal and its exceptional shift every tenth iteration
   (Golub & Van Loan, section 7.5; the cyclic permutation matrix, on which Wilkinson's shift
   stalls, is in the tests).

Both methods are backward stable: each eigenvalue set is exact for a matrix within a few ``eps ||A||``
of ``A``. ``tests/stability/test_small_eigvals.py`` checks them against LAPACK on random matrices and
against mpmath's eigenvalues at 40 digits on the study's loop matrices and on unfriendly ones
(defective, repeated, graded, zero, permutation). The eigenvalues come in another order than
LAPACK's; no caller depends on the order (the tracking and the interval tests match sets).

What falls back to LAPACK
-------------------------
Matrices larger than :data:`MAX_ORDER` (LAPACK's blocked algorithms are the right tool there), stacks
of fewer than :data:`MIN_BATCH` matrices (the call is not worth the dispatch), real or non-finite
input (numpy's behaviour, error included, is kept), and any matrix whose iteration has not converged
after ``30 n`` sweeps (LAPACK's own limit) -- so the result is never worse than ``numpy.linalg.eigvals``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from loopsqueal._jit import cached_njit, call_compiled

__all__ = ["MAX_ORDER", "MIN_BATCH", "eigvals"]

#: Largest matrix order computed here; larger ones go to LAPACK.
MAX_ORDER = 8
#: Smallest stack computed here; smaller ones go to LAPACK.
MIN_BATCH = 8

_EPS = float(np.finfo(np.float64).eps)
_SAFE_MIN = float(np.finfo(np.float64).tiny)


def _cabs1(z):
    return abs(z.real) + abs(z.imag)


_cabs1 = njit(inline="always")(_cabs1)


def _balance(h, n):
    """Scale rows and columns of ``h`` by powers of two until their off-diagonal norms are within a
    factor of two (a similarity: the eigenvalues are unchanged, and exactly: no rounding)."""
    for _sweep in range(64):
        changed = False
        for i in range(n):
            c = 0.0
            r = 0.0
            for j in range(n):
                if j != i:
                    c += _cabs1(h[j, i])
                    r += _cabs1(h[i, j])
            if c == 0.0 or r == 0.0:
                continue
            total = c + r
            f = 1.0
            while c < 0.5 * r:
                f *= 2.0
                c *= 2.0
                r *= 0.5
            while c >= 2.0 * r:
                f *= 0.5
                c *= 0.5
                r *= 2.0
            if c + r < 0.95 * total:
                changed = True
                for j in range(n):
                    h[i, j] /= f
                    h[j, i] *= f
        if not changed:
            return


def _hessenberg(h, v, n):
    """Reduce ``h`` to upper Hessenberg form in place by Householder reflections."""
    for k in range(n - 2):
        tail = 0.0
        for i in range(k + 2, n):
            tail += h[i, k].real ** 2 + h[i, k].imag ** 2
        if tail == 0.0:
            continue
        x0 = h[k + 1, k]
        a0 = abs(x0)
        norm = np.sqrt(tail + a0 * a0)
        phase = x0 / a0 if a0 > 0.0 else 1.0 + 0.0j
        for i in range(k + 1, n):
            v[i] = h[i, k]
        v[k + 1] += phase * norm  # v = x - alpha e1 with alpha = -phase |x|: no cancellation
        vv = 0.0
        for i in range(k + 1, n):
            vv += v[i].real ** 2 + v[i].imag ** 2
        beta = 2.0 / vv
        for j in range(k, n):  # h = (I - beta v v^H) h
            t = 0.0j
            for i in range(k + 1, n):
                t += v[i].conjugate() * h[i, j]
            t *= beta
            for i in range(k + 1, n):
                h[i, j] -= t * v[i]
        for i in range(n):  # h = h (I - beta v v^H)
            t = 0.0j
            for j in range(k + 1, n):
                t += h[i, j] * v[j]
            t *= beta
            for j in range(k + 1, n):
                h[i, j] -= t * v[j].conjugate()
        h[k + 1, k] = -phase * norm
        for i in range(k + 2, n):
            h[i, k] = 0.0j


def _wilkinson_shift(h, hi):
    """The eigenvalue of the trailing 2 x 2 block of the active block nearer its last diagonal entry."""
    a = h[hi - 1, hi - 1]
    b = h[hi - 1, hi]
    c = h[hi, hi - 1]
    d = h[hi, hi]
    half = 0.5 * (a - d)
    root = np.sqrt(half * half + b * c)
    mean = 0.5 * (a + d)
    s1 = mean + root
    s2 = mean - root
    return s1 if abs(s1 - d) <= abs(s2 - d) else s2


def _qr_sweep(h, lo, hi, shift):
    """One implicitly shifted QR step on rows and columns ``lo..hi`` (a bulge chased by rotations)."""
    x = h[lo, lo] - shift
    y = h[lo + 1, lo]
    for k in range(lo, hi):
        if k > lo:
            x = h[k, k - 1]
            y = h[k + 1, k - 1]
        ay = abs(y)
        if ay == 0.0:
            continue
        ax = abs(x)
        r = np.sqrt(ax * ax + ay * ay)
        if ax == 0.0:
            c = 0.0
            s = 1.0 + 0.0j
            lead = y
        else:
            c = ax / r
            s = (x / ax) * y.conjugate() / r
            lead = (x / ax) * r
        if k > lo:
            h[k, k - 1] = lead
            h[k + 1, k - 1] = 0.0j
            first = k
        else:
            first = lo
        for j in range(first, hi + 1):  # rows k, k+1: G h
            t1 = h[k, j]
            t2 = h[k + 1, j]
            h[k, j] = c * t1 + s * t2
            h[k + 1, j] = c * t2 - s.conjugate() * t1
        for i in range(lo, min(k + 2, hi) + 1):  # columns k, k+1: h G^H
            t1 = h[i, k]
            t2 = h[i, k + 1]
            h[i, k] = c * t1 + s.conjugate() * t2
            h[i, k + 1] = c * t2 - s * t1


def _eigvals_one(a, h, v, out, max_sweeps):
    """Eigenvalues of ``a`` into ``out``; False when the iteration did not converge."""
    n = a.shape[0]
    for i in range(n):
        for j in range(n):
            h[i, j] = a[i, j]
    _balance(h, n)
    _hessenberg(h, v, n)
    hi = n - 1
    its = 0
    sweeps = 0
    while hi >= 0:
        lo = hi
        while lo > 0:  # the lowest row of the active block: the first negligible subdiagonal above hi
            sub = _cabs1(h[lo, lo - 1])
            ref = _cabs1(h[lo - 1, lo - 1]) + _cabs1(h[lo, lo])
            if ref == 0.0:
                if lo >= 2:
                    ref += abs(h[lo - 1, lo - 2].real)
                if lo + 1 < n:
                    ref += abs(h[lo + 1, lo].real)
            if sub <= max(_SAFE_MIN, _EPS * ref):
                h[lo, lo - 1] = 0.0j
                break
            lo -= 1
        if lo == hi:  # a 1 x 1 block: an eigenvalue
            out[hi] = h[hi, hi]
            hi -= 1
            its = 0
            continue
        if sweeps >= max_sweeps:
            return False
        its += 1
        sweeps += 1
        if its % 10 == 0:  # zlahqr's exceptional shift
            shift = h[hi, hi] + 0.75 * abs(h[hi, hi - 1].real)
        else:
            shift = _wilkinson_shift(h, hi)
        _qr_sweep(h, lo, hi, shift)
    return True


def _eigvals_stack(a, sweeps_per_order):
    count, n = a.shape[0], a.shape[1]
    out = np.empty((count, n), dtype=np.complex128)
    ok = np.empty(count, dtype=np.bool_)
    h = np.empty((n, n), dtype=np.complex128)
    v = np.empty(n, dtype=np.complex128)
    for b in range(count):
        ok[b] = _eigvals_one(a[b], h, v, out[b], sweeps_per_order * n)
    return out, ok


_balance = njit(inline="always")(_balance)
_hessenberg = njit(_hessenberg)
_wilkinson_shift = njit(_wilkinson_shift)
_qr_sweep = njit(_qr_sweep)
_eigvals_one = njit(_eigvals_one)
_eigvals_stack = cached_njit(_eigvals_stack)

#: Sweeps per matrix order before a matrix goes to LAPACK (zlahqr's limit).
SWEEPS_PER_ORDER = 30


def eigvals(a, *, sweeps_per_order: int = SWEEPS_PER_ORDER) -> np.ndarray:
    """Eigenvalues of a stack of square matrices, as ``numpy.linalg.eigvals`` (module docstring).

    Parameters
    ----------
    a : array_like, shape (..., m, m)
        The matrices.
    sweeps_per_order : int
        QR sweeps per matrix order before a matrix is handed to LAPACK (tests set 0 to exercise the
        fallback).

    Returns
    -------
    numpy.ndarray, shape (..., m)
        The eigenvalues of each matrix, in no particular order; complex for complex input, numpy's
        result for the input it handles itself (module docstring).
    """
    a = np.asarray(a)
    if (
        a.ndim < 2
        or not np.iscomplexobj(a)
        or a.shape[-1] > MAX_ORDER
        or a.shape[-1] != a.shape[-2]
        or a.size // max(a.shape[-1] ** 2, 1) < MIN_BATCH
        or not np.isfinite(a).all()
    ):
        return np.linalg.eigvals(a)
    m = a.shape[-1]
    flat = np.ascontiguousarray(a.reshape(-1, m, m), dtype=np.complex128)
    out, ok = call_compiled(_eigvals_stack, flat, int(sweeps_per_order))
    if not ok.all():
        out[~ok] = np.linalg.eigvals(flat[~ok])
    return out.reshape(a.shape[:-1])
