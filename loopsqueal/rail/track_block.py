"""A track seen at the rail contact points: a mobility block, with its certified rational model.

:class:`TrackBlock` is what ``Track.at_contacts`` returns and what the loop holds for a track rail: the
exact infinite-track mobility at the stacked contact DOFs ``[x, y, z, spin]`` (thesis eqs 6.26-6.27,
7.15-7.19; contacts on different rails have zero cross mobility, eq. 7.9). The analytic track is known
on the imaginary axis only -- its hysteretic loss factors have no unique continuation to complex ``s``
-- so the block has no ``mobility_at`` of its own. For exact closed-loop poles it offers
:meth:`TrackBlock.rational_model`: a stable, passive (Hamiltonian-certified) rational model of the
same contact mobility, built as

* for contacts at one position along the rail: one vector fit of the track's mobility *in the rail
  frame* (6 DOFs, :func:`~loopsqueal.rail.rational_track.fit_track_rail_frame`), cached per track,
  position and band -- so every case of a study that moves the contacts across the head or changes
  their angles reuses one fit -- taken to the contact points by the congruence ``Y_c = T Y_0 T^T`` of
  the rigid transformation (Appendix A), which keeps the poles and keeps passivity
  (``Re T Y T^T = T Re(Y) T^T >= 0``);
* for contacts at several positions, or when the congruence misses 3 % at the contacts: a fit of the
  contact mobility itself (:meth:`TrackBlock.rational_model`).

Its error against the exact track at the contact points over the band is measured and reported.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from loopsqueal.frames import ContactPoint, contact_transformation
from loopsqueal.rail.rail_groups import RailGroups
from loopsqueal.validation import InputError, require_array

__all__ = ["TrackBlock", "DEFAULT_RAIL_FIT_BAND_HZ"]

#: Default band of the rational model [Hz]: the fit needs data well beyond the squeal band to pin the
#: feed-through and the out-of-band poles (narrow bands fail the passivity check; timedomain issue 7).
DEFAULT_RAIL_FIT_BAND_HZ = (200.0, 6000.0)

#: Rational models shared by blocks of one track at the same contact geometry (a parameter sweep builds
#: many loops whose rail is the same): the last ``_SHARED_SIZE`` of them.
_SHARED: dict = {}
_SHARED_SIZE = 32

#: Error of the rational model at the contacts above which a warning is issued: the 2 % target of the
#: track fits (timedomain, issue 7), with room for the congruence to the contact points.
_FIT_WARN_ERROR = 0.03


@dataclass(frozen=True, eq=False)
class TrackBlock:
    """A track model at ``n_c`` rail contact points (a mobility block).

    Parameters
    ----------
    track : Track
        Anything with ``contact_mobility(freq_hz, offsets_m (n, 3), angles_rad (n,))``.
    offsets_m : array_like, shape (n_c, 3)
        Rail contact positions relative to the rail's nominal point [m] (x along the rail).
    angles_rad : array_like, shape (n_c,)
        Contact angles [rad].
    rail_ids : sequence of str, optional
        Rail of each contact; contacts on different rails have zero cross mobility (thesis eq. 7.9).
        Default: all on one rail.
    name : str
        Label.
    """

    track: object
    offsets_m: np.ndarray
    angles_rad: np.ndarray
    rail_ids: tuple | None = None
    name: str = "rail"
    _fits: dict = field(init=False, repr=False, compare=False, default_factory=dict)
    _map: list = field(init=False, repr=False, compare=False, default_factory=list)

    def __post_init__(self):
        if not callable(getattr(self.track, "contact_mobility", None)):
            raise InputError(
                f"track = {type(self.track).__name__}: expected a track (contact_mobility(freq_hz, "
                "offsets_m, "
                "angles_rad))"
            )
        off = require_array("offsets_m", self.offsets_m, shape=(None, 3))
        if off.shape[0] == 0:
            raise InputError("offsets_m has no rows: expected one rail contact position per contact")
        ang = require_array("angles_rad", self.angles_rad, shape=(off.shape[0],))
        object.__setattr__(self, "offsets_m", off)
        object.__setattr__(self, "angles_rad", ang)
        if self.rail_ids is not None:
            ids = RailGroups(self.track, self.rail_ids).rail_ids
            if len(ids) != off.shape[0]:
                raise InputError(
                    f"rail_ids has {len(ids)} entries: expected one per contact "
                    f"({off.shape[0]} offsets_m rows)"
                )
            object.__setattr__(self, "rail_ids", ids)

    @classmethod
    def from_points(cls, track, points, rail_ids=None, name: str = "rail") -> TrackBlock:
        """Build from a sequence of :class:`~loopsqueal.frames.ContactPoint` (rail offsets and angles).

        Parameters
        ----------
        track : Track
            The rail on its support.
        points : sequence of ContactPoint
            Contact points; their offsets [m] and angles [rad] on the rail.
        rail_ids : sequence of str, optional
            Rail of each contact; all on one rail if None.
        name : str
            Label.
        """
        pts = tuple(points)
        for i, p in enumerate(pts):
            if not isinstance(p, ContactPoint):
                raise InputError(f"points[{i}] = {p!r}: expected a ContactPoint")
        return cls(
            track,
            np.array([p.offset_m for p in pts]).reshape(-1, 3),
            np.array([p.angle_rad for p in pts]),
            rail_ids,
            name,
        )

    # ------------------------------------------------------------------ protocol
    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return int(self.offsets_m.shape[0])

    @property
    def n_dofs(self) -> int:
        """``4 n_c``."""
        return 4 * self.n_contacts

    @property
    def is_passive(self) -> bool:
        """True: the infinite track on its damped support is passive (``rail.track`` docstring)."""
        return True

    def _laid(self):
        if self.rail_ids is not None and len(set(self.rail_ids)) > 1:
            return RailGroups(self.track, self.rail_ids)
        return self.track

    def mobility(self, freq_hz) -> np.ndarray:
        """Exact rail mobility at the stacked contact DOFs [m/(N s)], shape (n_freq, 4 n_c, 4 n_c).

        Parameters
        ----------
        freq_hz : array_like, shape (n_freq,)
            Frequencies [Hz], > 0.

        Returns
        -------
        numpy.ndarray, shape (n_freq, 4 n_c, 4 n_c), complex
            Velocity per force applied to the rail [m/(N s); spin in rad, N m].
        """
        f = require_array("freq_hz", freq_hz, ndim=1, positive=True)
        cmap = self._contact_map()
        if cmap is not None:
            return cmap.apply(self.track.rail_frame(f, cmap.distances_m))
        return np.asarray(self._laid().contact_mobility(f, self.offsets_m, self.angles_rad), dtype=complex)

    def _contact_map(self):
        """The track's map from rail-frame to contact mobility for this geometry (built once), or None
        for a track that gives only ``contact_mobility`` (:mod:`loopsqueal.rail.contact_map`)."""
        if not self._map:
            build = getattr(self.track, "contact_map", None)
            self._map.append(
                None
                if build is None or not callable(getattr(self.track, "rail_frame", None))
                else build(self.offsets_m, self.angles_rad, self.rail_ids)
            )
        return self._map[0]

    # ------------------------------------------------------------------ the rational model
    def _rail_label(self) -> np.ndarray:
        ids = self.rail_ids or ("rail",) * self.n_contacts
        first = {r: k for k, r in reversed(list(enumerate(ids)))}
        return np.array([first[r] for r in ids])

    def rational_model(self, band_hz=None):
        """Return the certified rational model of this block over ``band_hz`` (cached).

        Contacts at one position along the rail use the rail-frame fit taken to the contacts (module
        docstring; shared by every case with the same track and position), and the contact mobility
        itself is fitted (:func:`~loopsqueal.rail.rational_track.fit_track_contact_mobility`) when that
        misses 3 % at the contacts. Contacts at several positions fit the contact mobility directly: their
        contact mobilities are small differences of larger rail-frame terms, which amplify the rail-frame
        error (the Sirio two-contact case: 1.9 % in the rail frame, 5.9 % at the contacts; 1.5 % when
        fitted directly).

        Parameters
        ----------
        band_hz : (float, float), optional
            Fit band [Hz]; default :data:`DEFAULT_RAIL_FIT_BAND_HZ`.

        Returns
        -------
        RationalMobility
            At the stacked contact DOFs; its ``max_relative_error`` is measured against this block's
            exact mobility over ``band_hz`` (DOFs balanced by their rms point mobility).
        """
        band = DEFAULT_RAIL_FIT_BAND_HZ if band_hz is None else tuple(float(b) for b in band_hz)
        key = self._geometry_key(band)
        if band not in self._fits and key in _SHARED:
            self._fits[band] = _SHARED[key]  # another block of the same track and contact geometry
        if band not in self._fits:
            f = np.geomspace(band[0], band[1], 400)
            exact = self.mobility(f)
            if np.unique(self.offsets_m[:, 0]).size == 1:
                model = self._congruent_model(band, f, exact)
            else:  # several positions along the rail: the congruence amplifies the rail-frame error
                model = self._direct_model(band, f, exact)
            if model.max_relative_error > _FIT_WARN_ERROR:
                direct = self._direct_model(band, f, exact)
                if direct.max_relative_error < model.max_relative_error and direct.is_passive:
                    model = direct
            if model.max_relative_error > _FIT_WARN_ERROR or not model.is_passive:
                warnings.warn(
                    f"rail {self.name}: the rational model of the track has error "
                    f"{model.max_relative_error:.3f} at the contacts over {band[0]:g}-{band[1]:g} Hz "
                    f"(passive: {model.is_passive}); its poles are approximate: widen the band, or compare "
                    "with closed_loop_poles_response(..., rail_model='frozen')",
                    RuntimeWarning,
                    stacklevel=2,
                )
            self._fits[band] = model
            if key is not None:
                if len(_SHARED) >= _SHARED_SIZE:
                    _SHARED.pop(next(iter(_SHARED)))
                _SHARED[key] = model
        return self._fits[band]

    def _geometry_key(self, band):
        try:
            hash(self.track)
        except TypeError:
            return None
        return (
            self.track,
            tuple(map(tuple, np.round(self.offsets_m, 12))),
            tuple(np.round(self.angles_rad, 12)),
            self.rail_ids,
            band,
        )

    def _measured(self, fit, coef, f, exact):
        from loopsqueal.rail.rational import RationalMobility
        from loopsqueal.rail.rational_track import balanced_errors

        model = RationalMobility(fit.real_poles, fit.complex_poles, coef, fit.freq_hz, 0.0, 0.0, 0.0, 0)
        err_max, err_rms = balanced_errors(model.mobility(f), exact)
        lam_min = float(model.hermitian_eigenvalues(f).min())
        if abs(lam_min) <= 1e-12 * float(np.abs(exact).max()):
            # round-off of a rank-deficient congruence (two contacts at one point share their rows)
            lam_min = 0.0
        return RationalMobility(
            fit.real_poles,
            fit.complex_poles,
            coef,
            fit.freq_hz,
            err_max,
            err_rms,
            lam_min,
            fit.passivity_iterations,
            fit.passivity_certified,
        )

    def _congruent_model(self, band, f, exact):
        """The rail-frame fit (cached per track, positions and band) taken to the contacts."""
        from loopsqueal.rail.rational_track import fit_track_rail_frame

        xs = np.unique(self.offsets_m[:, 0])
        frame = fit_track_rail_frame(self.track, tuple(float(x) for x in xs), band)
        # T (4 n_c x 6 k): contact i reads the 6 rail-frame DOFs of its own position along the rail
        t = np.zeros((self.n_dofs, 6 * xs.size))
        for i in range(self.n_contacts):
            k = int(np.searchsorted(xs, self.offsets_m[i, 0]))
            rows = contact_transformation(
                (0.0, self.offsets_m[i, 1], self.offsets_m[i, 2]), self.angles_rad[i]
            )
            t[4 * i : 4 * i + 4, 6 * k : 6 * k + 6] = rows
        coef = np.einsum("ia,nab,jb->nij", t, frame.coefficients, t)
        rail = np.repeat(self._rail_label(), 4)
        coef[:, rail[:, None] != rail[None, :]] = 0.0  # separate rails: no cross mobility (eq. 7.9)
        return self._measured(frame, coef, f, exact)

    def _direct_model(self, band, f, exact):
        """A fit of this block's own contact mobility (cross terms included)."""
        from loopsqueal.rail.rational_track import fit_track_contact_mobility

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # judged by the caller on the contact error
            fit = fit_track_contact_mobility(self._laid(), self.offsets_m, self.angles_rad, band)
        return self._measured(fit, fit.coefficients, f, exact)

    def __repr__(self) -> str:
        return f"TrackBlock({getattr(self.track, 'name', '') or 'track'!r}, {self.n_contacts} contacts)"
