"""Characteristic loci: every eigenvalue of Q(j omega), tracked continuously in frequency.

On a model the grid is refined until every locus is resolved (the resolution certificate of
:mod:`._adaptive`); on a fixed grid (frequency data) the unresolved bands are named in a warning. A sign
change that the root-finding finds to be no crossing is reported in ``rejected`` with its reason.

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

import warnings
from dataclasses import dataclass

import numpy as np

from loopsqueal.stability._adaptive import ResolutionWarning, resolution_message, resolved_source
from loopsqueal.stability._crossings import interpolate_crossings, locate_crossings
from loopsqueal.stability._source import as_source
from loopsqueal.stability._tracking import track_eigenvalues

__all__ = ["CharacteristicLociResponse", "characteristic_loci_response", "track_eigenvalues"]


@dataclass(frozen=True)
class CharacteristicLociResponse:
    """Result of :func:`characteristic_loci_response`.

    Attributes
    ----------
    freq_hz : (n,) grid [Hz]
    loci : (n, m) complex, eigenvalues of Q tracked continuously (one column per locus)
    crossing_freq_hz, crossing_value, crossing_locus : every real-axis crossing of every locus
    unstable_freq_hz : crossings beyond +1 [Hz]
    rejected : tuple of dict, sign changes of ``Im`` that are no crossing, each with ``freq_hz`` and
        ``reason`` (never dropped silently)
    certificate : dict, the grid's resolution certificate (:mod:`._adaptive`)
    warnings : tuple of str
    """

    freq_hz: np.ndarray
    loci: np.ndarray
    crossing_freq_hz: np.ndarray
    crossing_value: np.ndarray
    crossing_locus: np.ndarray
    rejected: tuple = ()
    certificate: dict | None = None
    warnings: tuple = ()

    @property
    def unstable_freq_hz(self) -> np.ndarray:
        return np.sort(self.crossing_freq_hz[self.crossing_value > 1.0])

    def plot(self, path=None):
        """Draw the loci in the complex plane (see :func:`loopsqueal.plots.plot_characteristic_loci`)."""
        from loopsqueal.plots import plot_characteristic_loci

        return plot_characteristic_loci(self, path)


def characteristic_loci_response(
    system,
    freq_hz=None,
    *,
    band_hz=None,
    jump_tolerance: float = 1e-6,
    warn: bool = True,
    min_crossing_value: float | None = None,
):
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
    warn : bool
        Emit a :class:`~._adaptive.ResolutionWarning` when the grid does not resolve the loci (always
        stored in ``warnings``).
    min_crossing_value : float, optional
        Locate only the crossings that can lie at or beyond this real value [-]: a bracket whose ends
        ``a``, ``b`` have ``max(Re a, Re b) + |b - a| < min_crossing_value`` is neither root-found nor
        reported. On a resolved grid a locus stays within its chord's length of both ends between
        them, so such a bracket cannot reach the value. The studies pass 1 (only crossings beyond +1
        decide stability); default None locates every crossing.

    Returns
    -------
    CharacteristicLociResponse
        On a model the grid is first refined until every locus is resolved (:mod:`._adaptive`).
    """
    src = resolved_source(as_source(system, freq_hz, band_hz))
    messages = _resolution_warnings(src, warn)
    f = src.freq_hz
    loci = track_eigenvalues(src.eigenvalues)
    # every bracket of every locus, as (locus, interval); the brackets of all loci are root-found
    # together (one batched evaluation of Q per iteration)
    sign_change = np.sign(loci.imag[:-1]) * np.sign(loci.imag[1:]) < 0  # (n-1, m)
    interval, locus = np.nonzero(sign_change)
    la, lb = loci[interval, locus], loci[interval + 1, locus]
    if min_crossing_value is not None:
        reach = np.maximum(la.real, lb.real) + np.abs(lb - la) >= float(min_crossing_value)
        interval, locus, la, lb = interval[reach], locus[reach], la[reach], lb[reach]
    fa, fb = f[interval], f[interval + 1]
    # the refinement works on bracket ends only: lay them out as a two-point "curve" per bracket
    f2 = np.stack([fa, fb], axis=1).ravel()
    l2 = np.stack([la, lb], axis=1).ravel()
    idx2 = 2 * np.arange(interval.size)
    rejected = []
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
        for k in np.setdiff1d(np.arange(interval.size), kept):
            rejected.append(
                {
                    "freq_hz": float(0.5 * (fa[k] + fb[k])),
                    "locus": int(locus[k]),
                    "reason": f"Im changes sign between {fa[k]:.6g} and {fb[k]:.6g} Hz but does not vanish "
                    "there: the tracking joined two eigenvalues (no crossing)",
                }
            )
    order = np.argsort(cf)
    return CharacteristicLociResponse(
        f,
        loci,
        np.asarray(cf, dtype=float)[order],
        np.asarray(cv, dtype=float)[order],
        np.asarray(cl, dtype=int)[order],
        tuple(rejected),
        src.certificate,
        tuple(messages),
    )


def _resolution_warnings(src, warn: bool) -> list:
    msg = resolution_message(src.certificate)
    if msg is None:
        return []
    if warn:
        warnings.warn(msg, ResolutionWarning, stacklevel=3)
    return [msg]
