"""Internal: ``Q = K1 E + K2`` of the squeal loop from its mobility, compiled (numba).

Why it is written here
----------------------
:func:`loopsqueal.loop.algebra.open_loop_matrices` forms ``Q`` in some fifteen numpy calls on stacks
of small matrices: four gathers of the blocks ``Y_tt, Y_tn, Y_nt, Y_nn``, an ``n_c x n_c`` solve per
frequency, three batched products. For a study's refinement rounds of a few dozen frequencies that
is ~0.1-0.15 ms a call, nearly all of it interpretation, and a Sprinter case makes ~15 calls (issue
15). The same algebra as one compiled loop costs a few microseconds:

* ``X = Y_nn^-1 Y_nt`` by Gaussian elimination with partial pivoting (LAPACK's ``zgesv`` pivots on
  ``|Re| + |Im|`` the same way; for one contact a division, as :func:`.algebra._solve_normal`);
* ``E = Y_tt - Y_tn X`` and ``Q = K1 E - K2c X`` (``B = -X``, thesis eqs 6.29, 7.33-7.42).

The sums run in another order than BLAS's, so ``Q`` agrees with the numpy formulation to rounding
(``tests/loop/test_open_loop_kernel.py``: 1e-13 of ``|Q|`` on random and study mobilities), not to
the bit. A singular ``Y_nn`` or a non-finite mobility is handed back to the numpy formulation,
whose error or NaN propagation stays the reference.
"""

from __future__ import annotations

import functools

import numpy as np

from loopsqueal.loop.algebra import normal_indices, open_loop_matrices, tangential_indices

__all__ = ["open_loop_q"]

#: Contacts up to which the compiled loop is used (beyond: the numpy formulation).
MAX_CONTACTS = 8


def _q_kernel(y, t_idx, n_idx, k1, k2v, q):
    """Fill ``q[p]``; return 0, or 1 for a zero pivot, 2 for a non-finite entry (q then unusable)."""
    n_pts = y.shape[0]
    nc = n_idx.size
    m = t_idx.size
    lu = np.empty((nc, nc), dtype=np.complex128)
    x = np.empty((nc, m), dtype=np.complex128)
    e = np.empty((m, m), dtype=np.complex128)
    for p in range(n_pts):
        for i in range(4 * nc):
            for j in range(4 * nc):
                v = y[p, i, j]
                if not (np.isfinite(v.real) and np.isfinite(v.imag)):
                    return 2
        for i in range(nc):
            for j in range(nc):
                lu[i, j] = y[p, n_idx[i], n_idx[j]]
            for j in range(m):
                x[i, j] = y[p, n_idx[i], t_idx[j]]
        for c in range(nc):
            piv = c
            best = abs(lu[c, c].real) + abs(lu[c, c].imag)
            for r in range(c + 1, nc):
                size = abs(lu[r, c].real) + abs(lu[r, c].imag)
                if size > best:
                    piv, best = r, size
            if best == 0.0:
                return 1
            if piv != c:
                for j in range(nc):
                    lu[c, j], lu[piv, j] = lu[piv, j], lu[c, j]
                for j in range(m):
                    x[c, j], x[piv, j] = x[piv, j], x[c, j]
            for r in range(c + 1, nc):
                factor = lu[r, c] / lu[c, c]
                for j in range(c + 1, nc):
                    lu[r, j] -= factor * lu[c, j]
                for j in range(m):
                    x[r, j] -= factor * x[c, j]
        for c in range(nc - 1, -1, -1):
            for j in range(m):
                acc = x[c, j]
                for r in range(c + 1, nc):
                    acc -= lu[c, r] * x[r, j]
                x[c, j] = acc / lu[c, c]
        for i in range(m):
            for j in range(m):
                acc = y[p, t_idx[i], t_idx[j]]
                for c in range(nc):
                    acc -= y[p, t_idx[i], n_idx[c]] * x[c, j]
                e[i, j] = acc
        for i in range(m):
            c_i = i // 3
            g = k2v[c_i, i % 3]
            for j in range(m):
                acc = 0.0j
                for l in range(m):
                    if k1[i, l] != 0.0:  # K1 is block-diagonal: 3 of the 3 n_c terms
                        acc += k1[i, l] * e[l, j]
                q[p, i, j] = acc - g * x[c_i, j]
    return 0


_COMPILED = None


@functools.lru_cache(maxsize=MAX_CONTACTS)
def _indices(n_c: int):
    t, n = tangential_indices(n_c), normal_indices(n_c)
    t.flags.writeable = n.flags.writeable = False
    return t, n


def _compiled():
    global _COMPILED
    if _COMPILED is None:
        from loopsqueal._jit import cached_njit

        _COMPILED = cached_njit(_q_kernel)
    return _COMPILED


def open_loop_q(mobility: np.ndarray, k1: np.ndarray, k2c_vectors: np.ndarray) -> np.ndarray:
    """Return ``Q`` of :func:`~loopsqueal.loop.algebra.open_loop_matrices` (its third output).

    Parameters
    ----------
    mobility : numpy.ndarray, shape (n, 4 n_c, 4 n_c), complex
        Total mobility [m/(N s) and mixed units].
    k1 : numpy.ndarray, shape (3 n_c, 3 n_c)
        Frictional impedance [N s/m].
    k2c_vectors : numpy.ndarray, shape (n_c, 3)
        ``mu + N0 dmu/df3`` per contact [-].

    Returns
    -------
    numpy.ndarray, shape (n, 3 n_c, 3 n_c), complex
        ``Q`` [-]; from the numpy formulation where the compiled loop does not apply (more than
        :data:`MAX_CONTACTS` contacts, another shape, a singular ``Y_nn``, a non-finite entry).
    """
    y = mobility
    n_c = y.shape[-1] // 4 if y.ndim == 3 else 0
    if (
        not 1 <= n_c <= MAX_CONTACTS
        or y.shape[1:] != (4 * n_c, 4 * n_c)
        or k1.shape != (3 * n_c, 3 * n_c)
        or k2c_vectors.shape != (n_c, 3)
    ):
        return open_loop_matrices(y, k1, k2c_vectors)[2]
    from loopsqueal._jit import call_compiled

    q = np.empty((y.shape[0], 3 * n_c, 3 * n_c), dtype=complex)
    code = call_compiled(
        _compiled(),
        np.ascontiguousarray(y, dtype=complex),
        *_indices(n_c),
        np.ascontiguousarray(k1, dtype=complex),
        np.ascontiguousarray(k2c_vectors, dtype=complex),
        q,
    )
    if code != 0:
        return open_loop_matrices(y, k1, k2c_vectors)[2]
    return q
