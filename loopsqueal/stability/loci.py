"""Characteristic loci: every eigenvalue of Q(j omega), tracked continuously in frequency.

The eigenvalues LAPACK returns at neighbouring frequencies come in arbitrary order; joining them by
index draws false crossings. Here each step is matched to the previous one by nearest neighbour, and
by the assignment of least total distance to the extrapolated loci (Hungarian algorithm) wherever the
nearest-neighbour match is ambiguous, so each locus is a continuous curve. A locus crossing the real
axis beyond +1 flags an
instability (the positive-feedback form of the eigenlocus criterion, thesis 6.3.2); the crossings
are located by root-finding on the tracked locus (crossings of loci smaller than 0.5 in modulus at
both ends of their grid interval, which cannot reach +1, are interpolated).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import permutations

import numpy as np
from scipy.optimize import linear_sum_assignment

from loopsqueal.stability._crossings import interpolate_crossings, locate_crossings
from loopsqueal.stability._source import as_source

__all__ = ["CharacteristicLociResponse", "characteristic_loci_response", "track_eigenvalues"]


def track_eigenvalues(eigenvalues) -> np.ndarray:
    """Reorder a frequency-first stack of eigenvalues ``(n_freq, m)`` into continuous loci.

    Each step is matched to the previous one by nearest neighbour (vectorised); where that is not a
    one-to-one match, or is ambiguous (a second candidate within 3 times the nearest distance), the
    step is matched by the Hungarian algorithm on the distance to the linear extrapolation of the
    loci and to their last values.

    The matches are found as maps between LAPACK's raw orderings of neighbouring steps (a matching
    does not depend on how the loci are numbered), so the ambiguous steps are solved in batches --
    every step whose previous step is already matched at once, by enumerating the ``m!``
    assignments for ``m <= 5`` -- and the loci follow by a parallel prefix composition of the maps.
    """
    ev = np.array(eigenvalues, dtype=complex)
    n, m = ev.shape
    if n < 2 or m < 2:
        return ev
    dist = np.abs(ev[1:, None, :] - ev[:-1, :, None])  # (n-1, old j, new i)
    local = np.argmin(dist, axis=2)  # raw index at k+1 of the eigenvalue raw j at k
    part = np.sort(dist, axis=2)
    ambiguous = np.any(part[:, :, 1] < 3.0 * part[:, :, 0], axis=1)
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
    out = np.empty((steps.size, m), dtype=int)
    for q in range(steps.size):
        rows, cols = linear_sum_assignment(cost[q])
        out[q] = cols[np.argsort(rows)]
    return out


@dataclass(frozen=True)
class CharacteristicLociResponse:
    """Result of :func:`characteristic_loci_response`.

    Attributes
    ----------
    freq_hz : (n,) grid [Hz]
    loci : (n, m) complex, eigenvalues of Q tracked continuously (one column per locus)
    crossing_freq_hz, crossing_value, crossing_locus : every real-axis crossing of every locus
    unstable_freq_hz : crossings beyond +1 [Hz]
    """

    freq_hz: np.ndarray
    loci: np.ndarray
    crossing_freq_hz: np.ndarray
    crossing_value: np.ndarray
    crossing_locus: np.ndarray

    @property
    def unstable_freq_hz(self) -> np.ndarray:
        return np.sort(self.crossing_freq_hz[self.crossing_value > 1.0])

    def plot(self, path=None):
        """Draw the loci in the complex plane (see :func:`loopsqueal.plots.plot_characteristic_loci`)."""
        from loopsqueal.plots import plot_characteristic_loci

        return plot_characteristic_loci(self, path)


def characteristic_loci_response(system, freq_hz=None, *, band_hz=None, jump_tolerance: float = 1e-6):
    """Track all eigenvalues of ``Q(j omega)`` and find where each crosses the real axis.

    Parameters
    ----------
    system : SquealLoop, LoopResponse or (freq_hz, Q)
        The open loop; with a SquealLoop crossings are found by root-finding.
    freq_hz : array_like, optional
        Grid [Hz]; default the mode-aware grid.
    band_hz : (float, float), optional
        Band for the default grid [Hz].
    jump_tolerance : float
        Relative ``|Im|`` at a root above which the sign change is not a crossing [-].
    """
    src = as_source(system, freq_hz, band_hz)
    f = src.freq_hz
    loci = track_eigenvalues(src.eigenvalues)
    # every bracket of every locus, as (locus, interval); the brackets of all loci are root-found
    # together (one batched evaluation of Q per iteration)
    sign_change = np.sign(loci.imag[:-1]) * np.sign(loci.imag[1:]) < 0  # (n-1, m)
    interval, locus = np.nonzero(sign_change)
    fa, fb = f[interval], f[interval + 1]
    la, lb = loci[interval, locus], loci[interval + 1, locus]
    # the refinement works on bracket ends only: lay them out as a two-point "curve" per bracket
    f2 = np.stack([fa, fb], axis=1).ravel()
    l2 = np.stack([la, lb], axis=1).ravel()
    idx2 = 2 * np.arange(interval.size)
    if src.evaluate is None:
        cf, cv = interpolate_crossings(f2, l2, idx2)
        cl = locus
    else:

        def pick(x, k):
            t = (x - fa[k]) / (fb[k] - fa[k])
            guess = la[k] + t * (lb[k] - la[k])
            ev = np.linalg.eigvals(src.evaluate(x))
            return ev[np.arange(x.size), np.argmin(np.abs(ev - guess[:, None]), axis=1)]

        cf, cv, kept = locate_crossings(f2, l2, idx2, pick, jump_tolerance=jump_tolerance, return_index=True)
        cl = locus[kept]
    order = np.argsort(cf)
    return CharacteristicLociResponse(
        f,
        loci,
        np.asarray(cf, dtype=float)[order],
        np.asarray(cv, dtype=float)[order],
        np.asarray(cl, dtype=int)[order],
    )
