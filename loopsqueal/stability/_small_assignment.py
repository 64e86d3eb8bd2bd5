"""Internal: least-cost assignments of a stack of small square cost matrices, compiled with numba.

Why it is written here
----------------------
The eigenvalue tracking (:mod:`._tracking`) matches the eigenvalues of neighbouring frequencies by the
assignment of least total cost wherever the nearest-neighbour match is ambiguous -- about a third of
the ~1150 steps of a two-contact loop (6 eigenvalues), in a study for every case. scipy's
``linear_sum_assignment`` solves one matrix per call, and at 6 x 6 the call and its Python loop cost
~10 us a step, 10 % of a Sprinter study (issue 15); nothing batches it. For a matrix this small the
exact minimum is found faster by dynamic programming over the subsets of columns (the
Held-Karp-style recursion for the assignment problem: ``best[S]``, the least cost of giving the first
``|S|`` rows the columns ``S``, is ``min over c in S of best[S - {c}] + cost[|S| - 1, c]``), ``2^m m``
additions for order ``m``, compiled: ~1 us a step at ``m = 6``. The result is an optimal assignment,
as scipy's; where several are optimal (exactly equal costs) the two may pick different ones.
``tests/stability/test_small_assignment.py`` checks the costs against scipy's on random and tied
matrices.
"""

from __future__ import annotations

import numpy as np

from loopsqueal._jit import cached_njit, call_compiled

__all__ = ["MAX_ORDER", "assign"]

#: Largest order solved here (2^10 subsets); larger ones go to scipy.
MAX_ORDER = 10


def _assign_stack(cost):
    count, m = cost.shape[0], cost.shape[1]
    full = (1 << m) - 1
    best = np.empty(full + 1)
    choice = np.empty(full + 1, dtype=np.int64)
    rows = np.empty(full + 1, dtype=np.int64)  # popcount of every subset: the rows it has served
    rows[0] = 0
    for s in range(1, full + 1):
        rows[s] = rows[s >> 1] + (s & 1)
    out = np.empty((count, m), dtype=np.int64)
    for b in range(count):
        best[0] = 0.0
        for s in range(1, full + 1):
            best[s] = np.inf
        for s in range(full):
            if best[s] == np.inf:
                continue
            r = rows[s]
            for c in range(m):
                bit = 1 << c
                if s & bit:
                    continue
                total = best[s] + cost[b, r, c]
                if total < best[s | bit]:
                    best[s | bit] = total
                    choice[s | bit] = c
        s = full
        for r in range(m - 1, -1, -1):
            c = choice[s]
            out[b, r] = c
            s ^= 1 << c
    return out


_assign_stack = cached_njit(_assign_stack)


def assign(cost) -> np.ndarray:
    """Least-cost assignment of each cost matrix of a stack: row ``j`` to column ``out[k, j]``.

    Parameters
    ----------
    cost : array_like, shape (k, m, m)
        Finite real costs [any unit].

    Returns
    -------
    numpy.ndarray of int, shape (k, m)
        For each matrix, the column of every row in an assignment of least total cost (a permutation).
    """
    c = np.ascontiguousarray(cost, dtype=float)
    if c.ndim != 3 or c.shape[1] != c.shape[2]:
        raise ValueError(f"cost has shape {c.shape}: expected (k, m, m)")
    if c.shape[1] > MAX_ORDER or not np.isfinite(c).all():
        from scipy.optimize import linear_sum_assignment

        out = np.empty(c.shape[:2], dtype=np.int64)
        for k in range(c.shape[0]):
            rows, cols = linear_sum_assignment(c[k])
            out[k] = cols[np.argsort(rows)]
        return out
    return call_compiled(_assign_stack, c)
