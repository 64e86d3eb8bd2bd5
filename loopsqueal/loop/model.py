"""The squeal loop of a modal wheel, a rail (rigid or a mobility model) and N contacts.

:class:`SquealLoop` holds everything the loop needs in the contact frames: the wheel's natural
frequencies, damping ratios and mass-normalised contact mode shapes ``Phi_c = T Phi_0`` (thesis
eqs 6.20, 7.15-7.19), the rail's contact mobility (or ``None`` for a rigid rail), the contacts and the
rolling speed. It evaluates the total mobility ``Y = Y^w + Y^r + Y^c`` (thesis eqs 6.25, 7.25) on real
frequencies and, for the wheel and the contact springs exactly, at complex ``s`` (the rail there is
*frozen* at ``j |Im s|``: its mobility is known on the imaginary axis only), and returns
:class:`~loopsqueal.loop.response.LoopResponse` objects with ``Y, E, K1, K2, Q``.

The wheel mobility is the modal sum (thesis eq. 6.20, mass-normalised, ``m_n = 1``)::

    Y^w(s) = sum_n  s phi_n phi_n^T / (s^2 + 2 zeta_n omega_n s + omega_n^2).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from loopsqueal.loop.algebra import block_diagonal, k2c_matrix, normal_indices, open_loop_matrices
from loopsqueal.loop.contacts import LoopContact
from loopsqueal.loop.response import LoopResponse
from loopsqueal.validation import InputError, require_array, require_finite, require_positive
from loopsqueal.wheel.modal_sum import modal_sum_products

__all__ = ["SquealLoop"]


@dataclass(frozen=True, eq=False)
class SquealLoop:
    """A wheel/rail/contact squeal loop (thesis 6.2, 7.1), ready for the stability tools.

    Parameters
    ----------
    wheel_freq_hz : array_like, shape (n_modes,)
        Wheel natural frequencies [Hz], > 0.
    wheel_damping_ratio : array_like, shape (n_modes,)
        Modal damping ratios zeta [-], in [0, 1).
    wheel_contact_shapes : array_like, shape (n_modes, 4 n_c)
        Mass-normalised mode shapes at the contact DOFs ``[x, y, z, spin]`` of each contact, in the
        contact frames [1/sqrt(kg); spin entries in rad/(m sqrt(kg))].
    contacts : sequence of LoopContact
        The contacts, in the order of the shape columns.
    v0_m_s : float
        Rolling speed V0 [m/s], > 0.
    rail : object or None
        ``None`` for a rigid rail; otherwise an object with ``contact_mobility(freq_hz)`` returning
        the rail mobility at the stacked contact DOFs, shape ``(n_freq, 4 n_c, 4 n_c)``.
    friction_gain : float
        Scalar multiplying ``K1`` (1 = the physical loop; used by the root locus and margins).
    """

    wheel_freq_hz: np.ndarray
    wheel_damping_ratio: np.ndarray
    wheel_contact_shapes: np.ndarray
    contacts: tuple
    v0_m_s: float
    rail: object = None
    friction_gain: float = 1.0
    _pair_products: np.ndarray = field(init=False, repr=False, compare=False)
    _pair_upper: np.ndarray = field(init=False, repr=False, compare=False)
    _pair_gather: np.ndarray = field(init=False, repr=False, compare=False)
    _held: tuple = field(init=False, repr=False, compare=False, default=None)

    def __post_init__(self):
        f = require_array("wheel_freq_hz", self.wheel_freq_hz, ndim=1, positive=True)
        z = require_array("wheel_damping_ratio", self.wheel_damping_ratio, shape=(f.size,), nonnegative=True)
        if np.any(z >= 1.0):
            raise InputError(f"wheel_damping_ratio has max {z.max()!r}: expected every entry < 1")
        contacts = tuple(self.contacts)
        if not contacts:
            raise InputError("contacts = (): expected at least one LoopContact")
        for i, c in enumerate(contacts):
            if not isinstance(c, LoopContact):
                raise InputError(f"contacts[{i}] = {type(c).__name__}: expected a LoopContact")
        phi = require_array(
            "wheel_contact_shapes", self.wheel_contact_shapes, shape=(f.size, 4 * len(contacts))
        )
        object.__setattr__(self, "wheel_freq_hz", f)
        object.__setattr__(self, "wheel_damping_ratio", z)
        object.__setattr__(self, "wheel_contact_shapes", phi)
        object.__setattr__(self, "contacts", contacts)
        object.__setattr__(self, "v0_m_s", require_positive("v0_m_s", self.v0_m_s))
        object.__setattr__(self, "friction_gain", require_finite("friction_gain", self.friction_gain))
        if self.rail is not None and not hasattr(self.rail, "contact_mobility"):
            raise InputError(
                f"rail = {type(self.rail).__name__}: expected None (rigid) or an object with "
                "contact_mobility(freq_hz)"
            )
        m = phi.shape[1]
        object.__setattr__(self, "_pair_products", (phi[:, :, None] * phi[:, None, :]).reshape(f.size, m * m))
        # the wheel mobility is symmetric: the modal sum runs over the m (m + 1) / 2 distinct pairs only
        iu, ju = np.triu_indices(m)
        col = np.empty((m, m), dtype=int)
        col[iu, ju] = col[ju, iu] = np.arange(iu.size)
        object.__setattr__(self, "_pair_upper", np.ascontiguousarray(phi[:, iu] * phi[:, ju]))
        object.__setattr__(self, "_pair_gather", col.ravel())

    # ----------------------------------------------------------------- sizes and gains
    @property
    def n_contacts(self) -> int:
        """Number of contacts ``n_c``."""
        return len(self.contacts)

    @property
    def n_modes(self) -> int:
        """Number of wheel modes."""
        return self.wheel_freq_hz.size

    @property
    def rail_is_rigid(self) -> bool:
        """True when the rail is rigid (``rail is None``)."""
        return self.rail is None

    @property
    def k1(self) -> np.ndarray:
        """``K1 = friction_gain * blockdiag(N0_c/V0 dmu_c/dgamma_c)`` [N s/m], shape (3 n_c, 3 n_c)."""
        return self.friction_gain * block_diagonal(np.array([c.k1(self.v0_m_s) for c in self.contacts]))

    @property
    def k2c_vectors(self) -> np.ndarray:
        """``mu_c + N0_c dmu_c/df3`` per contact [-], shape (n_c, 3)."""
        return np.array([c.k2c for c in self.contacts])

    @property
    def k2c(self) -> np.ndarray:
        """``K2c`` block matrix [-], shape (3 n_c, n_c) (thesis eq. 7.42)."""
        return k2c_matrix(self.k2c_vectors)

    @property
    def contact_stiffness_n_per_m(self) -> np.ndarray:
        """Contact stiffnesses k_H [N/m], shape (n_c,)."""
        return np.array([c.contact_stiffness_n_per_m for c in self.contacts])

    def spring_held_modes(self):
        """Return ``(lam, vec)``, the eigen-decomposition of ``Omega^2 + Phi_n^T K_H Phi_n`` (computed once).

        The wheel held on its contact springs over a rigid rail, without friction: ``lam`` [rad^2/s^2]
        ascending, ``vec`` (n_modes, n_modes) orthonormal. Used by the mode-aware grid and as the
        starts of the rigid-rail pole iteration.
        """
        if self._held is None:
            w = 2.0 * np.pi * self.wheel_freq_hz
            phi_n = self.wheel_contact_shapes[:, normal_indices(self.n_contacts)]  # (n_modes, n_c)
            k = np.diag(w**2) + phi_n @ np.diag(self.contact_stiffness_n_per_m) @ phi_n.T
            lam, vec = np.linalg.eigh(k)
            lam.flags.writeable = False
            vec.flags.writeable = False
            object.__setattr__(self, "_held", (lam, vec))
        return self._held

    # ----------------------------------------------------------------- variants
    def with_friction_gain(self, gain: float) -> SquealLoop:
        """Return the loop with ``K1`` multiplied by ``gain`` (relative to the physical loop)."""
        return replace(self, friction_gain=require_finite("gain", gain))

    def with_damping(self, factor, modes=None) -> SquealLoop:
        """Return the loop with the damping ratios of ``modes`` (indices; all if None) times ``factor``."""
        fac = require_positive("factor", factor)
        z = self.wheel_damping_ratio.copy()
        idx = np.arange(self.n_modes) if modes is None else np.atleast_1d(np.asarray(modes, dtype=int))
        z[idx] = np.minimum(z[idx] * fac, 0.999)
        return replace(self, wheel_damping_ratio=z)

    # ----------------------------------------------------------------- mobilities
    def wheel_mobility_at(self, s) -> np.ndarray:
        """Return the wheel mobility at complex frequencies ``s`` [rad/s], shape (n_s, 4n_c, 4n_c).

        Exact modal sum (thesis eq. 6.20) at any complex ``s``.
        """
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        m = 4 * self.n_contacts
        w = 2.0 * np.pi * self.wheel_freq_hz
        upper = modal_sum_products(w, self.wheel_damping_ratio, self._pair_upper, s)
        return upper[:, self._pair_gather].reshape(s.size, m, m)

    def spring_mobility_at(self, s) -> np.ndarray:
        """Return ``Y^c = diag(s / k_H)`` on the normal DOFs (thesis eqs 6.23, 7.22-7.23)."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        m = 4 * self.n_contacts
        out = np.zeros((s.size, m, m), dtype=complex)
        n = normal_indices(self.n_contacts)
        out[:, n, n] = s[:, None] / self.contact_stiffness_n_per_m
        return out

    def rail_mobility(self, freq_hz) -> np.ndarray:
        """Return the rail contact mobility at real frequencies [Hz] (zeros for a rigid rail)."""
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        m = 4 * self.n_contacts
        if self.rail is None:
            return np.zeros((f.size, m, m), dtype=complex)
        y = np.asarray(self.rail.contact_mobility(f), dtype=complex)
        if y.shape != (f.size, m, m):
            raise InputError(f"rail.contact_mobility returned shape {y.shape}: expected {(f.size, m, m)}")
        return y

    def mobility_at(self, s) -> np.ndarray:
        """Return the total mobility at complex ``s`` [rad/s]; the rail frozen at ``j |Im s|``."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        y = self.wheel_mobility_at(s)
        n = normal_indices(self.n_contacts)
        y[:, n, n] += s[:, None] / self.contact_stiffness_n_per_m  # Y^c, as spring_mobility_at
        if self.rail is not None:
            y += self.rail_mobility(np.abs(s.imag) / (2.0 * np.pi))
        return y

    def mobility(self, freq_hz) -> np.ndarray:
        """Return the total mobility ``Y(j omega)`` at real frequencies ``freq_hz`` [Hz]."""
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        return self.mobility_at(2j * np.pi * f)

    # ----------------------------------------------------------------- the open loop
    def open_loop_at(self, s) -> np.ndarray:
        """Return ``Q(s)`` at complex ``s`` [rad/s], shape (n_s, 3 n_c, 3 n_c)."""
        return open_loop_matrices(self.mobility_at(s), self.k1, self.k2c_vectors)[2]

    def open_loop(self, freq_hz) -> np.ndarray:
        """Return ``Q(j omega)`` at real frequencies [Hz], shape (n_freq, 3 n_c, 3 n_c)."""
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        return self.open_loop_at(2j * np.pi * f)

    def response(self, freq_hz) -> LoopResponse:
        """Return Y, E, K1, K2 and Q on the frequencies ``freq_hz`` [Hz] as a LoopResponse."""
        f = require_array("freq_hz", freq_hz, ndim=1, nonnegative=True)
        y = self.mobility(f)
        e, k2, q = open_loop_matrices(y, self.k1, self.k2c_vectors)
        return LoopResponse(freq_hz=f, mobility=y, schur_mobility=e, k1=self.k1, k2=k2, open_loop=q)
