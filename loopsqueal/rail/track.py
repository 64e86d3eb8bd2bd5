"""The track block: 6x6 rail mobilities at the nominal rail contact point and at contact points.

A :class:`Track` is a rail section on a continuous support (thesis section 6.1.2). Its mobility is
assembled from three exact infinite-beam Green's functions, decoupled in the shear-centre frame:

- longitudinal u_x: rod on the longitudinal layered support (:mod:`~loopsqueal.rail.longitudinal`);
- vertical u_z: Timoshenko (default) or Euler-Bernoulli beam on the pad - sleeper - ballast double
  layer (:mod:`~loopsqueal.rail.vertical`);
- lateral u_y, spin r_z and torsion r_x, coupled: lateral Timoshenko beam + torsion on lateral and
  torsional supports (:mod:`~loopsqueal.rail.lateral`; Euler-Bernoulli variant
  :mod:`~loopsqueal.rail.lateral_euler` with ``beam="euler"``). Spin (rotation about the vertical) is the
  rotational mobility of this lateral bending model, as in the thesis. Option ``lateral=
  "multiple-beam"``: head and foot beams joined by a bending web (:mod:`~loopsqueal.rail.multibeam`,
  after Wu & Thompson, the thesis' model for Y22, Y44, Y24), written at the head centroid instead.

The rotation r_y (vertical bending slope) is one of the terms the thesis takes as zero (section 6.1.2:
"the other mobilities are considered equal to zero"): its row and column stay zero, so are the
couplings of u_x with bending. The shear-centre matrix is then moved rigidly to the nominal rail contact
point P0 on the head top, ``Y_0 = T Y_S T^T`` with ``T = T(l = P0 - S = (0, 0, -d_S), 0)``
(:mod:`loopsqueal.frames`): a lateral force on the head, d_S above the shear centre, twists the rail.

Frame and signs (CONVENTIONS.md): x along the rail (rolling direction), y lateral, z vertical pointing
*down* into the rail (thesis Tables 7.1 and 7.3: the flange-back contact, below the tread, has z > 0);
the same frame as the wheel's nominal frame. Forces are those acting on the rail (+f); a mobility is
velocity per force, time dependence e^{j omega t}, so every point mobility has Re >= 0 and the
Hermitian part of every mobility matrix is positive semi-definite (passive track).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loopsqueal.frames import DOF_NAMES, contact_transformation, rigid_transformation
from loopsqueal.rail.contact_map import ContactMap
from loopsqueal.rail.lateral import lateral_torsional_receptance
from loopsqueal.rail.lateral_euler import lateral_torsional_receptance_euler
from loopsqueal.rail.longitudinal import longitudinal_receptance
from loopsqueal.rail.multibeam import RailPartition, multibeam_receptance, rail_partition
from loopsqueal.rail.section import RailSection
from loopsqueal.rail.support import TrackSupport
from loopsqueal.rail.vertical import vertical_receptance
from loopsqueal.validation import InputError, require_array, require_choice

__all__ = ["Track", "TrackMobility", "BEAM_THEORIES", "LATERAL_MODELS"]

BEAM_THEORIES = ("timoshenko", "euler")
LATERAL_MODELS = ("rigid-section", "multiple-beam")
_LATERAL_DOFS = (1, 5, 3)  # [u_y, r_z, r_x] of the lateral/torsional model in the 6-DOF order


def _frequencies(freq_hz) -> np.ndarray:
    f = require_array("freq_hz", freq_hz, ndim=1, positive=True)
    if f.size == 0:
        raise InputError("freq_hz is empty: expected at least one frequency [Hz]")
    return f


def _sandwich(left: np.ndarray, a: np.ndarray, right: np.ndarray | None = None) -> np.ndarray:
    """Return ``left @ a @ right.T`` for a stack ``a`` (..., 6, 6), as two large GEMMs.

    ``left`` (p, 6) and ``right`` (q, 6) are real; ``right`` defaults to ``left``.
    """
    right = left if right is None else right
    lead = a.shape[:-2]
    ar = (a.reshape(-1, 6) @ right.T).reshape(lead + (6, right.shape[0]))  # a @ right^T
    out = (np.swapaxes(ar, -1, -2).reshape(-1, 6) @ left.T).reshape(lead + (right.shape[0], left.shape[0]))
    return np.swapaxes(out, -1, -2)


@dataclass(frozen=True)
class TrackMobility:
    """A frequency-first stack of 6x6 track mobilities (a data object; plot with :meth:`plot`).

    Parameters
    ----------
    freq_hz : numpy.ndarray, shape (n,)
        Frequencies [Hz].
    mobility : numpy.ndarray, shape (n, 6, 6), complex
        Mobility [m/(N s), rad/(N m s), m/(N m s) or rad/(N s)] in the DOF order [ux, uy, uz, rx, ry, rz].
    distance_m : float
        Distance along the rail between response and force [m] (0 for the point mobility).
    label : str
        Name of the track.
    """

    freq_hz: np.ndarray
    mobility: np.ndarray
    distance_m: float = 0.0
    label: str = ""

    def __post_init__(self):
        f = _frequencies(self.freq_hz)
        y = require_array("mobility", self.mobility, dtype=complex)
        if y.shape != (f.size, 6, 6):
            raise InputError(f"mobility has shape {y.shape}: expected ({f.size}, 6, 6)")
        object.__setattr__(self, "freq_hz", f)
        object.__setattr__(self, "mobility", y)

    def plot(self, path=None):
        """Plot the mobility terms (:func:`loopsqueal.plots.plot_track_mobility`); return the figure."""
        from loopsqueal.plots import plot_track_mobility

        return plot_track_mobility(self, path=path)


@dataclass(frozen=True)
class Track:
    """One rail on a continuous support, with the mobilities the squeal loop needs.

    Parameters
    ----------
    section : RailSection
        Rail cross-section properties.
    support : TrackSupport
        Pad - sleeper - ballast support per metre.
    beam : {"timoshenko", "euler"}
        Beam theory of vertical and lateral bending (thesis 6.1.2: Y33 and the spin Y66 "using the
        Timoshenko beam or the Euler-Bernoulli beam"); the multiple-beam model is always Timoshenko.
    name : str
        Label.
    lateral : {"rigid-section", "multiple-beam"}
        Lateral/torsional model: the rigid section on lateral and torsional supports
        (:mod:`~loopsqueal.rail.lateral`, default, fast) or the head/web/foot multiple-beam model after
        Wu & Thompson (:mod:`~loopsqueal.rail.multibeam`: web bending included; ~40 times slower).
        With the multiple-beam model the spin Y66 is the rotation of the head beam (the thesis took
        Y66 from the single-beam model); keeping it in the same model keeps transfer matrices
        reciprocal and passive.
    partition : RailPartition, optional
        Head/web/foot data for ``lateral="multiple-beam"``; default: the bundled partition of the
        section (:func:`~loopsqueal.rail.multibeam.rail_partition`).
    """

    section: RailSection
    support: TrackSupport = TrackSupport()
    beam: str = "timoshenko"
    name: str = ""
    lateral: str = "rigid-section"
    partition: RailPartition | None = None

    def __post_init__(self):
        if not isinstance(self.section, RailSection):
            raise InputError(f"section = {self.section!r}: expected a RailSection")
        if not isinstance(self.support, TrackSupport):
            raise InputError(f"support = {self.support!r}: expected a TrackSupport")
        require_choice("beam", self.beam, BEAM_THEORIES)
        if not isinstance(self.name, str):
            raise InputError(f"name = {self.name!r}: expected a string")
        require_choice("lateral", self.lateral, LATERAL_MODELS)
        if self.partition is not None and not isinstance(self.partition, RailPartition):
            raise InputError(f"partition = {self.partition!r}: expected a RailPartition or None")
        if self.lateral == "multiple-beam" and self.partition is None:
            object.__setattr__(self, "partition", rail_partition(self.section.name))

    @property
    def _lateral_reference_depth(self) -> float:
        """Depth below the head top of the point the lateral model is written at [m]."""
        if self.lateral == "multiple-beam":
            return self.partition.head_centroid_depth_m
        return self.section.shear_centre_depth_m

    # -- mobilities at the nominal point ------------------------------------------------------------
    def _reference_receptance(self, omega: np.ndarray, distances: np.ndarray) -> np.ndarray:
        """Return receptances (m, n, 6, 6) at the lateral model's reference point for each distance."""
        out = np.zeros((distances.size, omega.size, 6, 6), dtype=complex)
        if self.lateral == "multiple-beam":
            lateral = multibeam_receptance(omega, distances, self.section, self.partition, self.support)
        elif self.beam == "euler":
            lateral = lateral_torsional_receptance_euler(omega, distances, self.section, self.support)
        else:
            lateral = lateral_torsional_receptance(omega, distances, self.section, self.support)
        for k, x in enumerate(distances):
            out[k, :, 0, 0] = longitudinal_receptance(omega, x, self.section, self.support)
            out[k, :, 2, 2] = vertical_receptance(omega, x, self.section, self.support, self.beam)
            for a, i in enumerate(_LATERAL_DOFS):
                for b, j in enumerate(_LATERAL_DOFS):
                    out[k, :, i, j] = lateral[k, :, a, b]
        return out

    def _mobilities(self, freq_hz, distances) -> tuple[np.ndarray, np.ndarray]:
        f = _frequencies(freq_hz)
        xs = require_array("distance_m", distances, ndim=1)
        omega = 2.0 * np.pi * f
        alpha = self._reference_receptance(omega, xs)
        t = rigid_transformation((0.0, 0.0, -self._lateral_reference_depth), 0.0)
        y = 1j * omega[None, :, None, None] * _sandwich(t, alpha)
        return f, y

    def transfer_mobility(self, freq_hz, distance_m: float) -> np.ndarray:
        """Return the 6x6 mobility at x = ``distance_m`` along the rail due to a load at x = 0.

        Both points are on the head top above the rail axis (the nominal contact line). Reciprocity:
        ``transfer_mobility(f, -x) == transfer_mobility(f, x).transpose(0, 2, 1)``.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.
        distance_m : float
            Response position minus force position along x [m].

        Returns
        -------
        numpy.ndarray, shape (n, 6, 6), complex
            DOF order [ux, uy, uz, rx, ry, rz]; SI units.
        """
        x = require_array("distance_m", distance_m, shape=())
        return self._mobilities(freq_hz, np.atleast_1d(x))[1][0]

    def point_mobility(self, freq_hz) -> np.ndarray:
        """Return the 6x6 point mobility at the nominal rail contact point P0 (top of head, centreline).

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 6, 6), complex
            DOF order [ux, uy, uz, rx, ry, rz]: m/(N s) for force-translation, rad/(N m s) for
            moment-rotation, rad/(N s) and m/(N m s) for the cross terms. Non-zero: Y11, Y22, Y33, Y44,
            Y66 and Y24 = Y42 (the thesis' set); the rest is zero at x = 0.
        """
        return self.transfer_mobility(freq_hz, 0.0)

    def response(self, freq_hz, distance_m: float = 0.0) -> TrackMobility:
        """Return the point (or transfer) mobility as a :class:`TrackMobility` data object.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.
        distance_m : float, optional
            Response position minus force position along x [m]; 0 (default) for the point mobility.

        Returns
        -------
        TrackMobility
            The (n, 6, 6) mobility of :meth:`transfer_mobility`, with the frequencies, the distance
            and the track's name as label.
        """
        f = _frequencies(freq_hz)
        y = self.transfer_mobility(f, distance_m)
        return TrackMobility(freq_hz=f, mobility=y, distance_m=float(distance_m), label=self.name)

    def frd(self, freq_hz):
        """Return the 6x6 point mobility as a ``control.FrequencyResponseData`` (omega = 2 pi f [rad/s]).

        Inputs are the forces/moments on the rail ``f_x, f_y, f_z, m_x, m_y, m_z``; outputs the
        velocities ``v_x, v_y, v_z, w_x, w_y, w_z`` at the nominal rail contact point.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.

        Returns
        -------
        control.FrequencyResponseData
            6 inputs, 6 outputs, the :meth:`point_mobility` at omega = 2 pi f [rad/s]; named after the
            track (``"track"`` if it has no name).
        """
        import control

        f = _frequencies(freq_hz)
        y = self.point_mobility(f)
        return control.FrequencyResponseData(
            np.transpose(y, (1, 2, 0)),
            2.0 * np.pi * f,
            inputs=[f"f_{d[1]}" if d.startswith("u") else f"m_{d[1]}" for d in DOF_NAMES],
            outputs=[f"v_{d[1]}" if d.startswith("u") else f"w_{d[1]}" for d in DOF_NAMES],
            name=self.name or "track",
        )

    # -- contact points -------------------------------------------------------------------------
    def contact_mobility(self, freq_hz, offsets_m, angles_rad) -> np.ndarray:
        """Return the rail mobility in contact DOFs [x, y, z, spin] of n_c contact points on this rail.

        Block (i, j) is ``T_i Y_0(x_i - x_j) T_j^T`` (thesis eqs 7.15-7.19 and A.11), with ``Y_0(x)``
        the transfer mobility along the rail and ``T_i`` the 4x6 contact rows of the rigid
        transformation (:func:`loopsqueal.frames.contact_transformation`) for the *cross-section*
        offset ``(0, l2_i, l3_i)`` and contact angle ``theta_i``. The longitudinal offset l1 is carried
        by the wave solution (``x_i = l1_i``), not by a rigid translation, so two contacts 50 mm apart
        (thesis Table 7.3) are coupled through the exact transfer mobility.

        Contacts on *different* rails (the Sprinter check rail, thesis section 7.3.1, whose
        cross-mobilities are zero) are assembled by the caller: call this once per rail and place the
        blocks on the diagonal.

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
            Block (i, j) is the velocity at contact i per force at contact j, contact DOFs
            [x, y, z, spin]: m/(N s) for force-translation, rad/(N m s) for moment-spin, m/(N m s)
            and rad/(N s) for the cross terms.
        """
        cmap = self.contact_map(offsets_m, angles_rad)
        return cmap.apply(self.rail_frame(_frequencies(freq_hz), cmap.distances_m))

    def contact_map(self, offsets_m, angles_rad, rail_labels=None) -> ContactMap:
        """Return the map from :meth:`rail_frame` to the contact mobility of these contact points.

        A geometry evaluated at many frequency sets (a loop's certificate refining its grid) builds
        it once: ``cmap.apply(track.rail_frame(f, cmap.distances_m))`` is :meth:`contact_mobility`.

        Parameters
        ----------
        offsets_m : array_like, shape (n_c, 3)
            Contact positions relative to P0 of their own rail in the nominal frame (x along the rail,
            y lateral, z down) [m].
        angles_rad : array_like, shape (n_c,)
            Contact angles theta about x [rad].
        rail_labels : sequence, optional
            Rail of each contact; contacts on different rails do not couple (thesis eq. 7.9). Default:
            one rail.

        Returns
        -------
        ContactMap
            :class:`~loopsqueal.rail.contact_map.ContactMap` of the contact rows (cross-section offset
            ``(0, l2_i, l3_i)`` and angle ``theta_i``) and positions ``x_i = l1_i``.
        """
        offsets = require_array("offsets_m", offsets_m, shape=(None, 3))
        n_c = offsets.shape[0]
        if n_c == 0:
            raise InputError("offsets_m has no rows: expected at least one contact point")
        angles = require_array("angles_rad", angles_rad, shape=(n_c,))
        rows = [contact_transformation((0.0, offsets[i, 1], offsets[i, 2]), angles[i]) for i in range(n_c)]
        return ContactMap(offsets[:, 0], rows, rail_labels)

    def rail_frame(self, freq_hz, distances_m) -> np.ndarray:
        """Return the rail-frame mobility ``Y_0(x, f)`` at the head top, shape (m, n, 6, 6).

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.
        distances_m : array_like, shape (m,)
            Response position minus force position along the rail [m].

        Returns
        -------
        numpy.ndarray, shape (m, n, 6, 6), complex
            DOF order [ux, uy, uz, rx, ry, rz]; m/(N s), rad/(N m s), and m/(N m s) or rad/(N s) for
            the cross terms.
        """
        return self._mobilities(freq_hz, distances_m)[1]

    def contact_frd(self, freq_hz, offsets_m, angles_rad):
        """Return :meth:`contact_mobility` as a ``control.FrequencyResponseData`` (omega = 2 pi f).

        Inputs ``f_<dof>[c]`` (forces on the rail) and outputs ``v_<dof>[c]`` (rail velocities) for
        ``dof`` in x, y, z, spin and contact ``c = 0 .. n_c - 1`` (the signal names of every block,
        :mod:`loopsqueal.blocks`).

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
        control.FrequencyResponseData
            4 n_c inputs and outputs, the :meth:`contact_mobility` at omega = 2 pi f [rad/s]; named
            ``<name>_contacts``.
        """
        import control

        from loopsqueal.blocks import contact_signal_names

        f = _frequencies(freq_hz)
        y = self.contact_mobility(f, offsets_m, angles_rad)
        m = y.shape[1]
        return control.FrequencyResponseData(
            np.transpose(y, (1, 2, 0)),
            2.0 * np.pi * f,
            inputs=contact_signal_names("f", m),
            outputs=contact_signal_names("v", m),
            name=(self.name or "track") + "_contacts",
        )

    # -- the block protocol (loopsqueal.blocks) -----------------------------------------------------
    @property
    def n_dofs(self) -> int:
        """4: as a mobility block the track is seen at its nominal contact point (angle 0)."""
        return 4

    @property
    def is_passive(self) -> bool:
        """True: the infinite track on its damped support absorbs power at every frequency."""
        return True

    def mobility(self, freq_hz) -> np.ndarray:
        """Return the contact-DOF mobility ``[x, y, z, spin]`` at the nominal point, angle 0.

        Parameters
        ----------
        freq_hz : array_like, shape (n,)
            Frequencies [Hz], > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 4, 4), complex
            The :meth:`contact_mobility` of one contact at P0 with angle 0, DOFs
            [x, y, z, spin]: m/(N s) for force-translation, rad/(N m s) for moment-spin, m/(N m s)
            and rad/(N s) for the cross terms.
        """
        return self.contact_mobility(freq_hz, np.zeros((1, 3)), np.zeros(1))

    def at_contacts(self, points, rail_ids=None, *, name: str = "rail"):
        """Return the track at rail contact points as a :class:`~loopsqueal.rail.track_block.TrackBlock`.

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
            The mobility block of this track at ``points``, 4 DOFs [x, y, z, spin] per contact.
        """
        from loopsqueal.rail.track_block import TrackBlock

        return TrackBlock.from_points(self, points, rail_ids, name)
