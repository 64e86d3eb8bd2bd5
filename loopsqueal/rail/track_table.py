"""A track whose rail-frame mobilities are tabulated once and interpolated, certified against the exact model.

A Monte-Carlo study evaluates the same track at a few thousand frequencies per case -- a different set
in every case, because the grid follows the case's contact springs and the certificate of the
frequency criteria refines it where the loci move. The exact infinite-track Green's functions
(:mod:`~loopsqueal.rail.track`) cost about 7 us per frequency and 0.7 ms per call. But the rail-frame
mobility ``Y_0(x, f)`` at the head top depends on the distance ``x`` between the contacts along the
rail and on ``f`` only, not on the case: :class:`TabulatedTrack` tabulates it once per distance over
the study's band and interpolates it, so a case pays only the congruence to its contact points.

The table, per distance: a cubic spline (scipy's ``CubicSpline``, not-a-knot) of every entry of
``Y_0`` on uniform knots in ``ln f``, over the band widened by :data:`_MARGIN` so the spline's end
conditions stay outside it. It is **certified** when built: the exact model is evaluated at two
interior points of every knot interval (1/3 and 2/3 of it, where the error of a cubic between its
knots is largest) and the knot spacing is halved until every entry there is within ``tolerance``
(default 1e-9) of the exact value, relative to the geometric mean of the two point mobilities it
couples, ``sqrt(|Y_0,ii(0, f)| |Y_0,jj(0, f)|)`` (the units of the entries differ), or until at most
:data:`_EXACT_SHARE` of the intervals fail. The intervals that fail are marked, and frequencies in
them -- and outside the table -- are evaluated exactly. An error of 1e-9 in the rail mobility moves a
crossing of the loci by ~1e-9 of its value: far below what decides a case (``Re lambda > 1``).

Why our own evaluation: scipy's ``PPoly`` evaluates each of the complex channels separately and costs
more than the exact track; on uniform knots the evaluation is one index computation and one Horner
step for all entries at once.

Rational models of the track (:meth:`~loopsqueal.rail.track_block.TrackBlock.rational_model`) fit the
exact ``transfer_mobility``, which this class passes through unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline

from loopsqueal.rail.contact_map import ContactMap
from loopsqueal.rail.track import Track
from loopsqueal.validation import InputError, require_array

__all__ = ["TabulatedTrack", "RailFrameTable"]

#: Knot intervals of the first table tried, and the most a table gets (halving the spacing between).
_FIRST_INTERVALS = 4096
_MAX_INTERVALS = 32768
#: Share of failing intervals left to the exact model instead of halving the spacing of all of them.
_EXACT_SHARE = 0.01
#: Widening of the band in ln f on each side (the spline's end conditions lie outside the band).
_MARGIN = 0.02
#: Lowest frequency tabulated [Hz]; below it (a few points of a background grid) the model is exact.
_MIN_TABLE_HZ = 1.0


@dataclass(frozen=True, eq=False)
class RailFrameTable:
    """The certified table of ``Y_0(x, f)`` at one distance ``x`` (module docstring).

    Attributes
    ----------
    ln_f0 : float
        ``ln`` of the first knot [ln Hz].
    step : float
        Knot spacing in ``ln f`` [-].
    coefficients : (n_intervals, 4, n_entries) complex
        Cubic of each interval in its local variable ``t`` in [0, 1], highest power first.
    entries : (n_entries,) int
        Flat indices into the 6x6 matrix of the entries that are not identically zero.
    exact : (n_intervals,) bool
        Intervals that failed the certificate (evaluated exactly).
    max_error : float
        Largest balanced error found at the check points of the certified intervals [-].
    """

    ln_f0: float
    step: float
    coefficients: np.ndarray
    entries: np.ndarray
    exact: np.ndarray
    max_error: float

    @property
    def n_intervals(self) -> int:
        """Number of knot intervals."""
        return int(self.coefficients.shape[0])

    def locate(self, freq_hz):
        """Return the knot interval and local position of each frequency, and whether it is tabulated.

        Parameters
        ----------
        freq_hz : numpy.ndarray, shape (n,)
            Frequencies [Hz], > 0.

        Returns
        -------
        interval : numpy.ndarray, shape (n,), int
            Knot interval of each frequency, clipped to the table.
        t : numpy.ndarray, shape (n,)
            Local position in that interval [-], in [0, 1) inside the table.
        inside : numpy.ndarray, shape (n,), bool
            True where the frequency is inside the table and its interval is certified; elsewhere
            the caller evaluates the exact model.
        """
        u = (np.log(freq_hz) - self.ln_f0) / self.step
        k = np.floor(u).astype(int)
        inside = (k >= 0) & (k < self.n_intervals)
        k = np.clip(k, 0, self.n_intervals - 1)
        inside &= ~self.exact[k]
        return k, u - k, inside

    def evaluate(self, interval, t) -> np.ndarray:
        """Return the interpolated ``Y_0`` at local positions ``t`` of knot intervals ``interval``.

        Parameters
        ----------
        interval : numpy.ndarray, shape (n,), int
            Knot intervals, as returned by :meth:`locate`.
        t : numpy.ndarray, shape (n,)
            Local positions in those intervals [-], in [0, 1].

        Returns
        -------
        numpy.ndarray, shape (n, 6, 6), complex
            DOF order [ux, uy, uz, rx, ry, rz]; m/(N s), rad/(N m s), and m/(N m s) or rad/(N s) for
            the cross terms. Entries not in
            :attr:`entries` are zero.
        """
        c = self.coefficients[interval]  # (n, 4, k)
        tt = t[:, None]
        flat = ((c[:, 0] * tt + c[:, 1]) * tt + c[:, 2]) * tt + c[:, 3]
        out = np.zeros((t.size, 36), dtype=complex)
        out[:, self.entries] = flat
        return out.reshape(-1, 6, 6)


def _balanced_error(approx, exact, point) -> np.ndarray:
    """Largest entry error per frequency relative to ``sqrt(|Y_ii| |Y_jj|)`` of the point mobility."""
    d = np.sqrt(np.abs(np.einsum("nii->ni", point)))
    scale = d[:, :, None] * d[:, None, :]
    err = np.abs(approx - exact)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(scale > 0, err / np.where(scale > 0, scale, 1.0), np.where(err > 0, np.inf, 0.0))
    return rel.reshape(rel.shape[0], -1).max(axis=1)


def build_table(track: Track, distance_m: float, band_hz, tolerance: float) -> RailFrameTable:
    """Tabulate ``Y_0(distance_m, f)`` of ``track`` over ``band_hz`` [Hz] to ``tolerance`` (module doc)."""
    lo = np.log(max(band_hz[0], _MIN_TABLE_HZ)) - _MARGIN
    hi = np.log(band_hz[1]) + _MARGIN
    distances = np.array([0.0, distance_m]) if distance_m != 0.0 else np.array([0.0])
    n = _FIRST_INTERVALS
    while True:
        x = np.linspace(lo, hi, n + 1)
        _, y = track._mobilities(np.exp(x), distances)
        y_d = y[-1].reshape(n + 1, 36)
        entries = np.flatnonzero(np.any(y_d != 0.0, axis=0))
        spline = CubicSpline(x, y_d[:, entries], axis=0)
        h = x[1] - x[0]
        # PPoly coefficients (4, n, k) in (x - x_i); in t = (x - x_i) / h, highest power first
        coef = np.moveaxis(spline.c * (h ** np.arange(3, -1, -1))[:, None, None], 0, 1)
        checks = np.concatenate([x[:-1] + h / 3.0, x[:-1] + 2.0 * h / 3.0])
        _, yc = track._mobilities(np.exp(checks), distances)
        approx = np.zeros((checks.size, 36), dtype=complex)
        approx[:, entries] = spline(checks)
        err = _balanced_error(approx.reshape(-1, 6, 6), yc[-1], yc[0]).reshape(2, n).max(axis=0)
        fail = err > tolerance
        # done when at most _EXACT_SHARE of the intervals fail: those few are evaluated exactly
        if fail.mean() <= _EXACT_SHARE or 2 * n > _MAX_INTERVALS:
            return RailFrameTable(
                float(lo),
                float(h),
                np.ascontiguousarray(coef),
                entries,
                fail,
                float(err[~fail].max(initial=0.0)),
            )
        n *= 2


@dataclass(frozen=True)
class TabulatedTrack:
    """A :class:`~loopsqueal.rail.track.Track` whose contact mobilities come from certified tables.

    Meets what the loop asks of a track (``contact_mobility``, ``at_contacts``, ``transfer_mobility``,
    the block protocol at the nominal point). Equal (and hashable) by its track, band and tolerance, so
    rational fits are shared between the blocks of one study.

    Parameters
    ----------
    track : Track
        The exact track.
    band_hz : (float, float)
        Band of the tables [Hz]; frequencies outside it are evaluated exactly.
    tolerance : float
        Balanced relative error allowed at the certificate's check points [-].
    """

    track: Track
    band_hz: tuple
    tolerance: float = 1e-9
    _tables: dict = field(init=False, repr=False, compare=False, hash=False, default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.track, Track):
            raise InputError(f"track = {type(self.track).__name__}: expected a Track")
        band = require_array("band_hz", self.band_hz, shape=(2,), nonnegative=True)
        if not band[1] > max(band[0], _MIN_TABLE_HZ):
            raise InputError(f"band_hz = {tuple(band)}: expected an upper edge above {_MIN_TABLE_HZ} Hz")
        if not 0.0 < self.tolerance < 1e-3:
            raise InputError(f"tolerance = {self.tolerance!r}: expected a relative error in (0, 1e-3)")
        object.__setattr__(self, "band_hz", (float(band[0]), float(band[1])))

    @property
    def name(self) -> str:
        """The track's name."""
        return self.track.name

    def table(self, distance_m: float) -> RailFrameTable:
        """Return the certified table at ``distance_m`` (built on first use, then cached).

        Parameters
        ----------
        distance_m : float
            Response position minus force position along the rail [m] (rounded to 1e-12 m as key).

        Returns
        -------
        RailFrameTable
            The table of ``Y_0(distance_m, f)`` over :attr:`band_hz`, certified to :attr:`tolerance`.
        """
        key = round(float(distance_m), 12)
        if key not in self._tables:
            self._tables[key] = build_table(self.track, key, self.band_hz, self.tolerance)
        return self._tables[key]

    def rail_frame(self, freq_hz, distances_m) -> np.ndarray:
        """Return ``Y_0`` at the distances and frequencies: tabulated, exact where the table says so.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.
        distances_m : sequence of float, length m
            Response position minus force position along the rail [m].

        Returns
        -------
        numpy.ndarray, shape (m, n, 6, 6), complex
            The rail-frame mobility at the head top per distance, DOF order [ux, uy, uz, rx, ry, rz];
            m/(N s), rad/(N m s), and m/(N m s) or rad/(N s) for the cross terms.
        """
        f = np.asarray(freq_hz, dtype=float)
        out = np.empty((len(distances_m), f.size, 6, 6), dtype=complex)
        for j, x in enumerate(distances_m):
            tab = self.table(x)
            k, t, inside = tab.locate(f)
            out[j, inside] = tab.evaluate(k[inside], t[inside])
            if not inside.all():
                out[j, ~inside] = self.track._mobilities(f[~inside], np.array([x]))[1][0]
        return out

    def contact_mobility(self, freq_hz, offsets_m, angles_rad) -> np.ndarray:
        """Return the contact-DOF rail mobility as :meth:`Track.contact_mobility`, ``Y_0`` from tables.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.
        offsets_m : array_like, shape (n_c, 3)
            Contact positions relative to P0 in the nominal frame (x along the rail, y lateral, z down)
            [m].
        angles_rad : array_like, shape (n_c,)
            Contact angles theta about x [rad].

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c), complex
            Contact DOFs [x, y, z, spin]: m/(N s) for force-translation, rad/(N m s) for moment-spin,
            m/(N m s) and rad/(N s) for the cross terms. Block (i, j): velocity at contact i per force at
            contact j.
        """
        f = require_array("freq_hz", freq_hz, ndim=1, positive=True)
        cmap = self.contact_map(offsets_m, angles_rad)
        return cmap.apply(self.rail_frame(f, cmap.distances_m))

    def contact_map(self, offsets_m, angles_rad, rail_labels=None) -> ContactMap:
        """Return the map from :meth:`rail_frame` to the contact mobility, as :meth:`Track.contact_map`.

        Parameters
        ----------
        offsets_m : array_like, shape (n_c, 3)
            Contact positions relative to P0 of their own rail in the nominal frame [m].
        angles_rad : array_like, shape (n_c,)
            Contact angles theta about x [rad].
        rail_labels : sequence, optional
            Rail of each contact; contacts on different rails do not couple. Default: one rail.

        Returns
        -------
        ContactMap
            ``cmap.apply(table.rail_frame(f, cmap.distances_m))`` is :meth:`contact_mobility`.
        """
        # the geometry is the exact track's: only Y_0 comes from the tables (the loop's block keeps
        # the map, so the contact rows are made once per case, not once per evaluation)
        return self.track.contact_map(offsets_m, angles_rad, rail_labels)

    def transfer_mobility(self, freq_hz, distance_m: float) -> np.ndarray:
        """Return the exact :meth:`Track.transfer_mobility` (what the rational fits read).

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.
        distance_m : float
            Response position minus force position along x [m].

        Returns
        -------
        numpy.ndarray, shape (n, 6, 6), complex
            DOF order [ux, uy, uz, rx, ry, rz]; m/(N s), rad/(N m s), and m/(N m s) or rad/(N s) for
            the cross terms.
        """
        return self.track.transfer_mobility(freq_hz, distance_m)

    def point_mobility(self, freq_hz) -> np.ndarray:
        """Return the exact :meth:`Track.point_mobility` at P0.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 6, 6), complex
            DOF order [ux, uy, uz, rx, ry, rz]; m/(N s), rad/(N m s), and m/(N m s) or rad/(N s) for
            the cross terms.
        """
        return self.track.point_mobility(freq_hz)

    @property
    def n_dofs(self) -> int:
        """4, as :attr:`Track.n_dofs`."""
        return 4

    @property
    def is_passive(self) -> bool:
        """True, as the track."""
        return True

    def mobility(self, freq_hz) -> np.ndarray:
        """Return the contact-DOF mobility at the nominal point, angle 0, from the tables.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 4, 4), complex
            Contact DOFs [x, y, z, spin]: m/(N s) for force-translation, rad/(N m s) for moment-spin,
            m/(N m s) and rad/(N s) for the cross terms.
        """
        return self.contact_mobility(freq_hz, np.zeros((1, 3)), np.zeros(1))

    def at_contacts(self, points, rail_ids=None, *, name: str = "rail"):
        """Return the tabulated track at rail contact points as a :class:`~.track_block.TrackBlock`.

        Parameters
        ----------
        points : sequence of ContactPoint
            Rail contact positions (relative to the nominal point, x along the rail) and angles.
        rail_ids : sequence of str, optional
            Rail of each contact; all on one rail if None; contacts on different rails are decoupled
            (thesis eq. 7.9).
        name : str, optional
            Name of the block (default ``"rail"``), the prefix of its signal names.

        Returns
        -------
        TrackBlock
            The mobility block of this tabulated track at ``points``, 4 DOFs [x, y, z, spin] per
            contact.
        """
        from loopsqueal.rail.track_block import TrackBlock

        return TrackBlock.from_points(self, points, rail_ids, name)
