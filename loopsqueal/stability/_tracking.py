"""Internal: eigenvalues of a matrix function tracked continuously in frequency (the loci's curves).

The eigenvalues of neighbouring frequencies come in arbitrary order; joining them by index draws
false crossings. Each step is matched to the previous one by nearest neighbour, and by the assignment
of least total distance to the extrapolated loci (an exact minimum, :func:`_assign_steps`) wherever
the nearest-neighbour match is ambiguous, so each locus is a continuous curve.
"""

from __future__ import annotations

from itertools import permutations

import numpy as np

__all__ = ["track_eigenvalues"]


def track_eigenvalues(eigenvalues) -> np.ndarray:
    """Reorder a frequency-first stack of eigenvalues ``(n_freq, m)`` into continuous loci.

    Each step is matched to the previous one by nearest neighbour (vectorised); where that is not a
    one-to-one match, or is ambiguous (a second candidate within 3 times the nearest distance), the
    step is matched by the assignment of least total distance to the linear extrapolation of the
    loci and to their last values.

    The matches are found as maps between LAPACK's raw orderings of neighbouring steps (a matching
    does not depend on how the loci are numbered), so the ambiguous steps are solved in batches --
    every step whose previous step is already matched at once, by enumerating the ``m!``
    assignments for ``m <= 5`` and by :func:`._small_assignment.assign` (compiled; scipy's
    ``linear_sum_assignment`` beyond its order) for larger ``m`` -- and the loci follow by a parallel
    prefix composition of the maps.

    Parameters
    ----------
    eigenvalues : array_like, shape (n_freq, m)
        Eigenvalues at each frequency, in any order.

    Returns
    -------
    numpy.ndarray, shape (n_freq, m)
        The same eigenvalues, each column one continuous locus.
    """
    ev = np.array(eigenvalues, dtype=complex)
    n, m = ev.shape
    if n < 2 or m < 2:
        return ev
    dist = np.abs(ev[1:, None, :] - ev[:-1, :, None])  # (n-1, old j, new i)
    local = np.argmin(dist, axis=2)  # raw index at k+1 of the eigenvalue raw j at k
    part = np.sort(dist, axis=2)
    # a second candidate within 3x the nearest distance is ambiguous -- unless the candidates coincide
    # (exactly repeated eigenvalues, e.g. the zeros of a rank-deficient Q: either choice is the same)
    scale = np.abs(ev).max(axis=1)[1:, None]
    ambiguous = np.any((part[:, :, 1] < 3.0 * part[:, :, 0]) & (part[:, :, 1] > 1e-12 * scale), axis=1)
    one_to_one = np.all(np.sort(local, axis=1) == np.arange(m), axis=1)
    special = ambiguous | ~one_to_one
    step_map = local  # step_map[k, j]: raw index at k+1 of raw j at k
    todo = np.flatnonzero(special)
    known = ~special
    while todo.size:
        ready = todo[(todo == 0) | known[np.maximum(todo - 1, 0)]]
        step_map[ready] = _assign_steps(ev, step_map, ready)
        known[ready] = True
        todo = todo[~known[todo]]
    # cum[k] = step_map[k-1] o ... o step_map[0], by doubling (Hillis-Steele inclusive scan)
    cum = np.empty((n, m), dtype=int)
    cum[0] = np.arange(m)
    cum[1:] = step_map
    shift = 1
    while shift < n - 1:
        cum[1 + shift :] = np.take_along_axis(cum[1 + shift :], cum[1 : n - shift], axis=1)
        shift *= 2
    return np.take_along_axis(ev, cum, axis=1)


def _assign_steps(ev, step_map, steps) -> np.ndarray:
    """Least-cost matches of the steps ``k -> k+1`` in ``steps`` (their previous maps known).

    Cost of matching raw ``j`` at ``k`` to raw ``i`` at ``k+1``: distance to the linear extrapolation
    ``2 ev[k, j] - ev[k-1, pred(j)]`` plus distance to ``ev[k, j]`` (``pred = step_map[k-1]^-1``; no
    extrapolation at the first step). Returns the maps, shape (len(steps), m).
    """
    m = ev.shape[1]
    prev = ev[steps]  # (K, m) raw order at k
    before = np.empty_like(prev)
    first = steps == 0
    inner = steps[~first]
    inv = np.argsort(step_map[inner - 1], axis=1)  # raw at k -> raw at k-1
    before[~first] = np.take_along_axis(ev[inner - 1], inv, axis=1)
    before[first] = prev[first]
    pred = 2.0 * prev - before
    new = ev[steps + 1]
    cost = np.abs(new[:, None, :] - pred[:, :, None]) + np.abs(new[:, None, :] - prev[:, :, None])
    if m <= 5:
        perms = np.array(list(permutations(range(m))))  # (m!, m), lexicographic
        total = cost[:, np.arange(m)[None, :], perms].sum(axis=2)  # (K, m!)
        return perms[np.argmin(total, axis=1)]
    from loopsqueal.stability._small_assignment import assign  # numba: imported when first needed

    return assign(cost)
