"""Contact force laws of the time-domain loop: dynamic forces from sliding velocities and approach.

At each contact the loop's plant delivers ``y_c = [v^s_1, v^s_2, v^s_6, delta_c]``: the dynamic sliding
velocities (``v^r - v^w`` in the tangential DOFs [m/s, rad/s], thesis eq. 6.9) and the dynamic
compression of the contact spring [m]. The law returns the dynamic forces acting on the rail
``u_c = [f_1, f_2, f_6, f_3]`` [N, N, N m, N] -- fluctuations about the steady forces -- and their
Jacobian ``du/dy``.

:class:`NonlinearContactLaw` (thesis eqs 6.14-6.17, 6.15 made exact)
    Normal: Hertz's law ``N = N0 ((delta0 + delta) / delta0)^(3/2)`` with ``delta0 = 3 N0 / (2 k_H)``
    (so that ``dN/d delta = k_H`` at the steady state), and ``N = 0`` when the bodies separate
    (loss of contact). Tangential: ``F_t = N mu(gamma0 + v^s / V0, N)`` with the *same* creep-force
    model the frequency domain linearises (FASTSIM with falling friction by default), the Hertz
    semi-axes following the load as ``N^(1/3)``. Any registered friction law runs
    (:mod:`loopsqueal.contact.registry`): a contact whose model is a
    :class:`~loopsqueal.contact.creep_force.FastsimCreepForce` (whatever its friction law) is
    evaluated on a precomputed smooth surface of FASTSIM (:mod:`.friction_surface`: exact value and
    slope at the steady state, error reported) unless ``surface_nodes=None``; any other model's
    ``mu`` is called directly. The Jacobian is by one-sided differences (steps as
    :mod:`loopsqueal.contact.linearise`), all states of a step in one vectorised call.
:class:`LinearContactLaw`
    The linearisation itself, ``f_t = K1 v^s + k2c k_H delta``, ``f_3 = k_H delta`` (thesis eqs
    6.36-6.42): a prescribed case runs as a linear simulation with it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from loopsqueal.contact.creep_force import FastsimCreepForce
from loopsqueal.contact.hertz import hertz_contact, hertz_semi_axes, shear_modulus
from loopsqueal.contact.kalker import kalker_coefficients
from loopsqueal.timedomain.friction_surface import DEFAULT_NODES, FastsimSurface, patch_at_load
from loopsqueal.timedomain.surface_stack import SurfaceStack
from loopsqueal.validation import InputError, require_array, require_positive

__all__ = ["LinearContactLaw", "NonlinearContactLaw", "FrictionLawSpec"]

_FLOOR = np.array([1e-7, 1e-7, 1e-5])  # creepage step floors as in contact/linearise.py
_REL = 1e-3
_UNIT_STEPS = np.eye(3)  # rows 1-3 of the Jacobian's stencil step one creepage each


@dataclass(frozen=True)
class FrictionLawSpec:
    """The nonlinear friction law of one contact (what a case file's ``[contact.friction]`` gives).

    Parameters
    ----------
    model : object
        A creep-force model (:func:`loopsqueal.contact.creep_force_model`, any registered law).
    creepage : array_like, shape (3,)
        Steady creepages ``[gamma10 (-), gamma20 (-), gamma60 (1/m)]``.
    wheel_rolling_radius_m, wheel_transverse_radius_m, rail_transverse_radius_m : float
        Radii of curvature [m] (0 = flat), as :func:`loopsqueal.contact.hertz_contact`.
    young_pa, poisson : float
        Elastic constants [Pa, -].
    """

    model: object
    creepage: np.ndarray
    wheel_rolling_radius_m: float
    wheel_transverse_radius_m: float
    rail_transverse_radius_m: float
    young_pa: float = 2.1e11
    poisson: float = 0.3

    def __post_init__(self):
        if not hasattr(self.model, "mu"):
            raise InputError(f"model = {self.model!r}: expected a creep-force model with mu(creepage, patch)")
        object.__setattr__(self, "creepage", require_array("creepage", self.creepage, shape=(3,)))


@dataclass(frozen=True)
class LinearContactLaw:
    """Linearised contact forces ``u = J y`` (see module docstring).

    Parameters
    ----------
    k1 : array_like, shape (n_c, 3, 3)
        ``N0/V0 dmu/dgamma`` per contact [N s/m].
    k2c : array_like, shape (n_c, 3)
        ``mu + N0 dmu/df3`` per contact [-].
    stiffness_n_per_m : array_like, shape (n_c,)
        Contact stiffnesses k_H [N/m].
    normal_load_n : array_like, shape (n_c,)
        Steady normal loads N0 [N] (for reporting total loads).
    """

    k1: np.ndarray
    k2c: np.ndarray
    stiffness_n_per_m: np.ndarray
    normal_load_n: np.ndarray
    jacobian: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        k1 = require_array("k1", self.k1, shape=(None, 3, 3))
        n_c = k1.shape[0]
        k2c = require_array("k2c", self.k2c, shape=(n_c, 3))
        kh = require_array("stiffness_n_per_m", self.stiffness_n_per_m, shape=(n_c,), positive=True)
        n0 = require_array("normal_load_n", self.normal_load_n, shape=(n_c,), positive=True)
        object.__setattr__(self, "normal_load_n", n0)
        jac = np.zeros((n_c, 4, 4))
        jac[:, :3, :3] = k1
        jac[:, :3, 3] = k2c * kh[:, None]
        jac[:, 3, 3] = kh
        for name, val in (("k1", k1), ("k2c", k2c), ("stiffness_n_per_m", kh), ("jacobian", jac)):
            object.__setattr__(self, name, val)

    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return int(self.k1.shape[0])

    @property
    def is_linear(self) -> bool:
        """True: the law is its own linearisation."""
        return True

    def forces(self, y: np.ndarray, *, with_jacobian: bool = False):
        """Return ``u`` (n_c, 4) for ``y`` (n_c, 4) [and the Jacobian (n_c, 4, 4)].

        Parameters
        ----------
        y : numpy.ndarray, shape (n_c, 4)
            Contact outputs ``[v^s_1, v^s_2, v^s_6, delta]`` per contact [m/s, m/s, rad/s, m].
        with_jacobian : bool
            Also return the Jacobian.

        Returns
        -------
        numpy.ndarray or tuple
            ``u`` (n_c, 4) [N, N, N m, N], with the Jacobian ``du/dy`` (n_c, 4, 4) when asked.
        """
        u = np.einsum("cij,cj->ci", self.jacobian, y)
        return (u, self.jacobian) if with_jacobian else u

    def normal_load(self, y: np.ndarray) -> np.ndarray:
        """Total normal load ``N0 + k_H delta`` [N] for ``y`` (..., n_c, 4) (no loss of contact: linear law).

        Parameters
        ----------
        y : numpy.ndarray, shape (..., n_c, 4)
            Contact outputs ``[v^s_1, v^s_2, v^s_6, delta]`` per contact [m/s, m/s, rad/s, m] (of one
            state, or of a history of them).

        Returns
        -------
        numpy.ndarray, shape (..., n_c)
            The normal loads [N].
        """
        return self.normal_load_n + self.stiffness_n_per_m * y[..., 3]


class NonlinearContactLaw:
    """Hertz springs with loss of contact and a nonlinear creep-force law at every contact.

    Parameters
    ----------
    specs : sequence of FrictionLawSpec or None
        One per contact; ``None`` = a frictionless contact (normal Hertz spring only).
    normal_load_n : array_like, shape (n_c,)
        Steady normal loads N0 [N].
    stiffness_n_per_m : array_like, shape (n_c,)
        Linearised Hertz stiffnesses k_H [N/m] at N0 (fix ``delta0 = 1.5 N0 / k_H``).
    v0_m_s : float
        Rolling speed V0 [m/s].
    surface_nodes : int or None
        Nodes per axis of the precomputed FASTSIM surface of each FASTSIM contact
        (:class:`~.friction_surface.FastsimSurface`, value and slope exact at the steady state, its
        error in :meth:`surface_report`); ``None`` calls FASTSIM itself at every step.
    """

    is_linear = False

    def __init__(self, specs, normal_load_n, stiffness_n_per_m, v0_m_s, *, surface_nodes=DEFAULT_NODES):
        self.specs = tuple(specs)
        n_c = len(self.specs)
        if n_c == 0:
            raise InputError("specs is empty: expected one FrictionLawSpec per contact")
        for k, s in enumerate(self.specs):
            if s is not None and not isinstance(s, FrictionLawSpec):
                raise InputError(f"specs[{k}] = {type(s).__name__}: expected a FrictionLawSpec or None")
        self.n0 = require_array("normal_load_n", normal_load_n, shape=(n_c,), positive=True)
        self.kh = require_array("stiffness_n_per_m", stiffness_n_per_m, shape=(n_c,), positive=True)
        self.v0 = require_positive("v0_m_s", v0_m_s)
        self.delta0 = 1.5 * self.n0 / self.kh
        self.gamma0 = np.array([np.zeros(3) if s is None else s.creepage for s in self.specs])
        a0, b0, g, coef = [], [], [], []
        for s in self.specs:
            if s is None:
                a0.append(0.0)
                b0.append(0.0)
                g.append(0.0)
                coef.append(None)
                continue
            shape = hertz_contact(
                1.0,
                s.wheel_rolling_radius_m,
                s.wheel_transverse_radius_m,
                s.rail_transverse_radius_m,
                young_pa=s.young_pa,
                poisson=s.poisson,
            )
            a, b, _ = hertz_semi_axes(
                1.0, shape.curvature_long_per_m, shape.curvature_lat_per_m, shape.reduced_modulus_pa
            )
            a0.append(float(a))
            b0.append(float(b))
            g.append(shear_modulus(s.young_pa, s.poisson))
            coef.append(kalker_coefficients(shape.a_over_b, s.poisson))
        self._a1 = np.array(a0)  # semi-axes at 1 N; scale as N^(1/3)
        self._b1 = np.array(b0)
        self._g = np.array(g)
        self._coef = coef
        self._surfaces = [None] * n_c
        if surface_nodes is not None:
            for c, s in enumerate(self.specs):
                if s is not None and isinstance(s.model, FastsimCreepForce):
                    self._surfaces[c] = FastsimSurface(
                        s.model, a0[c], b0[c], g[c], coef[c],
                        anchor_creepage=self.gamma0[c], anchor_load_n=self.n0[c],
                        anchor_steps=np.maximum(_REL * np.abs(self.gamma0[c]), _FLOOR),
                        nodes=surface_nodes,
                    )  # fmt: skip
        self.mu0 = self._mu(self.gamma0, self.n0, np.arange(n_c))
        self.f0 = self.n0[:, None] * self.mu0

    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return len(self.specs)

    def output_scale(self) -> np.ndarray:
        """Scale of each output ``[v^s_1, v^s_2, v^s_6, delta]`` per contact (n_c, 4): the rolling speed
        V0 [m/s] (and V0 per metre for the spin [rad/s]) and the static approach delta0 [m] -- the
        units of the integrator's tolerance.

        Returns
        -------
        numpy.ndarray, shape (n_c, 4)
            The scales [m/s, m/s, rad/s, m].
        """
        scale = np.empty((self.n_contacts, 4))
        scale[:, :3] = self.v0
        scale[:, 3] = self.delta0
        return scale

    def surface_report(self) -> list:
        """Per contact: the FASTSIM surface's accuracy report and count of states outside its table, or
        None (FASTSIM called directly).

        Returns
        -------
        list
            One entry per contact: a dict, or None.
        """
        return [
            None if sf is None else {**sf.report, "outside_states": sf.outside_states}
            for sf in self._surfaces
        ]

    def _surface_stack(self):
        """Every contact's FASTSIM surface as one evaluation (:mod:`.surface_stack`; built on first use),
        or None when a contact has none or their knots differ."""
        if "_stack" not in self.__dict__:
            ok = SurfaceStack.compatible(self._surfaces)
            self._stack = SurfaceStack(self._surfaces) if ok else None
        return self._stack

    def _contact_mu(self, c: int, gamma, load):
        """mu at creepage rows ``gamma`` (k, 3) and loads (k,) > 0 of contact ``c``."""
        if self.specs[c] is None:
            return np.zeros_like(gamma)
        if self._surfaces[c] is not None:
            return self._surfaces[c].mu(gamma, load)
        patch = patch_at_load(self._a1[c], self._b1[c], self._g[c], self._coef[c], load)
        return np.atleast_2d(self.specs[c].model.mu(gamma, patch))

    def _mu(self, gamma, load, which):
        """mu at creepage rows ``gamma`` (k, 3), loads (k,) > 0, for contacts ``which`` (k,)."""
        out = np.empty_like(gamma)
        for c in np.unique(which):
            sel = which == c
            out[sel] = self._contact_mu(int(c), gamma[sel], load[sel])
        return out

    def normal_load(self, y: np.ndarray) -> np.ndarray:
        """Total normal load N [N] (0 after loss of contact), shape (..., n_c).

        Parameters
        ----------
        y : numpy.ndarray, shape (..., n_c, 4)
            Contact outputs ``[v^s_1, v^s_2, v^s_6, delta]`` per contact [m/s, m/s, rad/s, m] (of one
            state, or of a history of them).

        Returns
        -------
        numpy.ndarray, shape (..., n_c)
            The normal loads [N].
        """
        ratio = np.maximum(1.0 + y[..., 3] / self.delta0, 0.0)
        return self.n0 * ratio**1.5

    def forces(self, y: np.ndarray, *, with_jacobian: bool = False):
        """Return the dynamic forces ``u`` (n_c, 4) [and the Jacobian ``du/dy`` (n_c, 4, 4)].

        Parameters
        ----------
        y : numpy.ndarray, shape (n_c, 4)
            Contact outputs ``[v^s_1, v^s_2, v^s_6, delta]`` per contact [m/s, m/s, rad/s, m].
        with_jacobian : bool
            Also return the Jacobian.

        Returns
        -------
        numpy.ndarray or tuple
            ``u`` (n_c, 4) [N, N, N m, N], with the Jacobian ``du/dy`` (n_c, 4, 4) when asked.
        """
        n_c = self.n_contacts
        gam = self.gamma0 + y[:, :3] / self.v0
        load = self.normal_load(y)
        in_contact = load > 0.0
        if not with_jacobian:
            u = np.zeros((n_c, 4))
            idx = np.flatnonzero(in_contact)
            if idx.size:
                u[idx, :3] = load[idx, None] * self._mu(gam[idx], load[idx], idx)
            u[:, :3] -= self.f0
            u[:, 3] = load - self.n0
            return u
        h = np.maximum(_REL * np.abs(gam), _FLOOR)  # creepage steps (n_c, 3)
        h_load = _REL * np.maximum(load, 1e-3 * self.n0)
        stencil_g = np.repeat(gam[:, None, :], 5, axis=1)
        stencil_n = np.repeat(load[:, None], 5, axis=1)
        stencil_g[:, 1:4] += h[:, None, :] * _UNIT_STEPS  # rows 1-3: one creepage stepped each
        stencil_n[:, 4] += h_load
        # each contact's five rows at once (the surface of a contact in one call, no row masks: this
        # runs once or twice per time step)
        stack = self._surface_stack()
        if stack is not None and in_contact.all():
            mu = stack.mu(stencil_g, stencil_n)
        else:
            mu = np.zeros((n_c, 5, 3))
            for c in np.flatnonzero(in_contact):
                mu[c] = self._contact_mu(c, stencil_g[c], stencil_n[c])
        ft = stencil_n[:, :, None] * mu  # (n_c, 5, 3)
        u = np.zeros((n_c, 4))
        u[:, :3] = ft[:, 0] - self.f0
        u[:, 3] = load - self.n0
        jac = np.zeros((n_c, 4, 4))
        # column j: (ft[:, 1 + j] - ft[:, 0]) / (h_j V0), all three at once
        jac[:, :3, :3] = np.swapaxes((ft[:, 1:4] - ft[:, :1]) / (h[:, :, None] * self.v0), 1, 2)
        # dN/d delta = k_H sqrt(1 + delta/delta0) = k_H (N/N0)^(1/3)
        dn_ddelta = np.where(in_contact, self.kh * np.cbrt(load / self.n0), 0.0)
        jac[:, :3, 3] = (ft[:, 4] - ft[:, 0]) / h_load[:, None] * dn_ddelta[:, None]
        jac[:, 3, 3] = dn_ddelta
        if not in_contact.all():
            jac[~in_contact, :3, :] = 0.0
        return u, jac
