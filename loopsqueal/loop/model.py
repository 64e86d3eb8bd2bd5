"""The squeal loop: a wheel block, a rail block (or a rigid rail) and N contacts.

:class:`SquealLoop` is the one loop type of the toolbox. It holds two mobility blocks at the stacked
contact DOFs ``[x, y, z, spin]`` (:mod:`loopsqueal.blocks`; ``CONVENTIONS.md``, "Blocks") -- the
wheel (force on the wheel -> wheel velocity) and the rail (force on the rail -> rail velocity, ``None``
for a rigid rail) -- with the contacts (contact springs ``k_H``, friction linearisations) and the rolling
speed. :func:`~loopsqueal.loop.build.build_loop` makes one from the physical models (a ``WheelModes``
and a ``Track`` taken to the contact points), :func:`~loopsqueal.loop.build.from_blocks` from any
python-control systems or blocks given at the contacts.

The loop evaluates the total mobility ``Y = Y^w + Y^r + Y^c`` (thesis eqs 6.25, 7.25; ``Y^c = s/k_H``
on the normal DOFs) on real frequencies, and exactly at complex ``s`` when both blocks are exact there.
A rail known on the imaginary axis only (a track, measured data) is evaluated at complex ``s`` only when
asked to be *frozen* at ``j |Im s|`` (``frozen_rail=True``, an approximation that says so); its
certified rational model (:meth:`SquealLoop.with_rational_rail`) is exact everywhere. It returns
:class:`~loopsqueal.loop.response.LoopResponse` objects with ``Y, E, K1, K2, Q``, and python-control
systems: :meth:`SquealLoop.interconnect` (the closed loop from named blocks) and
:meth:`SquealLoop.open_loop_system` (``Q(s)``) when the blocks are rational.

When the wheel block is modal (:class:`~loopsqueal.wheel.modal_block.ModalBlock`) its modal data are
used where they help: exact rigid-rail poles in ``O(n^2)``, mode-aware grids, the wheel mode behind a
pole (``wheel_freq_hz``, ``wheel_damping_ratio``, ``wheel_contact_shapes``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from loopsqueal.blocks import FrequencyDataBlock, as_block, is_exact, is_rational
from loopsqueal.loop._open_loop_kernel import open_loop_q
from loopsqueal.loop.algebra import block_diagonal, k2c_matrix, normal_indices, open_loop_matrices
from loopsqueal.loop.contacts import LoopContact
from loopsqueal.loop.response import LoopResponse
from loopsqueal.validation import InputError, require_array, require_finite
from loopsqueal.wheel.modal_block import ModalBlock

__all__ = ["SquealLoop"]

#: Relative tolerance for two frequency-data blocks to share one grid.
_GRID_RTOL = 1e-9


@dataclass(frozen=True, eq=False)
class SquealLoop:
    """A wheel/rail/contact squeal loop (thesis 6.2, 7.1), ready for the stability tools.

    Parameters
    ----------
    wheel : MobilityBlock or python-control system
        Wheel mobility at the stacked contact DOFs (``4 n_c`` inputs and outputs, force on the wheel
        [N, N m] -> velocity [m/s, rad/s]); python-control systems are wrapped by
        :func:`loopsqueal.blocks.as_block`.
    contacts : sequence of LoopContact
        The contacts, in the order of the blocks' DOFs.
    v0_m_s : float
        Rolling speed V0 [m/s], > 0.
    rail : MobilityBlock, python-control system or None
        Rail mobility at the stacked contact DOFs (force on the rail -> rail velocity); ``None`` for a
        rigid rail.
    friction_gain : float
        Scalar multiplying ``K1`` (1 = the physical loop; used by the root locus and margins).
    """

    wheel: object
    contacts: tuple
    v0_m_s: float
    rail: object = None
    friction_gain: float = 1.0
    _held: tuple = field(init=False, repr=False, compare=False, default=None)
    _rational: dict = field(init=False, repr=False, compare=False, default_factory=dict)
    _gains: dict = field(init=False, repr=False, compare=False, default_factory=dict)

    def __post_init__(self):
        contacts = tuple(self.contacts)
        if not contacts:
            raise InputError("contacts = (): expected at least one LoopContact")
        for i, c in enumerate(contacts):
            if not isinstance(c, LoopContact):
                raise InputError(f"contacts[{i}] = {type(c).__name__}: expected a LoopContact")
        m = 4 * len(contacts)
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "wheel", as_block(self.wheel, n_dofs=m, what="wheel", name="wheel"))
        if self.rail is not None:
            object.__setattr__(self, "rail", as_block(self.rail, n_dofs=m, what="rail", name="rail"))
        v0 = require_finite("v0_m_s", self.v0_m_s)
        if v0 <= 0:
            raise InputError(f"v0_m_s = {self.v0_m_s!r}: expected a rolling speed > 0 [m/s]")
        object.__setattr__(self, "v0_m_s", v0)
        object.__setattr__(self, "friction_gain", require_finite("friction_gain", self.friction_gain))
        grids = [b.freq_hz for b in (self.wheel, self.rail) if isinstance(b, FrequencyDataBlock)]
        if len(grids) == 2 and (
            grids[0].shape != grids[1].shape or not np.allclose(grids[0], grids[1], rtol=_GRID_RTOL, atol=0)
        ):
            raise InputError(
                "wheel and rail are frequency data on different grids: expected one grid (evaluate both "
                "on the same frequencies, or give one of them as a state-space model)"
            )

    @classmethod
    def modal(cls, wheel_freq_hz, wheel_damping_ratio, wheel_contact_shapes, contacts, v0_m_s, rail=None):
        """Return the loop of a modal wheel given at the contact DOFs (a :class:`ModalBlock`).

        Parameters
        ----------
        wheel_freq_hz : array_like, shape (n_modes,)
            Natural frequencies [Hz], > 0.
        wheel_damping_ratio : array_like, shape (n_modes,)
            Modal damping ratios [-], in [0, 1).
        wheel_contact_shapes : array_like, shape (n_modes, 4 n_c)
            Mass-normalised shapes at the contact DOFs ``[x, y, z, spin]`` of each contact
            [1/sqrt(kg); spin in rad/(m sqrt(kg))].
        contacts, v0_m_s, rail
            As for the class.
        """
        wheel = ModalBlock(wheel_freq_hz, wheel_damping_ratio, wheel_contact_shapes)
        return cls(wheel, contacts, v0_m_s, rail)

    # ----------------------------------------------------------------- sizes, gains, capabilities
    @property
    def n_contacts(self) -> int:
        """Number of contacts ``n_c``."""
        return len(self.contacts)

    @property
    def rail_is_rigid(self) -> bool:
        """True when the rail is rigid (``rail is None``)."""
        return self.rail is None

    @property
    def blocks(self) -> tuple:
        """The wheel block and, unless rigid, the rail block."""
        return (self.wheel,) if self.rail is None else (self.wheel, self.rail)

    @property
    def is_exact(self) -> bool:
        """True when every block can be evaluated exactly at complex ``s``."""
        return all(is_exact(b) for b in self.blocks)

    @property
    def is_rational(self) -> bool:
        """True when every block has a state-space realisation (exact poles by eigenvalues)."""
        return all(is_rational(b) for b in self.blocks)

    @property
    def data_grid_hz(self):
        """The frequency grid [Hz] of a frequency-data block (the only frequencies the loop has), or None."""
        for b in self.blocks:
            if isinstance(b, FrequencyDataBlock):
                return b.freq_hz
        return None

    @property
    def _k1(self) -> np.ndarray:
        """:attr:`k1` itself, not a copy: for the loop's own evaluations, which do not write it."""
        if "k1" not in self._gains:
            self._gains["k1"] = self.friction_gain * block_diagonal(
                np.array([c.k1(self.v0_m_s) for c in self.contacts])
            )
        return self._gains["k1"]

    @property
    def _k2c_vectors(self) -> np.ndarray:
        """:attr:`k2c_vectors` itself, not a copy (as :attr:`_k1`)."""
        if "k2c_vectors" not in self._gains:
            self._gains["k2c_vectors"] = np.array([c.k2c for c in self.contacts])
        return self._gains["k2c_vectors"]

    @property
    def k1(self) -> np.ndarray:
        """``K1 = friction_gain * blockdiag(N0_c/V0 dmu_c/dgamma_c)`` [N s/m], shape (3 n_c, 3 n_c)."""
        return self._k1.copy()

    @property
    def k2c_vectors(self) -> np.ndarray:
        """``mu_c + N0_c dmu_c/df3`` per contact [-], shape (n_c, 3)."""
        return self._k2c_vectors.copy()

    @property
    def k2c(self) -> np.ndarray:
        """``K2c`` block matrix [-], shape (3 n_c, n_c) (thesis eq. 7.42)."""
        return k2c_matrix(self.k2c_vectors)

    @property
    def contact_stiffness_n_per_m(self) -> np.ndarray:
        """Contact stiffnesses k_H [N/m], shape (n_c,)."""
        return np.array([c.contact_stiffness_n_per_m for c in self.contacts])

    # ----------------------------------------------------------------- the modal wheel
    @property
    def modal_wheel(self):
        """The wheel block when it is modal (a ``ModalBlock``), else None."""
        return self.wheel if isinstance(self.wheel, ModalBlock) else None

    def _modal(self, what: str) -> ModalBlock:
        if self.modal_wheel is None:
            raise InputError(
                f"{what}: needs a modal wheel (WheelModes / ModalBlock); this loop's wheel is "
                f"{type(self.wheel).__name__}"
            )
        return self.wheel

    @property
    def wheel_freq_hz(self) -> np.ndarray:
        """Natural frequencies of the modal wheel [Hz]."""
        return self._modal("wheel_freq_hz").freq_hz

    @property
    def wheel_damping_ratio(self) -> np.ndarray:
        """Damping ratios of the modal wheel [-]."""
        return self._modal("wheel_damping_ratio").damping_ratio

    @property
    def wheel_contact_shapes(self) -> np.ndarray:
        """Mass-normalised shapes of the modal wheel at the contact DOFs, (n_modes, 4 n_c)."""
        return self._modal("wheel_contact_shapes").shapes

    @property
    def n_modes(self) -> int:
        """Number of wheel modes (modal wheel)."""
        return self._modal("n_modes").n_modes

    def spring_held_modes(self):
        """Return ``(lam, vec)``, the eigen-decomposition of ``Omega^2 + Phi_n^T K_H Phi_n`` (computed once).

        The modal wheel held on its contact springs over a rigid rail, without friction: ``lam``
        [rad^2/s^2] ascending, ``vec`` (n_modes, n_modes) orthonormal. Used by the mode-aware grid and
        as the starts of the rigid-rail pole iteration.

        Returns
        -------
        tuple of numpy.ndarray
            ``(lam, vec)``.
        """
        if self._held is None:
            wheel = self._modal("spring_held_modes")
            w = wheel.omega_rad_s
            phi_n = wheel.shapes[:, normal_indices(self.n_contacts)]  # (n_modes, n_c)
            k = np.diag(w**2) + phi_n @ np.diag(self.contact_stiffness_n_per_m) @ phi_n.T
            lam, vec = np.linalg.eigh(k)
            lam.flags.writeable = False
            vec.flags.writeable = False
            object.__setattr__(self, "_held", (lam, vec))
        return self._held

    # ----------------------------------------------------------------- variants
    def with_friction_gain(self, gain: float) -> SquealLoop:
        """Return the loop with ``K1`` multiplied by ``gain`` (relative to the physical loop).

        Parameters
        ----------
        gain : float
            Factor on ``K1`` [-].

        Returns
        -------
        SquealLoop
            A new loop (this one is unchanged).
        """
        return replace(self, friction_gain=require_finite("gain", gain))

    def with_damping(self, factor, modes=None) -> SquealLoop:
        """Return the loop with the damping ratios of ``modes`` (indices; all if None) times ``factor``.

        Parameters
        ----------
        factor : float or array_like
            Factor on the damping ratios [-].
        modes : array_like of int, optional
            Mode indices; all if None.

        Returns
        -------
        SquealLoop
            A new loop (this one is unchanged).
        """
        return replace(self, wheel=self._modal("with_damping").with_damping(factor, modes))

    def with_wheel_damping_ratio(self, damping_ratio) -> SquealLoop:
        """Return the loop with the modal wheel's damping ratios replaced (shape (n_modes,)).

        Parameters
        ----------
        damping_ratio : array_like, shape (n_modes,)
            The new damping ratios [-].

        Returns
        -------
        SquealLoop
            A new loop (this one is unchanged).
        """
        return replace(self, wheel=self._modal("with_wheel_damping_ratio").with_damping_ratio(damping_ratio))

    def with_rail(self, rail) -> SquealLoop:
        """Return the loop with another rail block at the contacts (``None``: rigid).

        Parameters
        ----------
        rail : MobilityBlock or None
            The rail block at the contacts.

        Returns
        -------
        SquealLoop
            A new loop (this one is unchanged).
        """
        return replace(self, rail=rail)

    def with_rational_rail(self, band_hz=None) -> SquealLoop:
        """Return the loop with a rail known on the imaginary axis only replaced by its certified rational
        model (``TrackBlock.rational_model``, exact at any complex ``s``); cached per band.

        Parameters
        ----------
        band_hz : (float, float), optional
            Band of the rational model [Hz] (default the track block's default band).

        Returns
        -------
        SquealLoop
            A new loop (this one is unchanged).
        """
        if self.rail is None or is_rational(self.rail):
            return self
        if not callable(getattr(self.rail, "rational_model", None)):
            raise InputError(
                f"rail = {type(self.rail).__name__}: is known on real frequencies only and has no rational "
                "model; give it as a state-space system (measured data: fit it, e.g. "
                "loopsqueal.rail.rational.fit_rational_mobility), or ask for rail_model='frozen' poles"
            )
        key = None if band_hz is None else tuple(float(b) for b in band_hz)
        if key not in self._rational:
            self._rational[key] = self.with_rail(self.rail.rational_model(band_hz))
        return self._rational[key]

    # ----------------------------------------------------------------- mobilities
    def wheel_mobility_at(self, s) -> np.ndarray:
        """Return the wheel mobility at complex ``s`` [rad/s], shape (n_s, 4n_c, 4n_c) (exact wheels).

        Parameters
        ----------
        s : array_like of complex
            Laplace variable [rad/s].

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c)
            The mobility [m/(N s), mixed units for spin], complex.
        """
        if not is_exact(self.wheel):
            raise InputError(
                f"wheel = {type(self.wheel).__name__}: is known on real frequencies only (no exact value at "
                "complex s): give it as a state-space or modal model"
            )
        return np.asarray(self.wheel.mobility_at(np.atleast_1d(np.asarray(s, dtype=complex))), dtype=complex)

    def spring_mobility_at(self, s) -> np.ndarray:
        """Return ``Y^c = diag(s / k_H)`` on the normal DOFs (thesis eqs 6.23, 7.22-7.23).

        Parameters
        ----------
        s : array_like of complex
            Laplace variable [rad/s].

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c)
            The mobility [m/(N s), mixed units for spin], complex.
        """
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        m = 4 * self.n_contacts
        out = np.zeros((s.size, m, m), dtype=complex)
        n = normal_indices(self.n_contacts)
        out[:, n, n] = s[:, None] / self.contact_stiffness_n_per_m
        return out

    def rail_mobility(self, freq_hz) -> np.ndarray:
        """Return the rail contact mobility at real frequencies [Hz] (zeros for a rigid rail).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz].

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c)
            The mobility [m/(N s), mixed units for spin], complex.
        """
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        m = 4 * self.n_contacts
        if self.rail is None:
            return np.zeros((f.size, m, m), dtype=complex)
        y = np.asarray(self.rail.mobility(f), dtype=complex)
        if y.shape != (f.size, m, m):
            raise InputError(f"rail.mobility returned shape {y.shape}: expected {(f.size, m, m)}")
        return y

    def rail_mobility_at(self, s, *, frozen_rail: bool = False) -> np.ndarray:
        """Return the rail mobility at complex ``s`` [rad/s] (zeros for a rigid rail).

        Parameters
        ----------
        s : array_like of complex [rad/s]
        frozen_rail : bool
            For a rail known on the imaginary axis only: evaluate it at ``j |Im s|`` (the frozen-rail
            approximation). Without it such a rail is refused (use :meth:`with_rational_rail`).

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c)
            The mobility [m/(N s), mixed units for spin], complex.
        """
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        m = 4 * self.n_contacts
        if self.rail is None:
            return np.zeros((s.size, m, m), dtype=complex)
        if is_exact(self.rail):
            return np.asarray(self.rail.mobility_at(s), dtype=complex)
        if not frozen_rail:
            raise InputError(
                f"rail = {type(self.rail).__name__}: is known on the imaginary axis only; evaluate it at "
                "complex s through its rational model (loop.with_rational_rail()) or pass frozen_rail=True "
                "(the rail at j|Im s|, approximate)"
            )
        return self.rail_mobility(np.abs(s.imag) / (2.0 * np.pi))

    def mobility_at(self, s, *, frozen_rail: bool = False) -> np.ndarray:
        """Return the total mobility at complex ``s`` [rad/s] (see :meth:`rail_mobility_at`).

        Parameters
        ----------
        s : array_like of complex
            Laplace variable [rad/s].
        frozen_rail : bool
            As :meth:`rail_mobility_at`.

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c)
            The mobility [m/(N s), mixed units for spin], complex.
        """
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        y = self.wheel_mobility_at(s)
        n = normal_indices(self.n_contacts)
        y[:, n, n] += s[:, None] / self.contact_stiffness_n_per_m  # Y^c, as spring_mobility_at
        if self.rail is not None:
            y += self.rail_mobility_at(s, frozen_rail=frozen_rail)
        return y

    def mobility(self, freq_hz) -> np.ndarray:
        """Return the total mobility ``Y(j omega)`` at real frequencies ``freq_hz`` [Hz].

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz].

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c)
            The mobility [m/(N s), mixed units for spin], complex.
        """
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        if is_exact(self.wheel) and (self.rail is None or is_exact(self.rail)):
            return self.mobility_at(2j * np.pi * f)
        y = np.array(self.wheel.mobility(f), dtype=complex)
        n = normal_indices(self.n_contacts)
        y[:, n, n] += 2j * np.pi * f[:, None] / self.contact_stiffness_n_per_m
        return y + self.rail_mobility(f)

    # ----------------------------------------------------------------- the open loop
    def open_loop_at(self, s, *, frozen_rail: bool = False) -> np.ndarray:
        """Return ``Q(s)`` at complex ``s`` [rad/s], shape (n_s, 3 n_c, 3 n_c).

        Parameters
        ----------
        s : array_like of complex
            Laplace variable [rad/s].
        frozen_rail : bool
            As :meth:`rail_mobility_at`.

        Returns
        -------
        numpy.ndarray, shape (n, 3 n_c, 3 n_c)
            ``Q`` [-], complex.
        """
        return open_loop_q(self.mobility_at(s, frozen_rail=frozen_rail), self._k1, self._k2c_vectors)

    def open_loop(self, freq_hz) -> np.ndarray:
        """Return ``Q(j omega)`` at real frequencies [Hz], shape (n_freq, 3 n_c, 3 n_c).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz].

        Returns
        -------
        numpy.ndarray, shape (n, 3 n_c, 3 n_c)
            ``Q`` [-], complex.
        """
        return open_loop_q(self.mobility(freq_hz), self._k1, self._k2c_vectors)

    def response(self, freq_hz) -> LoopResponse:
        """Return Y, E, K1, K2 and Q on the frequencies ``freq_hz`` [Hz] as a LoopResponse.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz].

        Returns
        -------
        LoopResponse
            The loop's pieces on the grid.
        """
        f = require_array("freq_hz", freq_hz, ndim=1, nonnegative=True)
        y = self.mobility(f)
        e, k2, q = open_loop_matrices(y, self.k1, self.k2c_vectors)
        return LoopResponse(freq_hz=f, mobility=y, schur_mobility=e, k1=self.k1, k2=k2, open_loop=q)

    def open_loop_poles(self) -> np.ndarray:
        """Poles of ``Q(s)`` [rad/s]: the eigenvalues of the frictionless interconnection ``A0`` of
        wheel, springs and rail (:mod:`loopsqueal.loop.statespace`); computed once. A rail known on the
        imaginary axis only enters through its rational model.

        Returns
        -------
        numpy.ndarray
            The poles [rad/s], complex.
        """
        if "open_loop_poles" not in self._rational:
            from loopsqueal.loop.statespace import open_loop_matrices_ss

            loop = self if self.is_rational else self.with_rational_rail()
            self._rational["open_loop_poles"] = np.linalg.eigvals(open_loop_matrices_ss(loop)[0])
        return self._rational["open_loop_poles"].copy()

    # ----------------------------------------------------------------- python-control systems
    def interconnect(self):
        """The closed loop as a python-control system built by ``control.interconnect`` from named blocks.

        See :func:`loopsqueal.loop.statespace.interconnect_loop` (blocks, signal names, feed-through).

        Returns
        -------
        control.LinearICSystem
            The closed loop.
        """
        from loopsqueal.loop.statespace import interconnect_loop

        return interconnect_loop(self)

    def open_loop_system(self):
        """``Q(s)`` as a ``control.StateSpace`` (rational blocks), for python-control's own tools.

        See :func:`loopsqueal.loop.statespace.open_loop_system`.

        Returns
        -------
        control.StateSpace
            ``Q(s)``.
        """
        from loopsqueal.loop.statespace import open_loop_system

        return open_loop_system(self)

    def __repr__(self) -> str:
        rail = "rigid" if self.rail is None else repr(self.rail)
        v0 = f"V0 {self.v0_m_s:g} m/s"
        return f"SquealLoop({self.n_contacts} contacts, wheel {self.wheel!r}, rail {rail}, {v0})"
