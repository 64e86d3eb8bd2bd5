"""Modal model of a wheel: natural frequencies, damping ratios and mass-normalised mode shapes.

The wheel enters the squeal loop through its mobility at the contact points. With mass-normalised
shapes (modal mass ``m_n = 1``) the mobility between DOF ``i`` of contact ``a`` and DOF ``k`` of contact
``b`` is the modal sum of thesis eqs 6.20 (one contact) and 7.7 (two contacts)::

    Y_ik,ab(s) = sum_n  s phi_in,a phi_kn,b / (omega_n**2 + s**2 + 2 zeta_n omega_n s),   s = j omega,

written here for any complex ``s`` so that closed-loop pole searches can evaluate the wheel off the
imaginary axis. The same model in state space is thesis eqs 6.53-6.58 (and 7.46-7.51 for two contacts):
state ``w = [qdot_1 .. qdot_n, q_1 .. q_n]``, force inputs, velocity outputs.

Mode shapes are given as 6-DOF motions ``[ux, uy, uz, rx, ry, rz]`` at the nominal contact point P0 in
the nominal frame (x rolling, y lateral, z vertical). At a contact point the shapes are
``Phi_c = T(l, theta) Phi_0`` (thesis eqs 7.5-7.6, Appendix A; see :mod:`loopsqueal.frames`), and only the
contact DOFs ``[x, y, z, spin]`` enter the loop.

Sign convention: the block returned here is the plain, passive mobility of the wheel -- velocity of the
wheel per force applied *to the wheel*. In the squeal loop the contact force ``f`` acts on the rail and
``-f`` on the wheel (thesis eqs 6.2-6.3, 6.19), so the sliding-velocity mobility is
``Y = Y^w + Y^r + Y^c`` (eq 6.25); the loop assembly applies that sign, not this module.

For an axisymmetric wheel, each mode with ``n >= 1`` nodal diameters is a degenerate pair (cos / sin
members at the same frequency). Both members belong in the data: at the contact the cos member carries
the axial/radial motion and the sin member the longitudinal and spin motion.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from loopsqueal.blocks import contact_signal_names
from loopsqueal.frames import (
    CONTACT_DOF_NAMES,
    CONTACT_DOFS,
    DOF_NAMES,
    ContactPoint,
    rotation_about_x,
    transform_shapes,
)
from loopsqueal.validation import (
    InputError,
    require_array,
    require_choice,
    require_finite,
    require_nonnegative,
)
from loopsqueal.wheel.labels import FAMILIES, PARTNERS, ModeLabel, unpaired_members
from loopsqueal.wheel.modal_block import ModalBlock
from loopsqueal.wheel.modal_sum import complex_frequency, modal_mobility
from loopsqueal.wheel.response import WheelMobility

if TYPE_CHECKING:  # python-control is imported where it is used: a study's workers never need it
    import control

# ModeLabel, FAMILIES, PARTNERS, complex_frequency and modal_mobility are re-exported here because the
# wheel API is documented as living in this module; they are defined in labels.py and modal_sum.py.
__all__ = [
    "FAMILIES",
    "PARTNERS",
    "ModeLabel",
    "WheelModes",
    "modal_mobility",
    "complex_frequency",
]


def _signal_names(points: Sequence[ContactPoint]) -> list[str]:
    names = []
    for k, p in enumerate(points):
        names.append(p.name if p.name is not None else str(k + 1))
    if len(set(names)) != len(names):
        raise InputError(f"points have names {names}: expected distinct names")
    return names


@dataclass(frozen=True, eq=False)
class WheelModes:
    """Modal model of a wheel at its nominal contact point.

    Parameters
    ----------
    freq_hz : array_like, shape (n_modes,)
        Natural frequencies [Hz], each > 0.
    damping_ratio : array_like, shape (n_modes,)
        Modal (viscous) damping ratios zeta [-], each >= 0.
    shapes : array_like, shape (n_modes, 6)
        Mass-normalised mode shapes at the nominal contact point, one row per mode, columns
        ``[ux, uy, uz, rx, ry, rz]`` in the nominal frame [m/sqrt(kg), rad/sqrt(kg m^2)... i.e. per unit
        modal mass].
    labels : sequence of ModeLabel, optional
        One label per mode.
    points : mapping of str to array_like (n_modes, 6), optional
        Mass-normalised 6-DOF shapes at further named points (e.g. a flange point from the FE model),
        in the nominal frame axes. A :class:`~loopsqueal.frames.ContactPoint` with one of these names
        uses these shapes in place of the rigid translation from P0.
    source : str, optional
        Provenance (model, table, file).

    Notes
    -----
    Arrays are stored read-only. Instances compare by identity (arrays make ``==`` ambiguous).
    """

    freq_hz: np.ndarray
    damping_ratio: np.ndarray
    shapes: np.ndarray
    labels: tuple[ModeLabel, ...] | None = None
    points: Mapping[str, np.ndarray] | None = None
    source: str | None = None

    def __post_init__(self):
        freq = require_array("freq_hz", self.freq_hz, ndim=1, positive=True)
        n = freq.shape[0]
        if n == 0:
            raise InputError("freq_hz is empty: expected at least one mode")
        zeta = require_array("damping_ratio", self.damping_ratio, ndim=1, nonnegative=True)
        if zeta.shape != (n,):
            raise InputError(f"damping_ratio has {zeta.shape[0]} entries: expected {n} (one per freq_hz)")
        shapes = require_array("shapes", self.shapes, shape=(n, 6))
        for arr in (freq, zeta, shapes):
            arr.flags.writeable = False
        object.__setattr__(self, "freq_hz", freq)
        object.__setattr__(self, "damping_ratio", zeta)
        object.__setattr__(self, "shapes", shapes)
        if self.labels is not None:
            labels = tuple(self.labels)
            if len(labels) != n:
                raise InputError(f"labels has {len(labels)} entries: expected {n} (one per freq_hz)")
            for k, lab in enumerate(labels):
                if not isinstance(lab, ModeLabel):
                    raise InputError(f"labels[{k}] = {lab!r}: expected a ModeLabel")
            object.__setattr__(self, "labels", labels)
        if self.points is not None:
            if not isinstance(self.points, Mapping):
                raise InputError(f"points = {self.points!r}: expected a mapping of name to shapes")
            pts = {}
            for name, value in self.points.items():
                if not isinstance(name, str) or not name.strip():
                    raise InputError(f"points key {name!r}: expected a non-empty string")
                arr = require_array(f"points[{name!r}]", value, shape=(n, 6))
                arr.flags.writeable = False
                pts[name] = arr
            object.__setattr__(self, "points", MappingProxyType(pts))
        if self.source is not None and not isinstance(self.source, str):
            raise InputError(f"source = {self.source!r}: expected a string or None")

    def __getstate__(self) -> dict:
        # the read-only view of the points does not pickle (the time domain's set-up cache, the
        # executors): the points travel as a plain dict and are made read-only again on arrival
        state = dict(self.__dict__)
        if self.points is not None:
            state["points"] = dict(self.points)
        return state

    def __setstate__(self, state: dict) -> None:
        points = state.get("points")
        if points is not None:
            for arr in points.values():
                arr.flags.writeable = False
            state = {**state, "points": MappingProxyType(dict(points))}
        self.__dict__.update(state)

    def __repr__(self) -> str:
        pts = list(self.points) if self.points else []
        return (
            f"WheelModes(n_modes={self.n_modes}, freq_hz={self.freq_hz.min():.6g}..{self.freq_hz.max():.6g}, "
            f"labels={'yes' if self.labels else 'no'}, points={pts})"
        )

    # ------------------------------------------------------------------ construction helpers
    @classmethod
    def from_modal_mass(cls, freq_hz, damping_ratio, shapes, modal_mass_kg, **kwargs) -> WheelModes:
        """Build from shapes of arbitrary scaling and their modal masses, ``phi / sqrt(m_n)``.

        Parameters
        ----------
        freq_hz : array_like, shape (n_modes,)
            Natural frequencies [Hz], each > 0.
        damping_ratio : array_like, shape (n_modes,)
            Modal (viscous) damping ratios zeta [-], each >= 0.
        shapes : array_like, shape (n_modes, 6)
            Mode shapes of any scaling at P0, columns ``[ux, uy, uz, rx, ry, rz]`` [m, rad per unit
            modal coordinate].
        modal_mass_kg : array_like, shape (n_modes,)
            Modal masses ``m_n = phi_n^T M phi_n`` of the given shapes [kg] (eq 6.20's ``m_n``).
        **kwargs
            ``labels``, ``points`` (scaled the same way) and ``source``.

        Returns
        -------
        WheelModes
            The model with mass-normalised shapes ``phi_n / sqrt(m_n)`` [m/sqrt(kg), rad/sqrt(kg m^2)].
        """
        mass = require_array("modal_mass_kg", modal_mass_kg, ndim=1, positive=True)
        raw = require_array("shapes", shapes, ndim=2)
        if raw.shape[0] != mass.shape[0]:
            raise InputError(
                f"modal_mass_kg has {mass.shape[0]} entries: expected {raw.shape[0]} (one per mode)"
            )
        scale = 1.0 / np.sqrt(mass)
        pts = kwargs.pop("points", None)
        if pts is not None:
            pts = {
                k: require_array(f"points[{k!r}]", v, shape=raw.shape) * scale[:, None]
                for k, v in pts.items()
            }
        return cls(freq_hz, damping_ratio, raw * scale[:, None], points=pts, **kwargs)

    # ------------------------------------------------------------------ basic properties
    @property
    def n_modes(self) -> int:
        """Number of modes."""
        return int(self.freq_hz.shape[0])

    @property
    def omega_rad_s(self) -> np.ndarray:
        """Natural circular frequencies ``2 pi f_n`` [rad/s]."""
        return 2.0 * np.pi * self.freq_hz

    # ------------------------------------------------------------------ shapes at points
    def shapes6(self, point: ContactPoint | None = None) -> np.ndarray:
        """Return the 6-DOF shapes (n_modes, 6) at ``point`` in its local frame (P0 if None).

        For a point whose name is in :attr:`points` the stored shapes are used and only the frame
        rotation by ``point.angle_rad`` is applied (``point.offset_m`` is then not used); otherwise the
        rigid transformation ``Phi_c = T(l, theta) Phi_0`` of Appendix A.

        Parameters
        ----------
        point : ContactPoint, optional
            Point (offset [m], contact angle [rad], name) whose local frame the shapes are given in;
            the nominal point P0 in the nominal frame if None.

        Returns
        -------
        ndarray, shape (n_modes, 6)
            Mass-normalised shapes ``[ux, uy, uz, rx, ry, rz]`` at the point [m/sqrt(kg), rad per
            unit modal mass], a new array.
        """
        if point is None:
            return np.array(self.shapes)
        if not isinstance(point, ContactPoint):
            raise InputError(f"point = {point!r}: expected a ContactPoint")
        if self.points is not None and point.name in self.points:
            rot = rotation_about_x(point.angle_rad)
            base = self.points[point.name]
            return np.hstack([base[:, :3] @ rot.T, base[:, 3:] @ rot.T])
        return transform_shapes(self.shapes, point.offset_m, point.angle_rad)

    def contact_shapes(self, points: Sequence[ContactPoint]) -> np.ndarray:
        """Return the contact-DOF shapes, shape (n_modes, 4 * n_points).

        Columns are ``[x, y, z, spin]`` of the first point, then of the second, ... (thesis eq 7.48).
        Named points present in :attr:`points` use those shapes (see :meth:`shapes6`).

        Parameters
        ----------
        points : sequence of ContactPoint
            Contact points (at least one), in the order their DOFs are stacked.

        Returns
        -------
        ndarray, shape (n_modes, 4 * n_points)
            Mass-normalised shapes at the contact DOFs ``[x, y, z, spin]`` of each point, in its
            contact frame [m/sqrt(kg); spin columns rad per unit modal mass].
        """
        pts = self._check_points(points)
        return np.hstack([self.shapes6(p)[:, list(CONTACT_DOFS)] for p in pts])

    def _check_points(self, points) -> tuple[ContactPoint, ...]:
        if isinstance(points, ContactPoint):
            raise InputError("points is a single ContactPoint: expected a sequence, e.g. [point]")
        pts = tuple(points)
        if not pts:
            raise InputError("points is empty: expected at least one ContactPoint")
        for k, p in enumerate(pts):
            if not isinstance(p, ContactPoint):
                raise InputError(f"points[{k}] = {p!r}: expected a ContactPoint")
        return pts

    # ------------------------------------------------------------------ the block protocol
    @property
    def n_dofs(self) -> int:
        """4: as a mobility block (``loopsqueal.blocks``) the wheel is seen at its nominal point."""
        return 4

    @property
    def is_passive(self) -> bool:
        """Always True: a modal sum with ``zeta >= 0`` is positive real."""
        return True

    def at_contacts(self, points: Sequence[ContactPoint], *, name: str = "wheel") -> ModalBlock:
        """Return the wheel at the contact DOFs of ``points`` as a mobility block (with modal data).

        The shapes are taken to each point by the rigid transformation of Appendix A (named points
        in :attr:`points` use their own shapes, see :meth:`shapes6`); DOFs ``[x, y, z, spin]`` of each
        point, stacked in order (thesis eq 7.48).

        Parameters
        ----------
        points : sequence of ContactPoint
            Contact points (at least one); DOFs ``[x, y, z, spin]`` of each, stacked in order.
        name : str
            Name of the block (prefix of its python-control system name).

        Returns
        -------
        ModalBlock
            Mobility block with ``4 * n_points`` force inputs [N, N m] and velocity outputs
            [m/s, rad/s], keeping the frequencies, damping ratios and contact shapes.
        """
        return ModalBlock(self.freq_hz, self.damping_ratio, self.contact_shapes(points), self.labels, name)

    def _block(self, points) -> ModalBlock:
        return self.at_contacts([ContactPoint()] if points is None else points)

    def mobility(self, freq_hz, *, points: Sequence[ContactPoint] | None = None) -> np.ndarray:
        """Return the mobility at the contact DOFs of ``points`` with all cross terms (eqs 6.20, 7.7).

        Parameters
        ----------
        freq_hz : array_like, shape (n_freq,)
            Frequencies [Hz] (``s = j 2 pi f``).
        points : sequence of ContactPoint, optional
            Contact points; DOFs ``[x, y, z, spin]`` of each, stacked in order. Default: the nominal
            point with angle 0 (the block protocol's view of the wheel).

        Returns
        -------
        ndarray, shape (n_freq, 4 * n_points, 4 * n_points), complex
            Velocity per force applied to the wheel [m/(N s); spin rows/columns in rad and N m].
        """
        f = require_array("freq_hz", freq_hz, ndim=1)
        return self._block(points).mobility(f)

    def mobility_at(self, s, *, points: Sequence[ContactPoint] | None = None) -> np.ndarray:
        """Return the exact mobility at complex ``s`` [rad/s] (as :meth:`mobility`), (n_s, 4 n_p, 4 n_p).

        Parameters
        ----------
        s : array_like, shape (n_s,)
            Complex frequencies [rad/s].
        points : sequence of ContactPoint, optional
            Contact points; DOFs ``[x, y, z, spin]`` of each, stacked in order. Default: the nominal
            point with angle 0.

        Returns
        -------
        ndarray, shape (n_s, 4 * n_points, 4 * n_points), complex
            Modal-sum mobility at each ``s`` [m/(N s); spin rows/columns in rad and N m].
        """
        sv = require_array("s", s, ndim=1, dtype=complex)
        return self._block(points).mobility_at(sv)

    def mobility6(self, freq_hz=None, *, s=None, point: ContactPoint | None = None) -> np.ndarray:
        """Return the full 6x6 mobility, shape (n_freq, 6, 6), at P0 (or at ``point``).

        Parameters
        ----------
        freq_hz : array_like, shape (n_freq,), optional
            Frequencies [Hz].
        s : array_like, shape (n_freq,), optional
            Complex frequencies [rad/s], instead of ``freq_hz``.
        point : ContactPoint, optional
            Point and frame of the response; the nominal point if omitted.

        Returns
        -------
        ndarray, shape (n_freq, 6, 6), complex
            Velocity ``[ux, uy, uz, rx, ry, rz]`` per force/moment applied to the wheel, all six
            DOFs [m/(N s), rad/(N m s) and the mixed m/(N m s), rad/(N s)].
        """
        sv = complex_frequency(freq_hz, s)
        phi = self.shapes6(point)
        return modal_mobility(self.omega_rad_s, self.damping_ratio, phi, phi, sv)

    def response(self, freq_hz, points: Sequence[ContactPoint] | None = None) -> WheelMobility:
        """Return the mobility on ``freq_hz`` [Hz] as a :class:`WheelMobility` (with ``.plot()``).

        With ``points`` the contact-DOF mobility of :meth:`mobility` (DOFs named ``x_<point>`` ...),
        without them the 6x6 nominal-point mobility of :meth:`mobility6`.

        Parameters
        ----------
        freq_hz : array_like, shape (n_freq,)
            Frequencies [Hz].
        points : sequence of ContactPoint, optional
            Contact points; the nominal point's 6 DOFs if None.

        Returns
        -------
        WheelMobility
            The frequencies [Hz], the mobility (n_freq, n_dof, n_dof) [m/(N s), rad/(N m s)], the DOF
            names and a label naming the points and the number of modes.
        """
        f = require_array("freq_hz", freq_hz, ndim=1)
        if points is None:
            return WheelMobility(f, self.mobility6(f), DOF_NAMES, label=f"wheel at P0 ({self.n_modes} modes)")
        names = _signal_names(self._check_points(points))
        dofs = tuple(f"{d}_{p}" for p in names for d in CONTACT_DOF_NAMES)
        label = f"wheel at {', '.join(names)} ({self.n_modes} modes)"
        return WheelMobility(f, self.mobility(f, points=points), dofs, label=label)

    def to_statespace(self, points: Sequence[ContactPoint] | None = None, *, name: str = "wheel"):
        """Return the state-space model of thesis eqs 6.53-6.58 / 7.46-7.51 at ``points``.

        States ``[q, p]`` (modal displacements, then rates); ``A = [[0, I], [-Omega^2, -2 Z Omega]]``,
        ``B = [0; Phi_c^T]``, ``C = [0, Phi_c]``, ``D = 0``. Inputs ``f_<dof>[c]`` are forces on the wheel
        [N, N m], outputs ``v_<dof>[c]`` velocities [m/s, rad/s] (the signal names of every block,
        :mod:`loopsqueal.blocks`). Default ``points``: the nominal point.

        Parameters
        ----------
        points : sequence of ContactPoint, optional
            Contact points; the nominal point with angle 0 if None.
        name : str
            python-control system name.

        Returns
        -------
        control.StateSpace
            ``2 n_modes`` states, ``4 * n_points`` force inputs [N, N m] and velocity outputs
            [m/s, rad/s], time in seconds.
        """
        if points is not None:
            _signal_names(self._check_points(points))
        return replace(self._block(points), name=name).to_statespace()

    def frd(
        self, freq_hz, *, points: Sequence[ContactPoint] | None = None, name: str = "wheel"
    ) -> control.FrequencyResponseData:
        """Return the mobility as a python-control FRD on ``freq_hz`` (> 0, strictly increasing) [Hz].

        Signal names as :meth:`to_statespace`. Note python-control's layout (n_out, n_in, n_freq).

        Parameters
        ----------
        freq_hz : array_like, shape (n_freq,)
            Frequencies [Hz], > 0 and strictly increasing.
        points : sequence of ContactPoint, optional
            Contact points; the nominal point with angle 0 if None.
        name : str
            python-control system name.

        Returns
        -------
        control.FrequencyResponseData
            The mobility [m/(N s), rad/(N m s)] on ``omega = 2 pi freq_hz`` [rad/s], layout
            (n_out, n_in, n_freq).
        """
        f = require_array("freq_hz", freq_hz, ndim=1, positive=True)
        if f.size > 1 and not np.all(np.diff(f) > 0):
            raise InputError("freq_hz: expected strictly increasing frequencies for an FRD")
        import control

        y = self.mobility(f, points=points)
        m = y.shape[1]
        return control.frd(
            np.moveaxis(y, 0, -1),
            2.0 * np.pi * f,
            inputs=contact_signal_names("f", m),
            outputs=contact_signal_names("v", m),
            name=name,
        )

    # ------------------------------------------------------------------ variants for studies
    def _mode_indices(self, name: str, modes) -> np.ndarray:
        if modes is None:
            return np.arange(self.n_modes)
        idx = np.asarray(modes)
        if idx.ndim != 1 or idx.size == 0 or not np.issubdtype(idx.dtype, np.integer):
            raise InputError(f"{name} = {modes!r}: expected a non-empty sequence of mode indices (integers)")
        if np.any(idx < 0) or np.any(idx >= self.n_modes):
            raise InputError(f"{name} = {modes!r}: expected indices in [0, {self.n_modes - 1}]")
        if np.unique(idx).size != idx.size:
            raise InputError(f"{name} = {modes!r}: expected distinct indices")
        return idx

    def with_damping(self, factor, modes=None) -> WheelModes:
        """Return a copy with the damping ratios of ``modes`` (all if None) multiplied by ``factor`` >= 0.

        Parameters
        ----------
        factor : float
            Multiplier of the damping ratios [-], >= 0.
        modes : sequence of int, optional
            Indices of the modes to change (distinct); all modes if None.

        Returns
        -------
        WheelModes
            A copy with the new damping ratios [-]; frequencies and shapes unchanged.
        """
        k = require_nonnegative("factor", factor)
        idx = self._mode_indices("modes", modes)
        zeta = np.array(self.damping_ratio)
        zeta[idx] *= k
        return replace(self, damping_ratio=zeta)

    def with_damping_ratio(self, damping_ratio, modes=None) -> WheelModes:
        """Return a copy with the damping ratio of ``modes`` (all if None) set to ``damping_ratio``.

        Parameters
        ----------
        damping_ratio : float or array_like, shape (n_selected,)
            New damping ratio(s) zeta [-], a scalar or one per selected mode, each >= 0.
        modes : sequence of int, optional
            Indices of the modes to change (distinct); all modes if None.

        Returns
        -------
        WheelModes
            A copy with the new damping ratios [-]; frequencies and shapes unchanged.
        """
        idx = self._mode_indices("modes", modes)
        value = require_array("damping_ratio", damping_ratio, nonnegative=True)
        if value.ndim not in (0, 1) or (value.ndim == 1 and value.shape[0] != idx.size):
            raise InputError(f"damping_ratio has shape {value.shape}: expected a scalar or ({idx.size},)")
        zeta = np.array(self.damping_ratio)
        zeta[idx] = value
        return replace(self, damping_ratio=zeta)

    def select(self, modes) -> WheelModes:
        """Return a copy holding only ``modes`` (indices, in the order given).

        Parameters
        ----------
        modes : sequence of int
            Distinct indices of the modes to keep, in the order wanted.

        Returns
        -------
        WheelModes
            The kept modes' frequencies, damping ratios, shapes, labels and point shapes.
        """
        idx = self._mode_indices("modes", modes)
        labels = None if self.labels is None else tuple(self.labels[i] for i in idx)
        pts = None if self.points is None else {k: v[idx] for k, v in self.points.items()}
        return replace(
            self,
            freq_hz=self.freq_hz[idx],
            damping_ratio=self.damping_ratio[idx],
            shapes=self.shapes[idx],
            labels=labels,
            points=pts,
        )

    def without_modes(self, modes) -> WheelModes:
        """Return a copy with ``modes`` (indices) suppressed, as in the thesis' Figs 6.11-6.12, 6.18-6.19.

        Parameters
        ----------
        modes : sequence of int
            Distinct indices of the modes to remove (at least one mode must remain).

        Returns
        -------
        WheelModes
            The remaining modes, in their original order.
        """
        idx = self._mode_indices("modes", modes)
        keep = np.setdiff1d(np.arange(self.n_modes), idx)
        if keep.size == 0:
            raise InputError(f"modes = {modes!r}: suppressing every mode leaves no wheel model")
        return self.select(keep)

    def unpaired_modes(self, tol_hz: float = 1e-6) -> tuple[int, ...]:
        """Return the indices of labelled pair members whose partner is missing.

        A mode labelled ``partner="cos"`` (or ``"sin"``) with ``n >= 1`` nodal diameters needs a mode with
        the other partner, the same nodal diameters, circles and family, within ``tol_hz`` [Hz]. Modes
        without labels or without a partner label are not checked.

        Parameters
        ----------
        tol_hz : float
            Largest frequency difference of two partners [Hz], >= 0.

        Returns
        -------
        tuple of int
            Indices of the modes with no partner; empty if the model has no labels.
        """
        tol = require_nonnegative("tol_hz", tol_hz)
        return () if self.labels is None else unpaired_members(self.labels, self.freq_hz, tol)

    def mode_indices(
        self,
        *,
        near_hz=None,
        tol_hz: float = 1.0,
        freq_min_hz=None,
        freq_max_hz=None,
        family: str | None = None,
        nodal_diameters: int | None = None,
        nodal_circles: int | None = None,
    ) -> tuple[int, ...]:
        """Return the indices of the modes matching every given criterion.

        Parameters
        ----------
        near_hz : float, optional
            Keep modes within ``tol_hz`` of this frequency [Hz] (both members of a degenerate pair).
        tol_hz : float
            Tolerance for ``near_hz`` [Hz].
        freq_min_hz, freq_max_hz : float, optional
            Frequency band [Hz], ends included.
        family, nodal_diameters, nodal_circles : optional
            Label criteria (modes without labels never match these).

        Returns
        -------
        tuple of int
            Indices of the matching modes, ascending (empty if none match).
        """
        mask = np.ones(self.n_modes, dtype=bool)
        if near_hz is not None:
            f0 = require_finite("near_hz", near_hz)
            tol = require_nonnegative("tol_hz", tol_hz)
            mask &= np.abs(self.freq_hz - f0) <= tol
        if freq_min_hz is not None:
            mask &= self.freq_hz >= require_finite("freq_min_hz", freq_min_hz)
        if freq_max_hz is not None:
            mask &= self.freq_hz <= require_finite("freq_max_hz", freq_max_hz)
        criteria = {"family": family, "nodal_diameters": nodal_diameters, "nodal_circles": nodal_circles}
        if family is not None:
            require_choice("family", family, FAMILIES)
        for key, want in criteria.items():
            if want is None:
                continue
            if self.labels is None:
                mask &= False
                continue
            mask &= np.array([getattr(lab, key) == want for lab in self.labels])
        return tuple(int(i) for i in np.flatnonzero(mask))
