"""Internal: a frequency grid refined until every eigenvalue locus is resolved -- the criteria's certificate.

The frequency criteria follow the eigenvalues of a matrix function ``M(j omega)`` (``Q`` for the loci
and the max-eigenvalue criterion; ``(I - K2)^-1 K1 E`` for the gain margin) and root-find their
real-axis crossings between grid points. A crossing is lost only if a locus moves so far between two
points that its path there is not the straight-ish arc the bracket assumes -- two crossings inside one
interval, or a loop around the origin. The grid is therefore refined wherever any eigenvalue moves by
more than :data:`MAX_RELATIVE_STEP` of its size between neighbouring points, whatever causes
it (a wheel mode, a rail resonance, a contact spring, a pole of ``Y_nn^-1``), by bisection, until no
interval does (the *resolution certificate*) or :data:`MAX_ROUNDS` rounds have run.

Why the constants are safe:

* :data:`MAX_RELATIVE_STEP` = 0.5: a chord of at most half the eigenvalue's modulus subtends at most
  ``2 asin(0.25)`` = 29 degrees at the origin, so between two points a resolved locus turns by far less
  than the 180 degrees that a second crossing of the real axis needs: each interval holds at most one
  crossing and the bracket's end values straddle it.
* The size is floored at ``floor`` (:data:`ABSOLUTE_FLOOR` = 0.5 for ``Q``): a locus below 0.5 at both
  ends of an interval then moves by at most 0.25 and stays below 0.75 between them -- it cannot reach
  +1, where only crossings decide instability. This is what certifies the loci's interpolation of the
  crossings of modulus below 0.5 (:data:`~._crossings.REFINE_MIN_MODULUS`); such crossings are still
  reported, to interpolation accuracy. The gain margin, whose critical gains are ``1 / mu`` for any real
  ``mu``, floors at a small size instead (:data:`~.margins._GAIN_FLOOR`).
* When only the crossings beyond a value ``c`` are wanted (``axis_beyond``: the studies keep the
  crossings beyond +1 and nothing else), the size is also at least the distance ``R`` to the ray
  ``[c, +inf)``: a locus moving by at most ``R / 2`` stays ``R / 2`` away from it, the floor's argument
  with the ray in place of the circle of radius 0.75. The loci left of ``Re lambda = c / 2`` are then
  resolved only as far as they could reach the ray; crossings of the real axis there are not certified
  (the studies keep none of them).

On a fixed grid (frequency data: nothing to refine) :func:`coarse_bands` names the bands where the
criterion fails, for a warning.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "MAX_RELATIVE_STEP",
    "ABSOLUTE_FLOOR",
    "MAX_ROUNDS",
    "ResolutionWarning",
    "refine_grid",
    "coarse_bands",
    "locus_steps",
    "AXIS_ROUNDS",
    "resolved_source",
    "resolution_message",
]


class ResolutionWarning(UserWarning):
    """A fixed frequency grid is too coarse to resolve the eigenvalue loci in some bands."""


#: Largest accepted move of an eigenvalue between neighbouring points, relative to its size.
MAX_RELATIVE_STEP = 0.5
#: Size below which an eigenvalue of Q is measured against this floor instead (it cannot reach +1).
ABSOLUTE_FLOOR = 0.5
#: Bisection rounds (each halves the offending intervals): 2^-14 of a 10 Hz background step is 0.6 mHz.
MAX_ROUNDS = 14


def _pair_tests(a, b, floor: float, beyond: float | None = None, *, near_axis: bool = True):
    """Relative steps and near-axis passes of intervals with end eigenvalues ``a``, ``b`` (k, m).

    One distance matrix serves both tests. The steps are :func:`locus_steps`': each eigenvalue's move
    (the distance ``d`` to the nearest eigenvalue at the other end) relative to its size.

    With ``beyond`` only the crossings of the real axis beyond ``beyond`` are wanted (the studies:
    +1), and two things change:

    * the size of an eigenvalue is at least its distance ``R`` to the ray ``[beyond, +inf)``: a locus
      that moves by at most ``R / 2`` stays ``R / 2`` away from the ray, so the interval cannot hold a
      wanted crossing, whatever the locus does elsewhere -- the floor's argument (module docstring)
      with the ray in place of the unit circle. It relaxes the test only where ``R`` exceeds
      ``|lambda|``: left of ``Re lambda = beyond / 2``, where the small loci near the origin and left of
      it would otherwise be resolved for crossings no criterion keeps (9 % fewer points on the
      Sprinter study);
    * the passes (``near_axis``; None without ``beyond``) say which intervals may hide two crossings
      of the real axis beyond ``beyond``: an eigenvalue whose move ``d`` exceeds its distance to the
      real axis at an end, on the same side of the axis at both ends and within ``d`` of the axis right
      of ``beyond``, can dip across the axis and back inside the interval -- two crossings and no sign
      change to bracket them. The relative-step test cannot see this (a locus near ``|lambda| = 1`` may
      move by 0.5 in an interval), so :func:`refine_grid` bisects such intervals too until the move is
      smaller than the distance to the axis (Sirio, tread contact, case 105: two crossings beyond +1,
      11 Hz apart between 2288 and 2300 Hz, inside one 50 Hz interval).

    No test on the two ends sees a dip after which the locus returns to where it was (a whole
    resonance circle between two points): that is what the density of the seed grid is for.

    Computed in one compiled loop (:mod:`._pair_kernel`, the same operations as the numpy
    formulation its test keeps).
    """
    from loopsqueal.stability._pair_kernel import pair_tests  # numba: imported when first needed

    return pair_tests(a, b, floor, beyond, near_axis)


def locus_steps(eigenvalues, floor: float, beyond: float | None = None) -> np.ndarray:
    """Largest relative move per interval of the eigenvalues, shape (n_freq - 1,).

    The move of the set is measured without tracking, as the Hausdorff distance between the
    eigenvalues at the two ends (each eigenvalue's distance to the nearest one at the other end, the
    largest of them), relative to the eigenvalue's size floored at ``floor``: a locus that moves by
    ``d`` moves the set by at most ``d``, and a set that moves by ``d`` has a locus moving by ``d``.

    Parameters
    ----------
    eigenvalues : array_like, shape (n_freq, m)
        Eigenvalues at each frequency, in any order.
    floor : float
        Size below which an eigenvalue's move is measured against ``floor`` [-].
    beyond : float, optional
        Only crossings of the real axis beyond this value are wanted: sizes are at least the distance
        to the ray ``[beyond, +inf)`` (:func:`_pair_tests`). None: every crossing.

    Returns
    -------
    numpy.ndarray, shape (n_freq - 1,)
        The largest relative move in each interval [-].
    """
    ev = np.asarray(eigenvalues)
    if ev.shape[0] < 2 or ev.shape[1] == 0:
        return np.zeros(max(ev.shape[0] - 1, 0))
    return _pair_tests(ev[:-1], ev[1:], floor, beyond, near_axis=False)[0]


#: Bisection rounds of the near-axis test (:func:`_pair_tests`): 1/64 of a seed interval at most.
AXIS_ROUNDS = 6


def refine_grid(
    freq_hz,
    matrices,
    evaluate,
    *,
    floor: float = ABSOLUTE_FLOOR,
    max_rounds: int = MAX_ROUNDS,
    axis_beyond: float | None = None,
):
    """Bisect the grid until every eigenvalue moves by at most ``MAX_RELATIVE_STEP`` between points.

    Parameters
    ----------
    freq_hz : (n,) sorted grid [Hz]
    matrices : (n, m, m) ``M`` on the grid
    evaluate : callable ``freq_hz -> (k, m, m)``
    floor : float
        Size floor of the relative step (module docstring).
    axis_beyond : float, optional
        Only the crossings of the real axis beyond this value are wanted (:func:`_pair_tests`): the
        sizes are at least the distance to the ray beyond it, and the intervals where an eigenvalue
        passes the real axis beyond it closer than it moves are bisected too, for
        :data:`AXIS_ROUNDS` rounds at most. None: every crossing is resolved.

    Returns
    -------
    freq_hz, matrices, eigenvalues, worst : the refined grid, ``M`` and its eigenvalues on it, and the
        largest relative step left (<= MAX_RELATIVE_STEP when certified)

    Notes
    -----
    Only the intervals that fail are bisected, and only their two halves are checked again: one batched
    evaluation of ``M`` per round, at the midpoints of the failing intervals.
    """
    from loopsqueal.stability._small_eigvals import eigvals  # numba: imported when first needed

    f = np.asarray(freq_hz, dtype=float)
    mats = np.asarray(matrices)
    ev = eigvals(mats)
    if ev.shape[0] < 2 or ev.shape[1] == 0:
        return f, mats, ev, 0.0
    steps, passes = _pair_tests(ev[:-1], ev[1:], floor, axis_beyond)
    fails = steps > MAX_RELATIVE_STEP
    if passes is not None:
        fails |= passes
    # the largest step of the final grid, kept as the intervals are settled (each final interval is
    # tested once, where it is made: no pass over the whole grid at the end)
    worst = float(steps[~fails].max(initial=0.0))
    bad = np.flatnonzero(fails)
    # failing intervals as (left f, left eigenvalues, right f, right eigenvalues, their steps)
    lf, le, rf, re, ls = f[bad], ev[bad], f[bad + 1], ev[bad + 1], steps[bad]
    new_f, new_m, new_e = [], [], []
    for round_ in range(max_rounds):
        keep = rf - lf > 1e-12 * rf
        worst = max(worst, float(ls[~keep].max(initial=0.0)))  # too narrow to bisect: final as they are
        lf, le, rf, re = lf[keep], le[keep], rf[keep], re[keep]
        if lf.size == 0:
            break
        mf = 0.5 * (lf + rf)
        mm = evaluate(mf)
        me = eigvals(mm)
        new_f.append(mf)
        new_m.append(mm)
        new_e.append(me)
        near_axis = round_ < AXIS_ROUNDS - 1
        left, pass_l = _pair_tests(le, me, floor, axis_beyond, near_axis=near_axis)
        right, pass_r = _pair_tests(me, re, floor, axis_beyond, near_axis=near_axis)
        bl, br = left > MAX_RELATIVE_STEP, right > MAX_RELATIVE_STEP
        if pass_l is not None:
            bl |= pass_l
            br |= pass_r
        worst = max(worst, float(left[~bl].max(initial=0.0)), float(right[~br].max(initial=0.0)))
        lf, le, rf, re, ls = (
            np.concatenate([lf[bl], mf[br]]),
            np.concatenate([le[bl], me[br]]),
            np.concatenate([mf[bl], rf[br]]),
            np.concatenate([me[bl], re[br]]),
            np.concatenate([left[bl], right[br]]),
        )
    worst = max(worst, float(ls.max(initial=0.0)))  # the rounds ran out: what still fails is final
    if new_f:
        f = np.concatenate([f, *new_f])
        mats = np.concatenate([mats, *new_m])
        ev = np.concatenate([ev, *new_e])
        order = np.argsort(f, kind="stable")
        f, mats, ev = f[order], mats[order], ev[order]
    return f, mats, ev, worst


def coarse_bands(
    freq_hz, eigenvalues, floor: float = ABSOLUTE_FLOOR, beyond: float | None = None
) -> list[tuple[float, float]]:
    """Merged bands [Hz] of a fixed grid whose intervals move an eigenvalue by more than allowed
    (:func:`locus_steps` with ``floor`` and ``beyond``)."""
    f = np.asarray(freq_hz, dtype=float)
    bad = np.flatnonzero(locus_steps(eigenvalues, floor, beyond) > MAX_RELATIVE_STEP)
    bands: list[list[float]] = []
    for i in bad:
        if bands and bands[-1][1] >= f[i]:
            bands[-1][1] = float(f[i + 1])
        else:
            bands.append([float(f[i]), float(f[i + 1])])
    return [(a, b) for a, b in bands]


def resolved_source(src, *, floor: float = ABSOLUTE_FLOOR, axis_beyond: float | None = None):
    """Return ``src`` on a grid that resolves its loci, with ``src.certificate`` set (once).

    With a model behind ``src`` the grid is refined (:func:`refine_grid`, with ``axis_beyond`` passed
    on: the studies pass 1, they keep only crossings beyond +1, and no pair of them may hide in one
    interval); on a fixed grid the bands it fails to resolve are listed (for ``axis_beyond`` too).
    ``certificate``: ``refined`` (bool), ``points``,
    ``max_relative_step`` (the criterion's worst interval; <= ``MAX_RELATIVE_STEP`` when resolved),
    ``resolved`` (bool) and ``coarse_bands_hz`` (the unresolved bands, [(lo, hi)]).
    """
    from loopsqueal.stability._source import OpenLoopSource

    if getattr(src, "certificate", None) is not None:
        return src
    if src.can_refine:
        f, q, ev, worst = refine_grid(
            src.freq_hz, src.open_loop, src.evaluate, floor=floor, axis_beyond=axis_beyond
        )
        out = OpenLoopSource(f, q, src.evaluate, src.q_at_infinity)
        out._eigenvalues = ev
        bands = coarse_bands(f, ev, floor, axis_beyond) if worst > MAX_RELATIVE_STEP else []
        refined = True
    else:
        out, ev = src, src.eigenvalues
        steps = locus_steps(ev, floor, axis_beyond)
        worst = float(steps.max(initial=0.0))
        bands = coarse_bands(src.freq_hz, ev, floor, axis_beyond)
        refined = False
    out.certificate = {
        "refined": refined,
        "points": int(out.freq_hz.size),
        "max_relative_step": worst,
        "resolved": not bands,
        "coarse_bands_hz": bands,
    }
    return out


def resolution_message(certificate) -> str | None:
    """The warning text for an unresolved grid, or None."""
    bands = certificate["coarse_bands_hz"]
    if not bands:
        return None
    shown = ", ".join(f"{a:.6g}-{b:.6g}" for a, b in bands[:6])
    more = f" and {len(bands) - 6} more" if len(bands) > 6 else ""
    how = "refinement stopped" if certificate["refined"] else "fixed grid"
    return (
        f"the grid does not resolve the eigenvalue loci in {len(bands)} band(s) [Hz]: {shown}{more} "
        f"({how}; an eigenvalue moves up to {certificate['max_relative_step']:.2g} of its size between "
        f"points, {MAX_RELATIVE_STEP:g} allowed): crossings there may be missed -- give a finer grid there"
    )
