"""A precomputed smooth surface of FASTSIM for the time domain: the same creep forces, ~50x cheaper.

Why a surface
-------------
Every step of the nonlinear integration needs the creep forces and their Jacobian at every contact,
five FASTSIM states per contact (:mod:`.contact_law`). FASTSIM's strip recursion runs element by
element in Python (:mod:`loopsqueal.contact.fastsim`), so a call costs ~0.35 ms however few states it
gets: two contacts take ~1.2 ms of the ~1.9 ms a step costs, and 0.5 s of squeal (~90 000 steps) takes
minutes. Its discrete adhesion/slip switching also makes the force a piecewise-smooth function of the
creepage, whose kinks the linearly implicit update crosses step after step. A tensor-product cubic
B-spline of FASTSIM is smooth and costs ~15 us for all the states of a step. No library tabulates a
creep-force law; the spline itself is scipy's (``make_interp_spline``, ``NdBSpline``).

The similarity that makes it three-dimensional
----------------------------------------------
With the Hertz semi-axes scaling as ``a = a1 s``, ``b = b1 s``, ``s = N^(1/3)`` (a1, b1 at 1 N, a/b and
Kalker's coefficients fixed) and a traction bound ``mu_b``, FASTSIM's recursion is invariant (its grid
is fixed relative to a, b; flexibilities scale as a, the bound as ``mu_b N / (a b) = mu_b s``):

    F_i = mu_b N T_i(xi),  M_6 = mu_b N s T_6(xi),
    xi = (gamma1 / (mu_b s), gamma2 / (mu_b s), gamma6 / mu_b),

with ``T`` = FASTSIM's ``[F1, F2, M6]`` of the 1 N patch at bound 1 and creepage ``xi``. So one 3-D
table of ``T`` per contact serves every load and every falling coefficient: the falling law itself
(``mu_b = mu0 tau(gamma_c)``, and the per-direction reading) stays exact and analytic
(:meth:`loopsqueal.contact.creep_force.FastsimCreepForce.traction_bound`). The identity is checked
against direct FASTSIM in ``tests/timedomain/test_friction_surface.py``.

Table and accuracy
------------------
Per axis, nodes uniform in ``q`` with ``xi_i = r_i A sinh(beta q)``, ``q`` in [-1, 1]: ``r_i`` is the
creepage of linear theory's saturation (``1 / (G a1 b1 C11)``, ``1 / (G a1 b1 C22)``,
``1 / (G (a1 b1)^(3/2) C23)``), the spacing at ``xi = 0`` is ``origin_spacing`` r_i and the last node
is at ``span`` r_i. ``T`` is odd, ``T(-xi) = -T(xi)``, so only half the table is computed. A state
outside the table (``|xi_i| > span r_i``: large creepage, or a load near loss of contact) is deep in
full sliding, where FASTSIM's force depends on the direction of ``xi`` only; it is evaluated on the
table's edge along its own direction (radial projection, continuous at the edge -- calling FASTSIM
there instead would make the force law jump by the interpolation error, which stalls the
integrator's Newton iterations). The projection's error against FASTSIM at 3 x the span is tested.
The spline's error against FASTSIM is measured when the surface is made
(:attr:`FastsimSurface.report`: maximum and RMS over random states around the steady state, in
units of ``mu_b N``), and is carried into the simulation's JSON.

Anchoring at the steady state
-----------------------------
The linear regime of a simulation must reproduce the frequency domain's poles, whose friction slope
is FASTSIM's own. So the surface is corrected near the steady state ``xi0`` by a Gaussian-windowed
first-order Taylor term, ``T_c = T_s + w(xi) (dT0 + G0 (xi - xi0))``, with ``dT0`` and ``G0`` the
differences of value and one-sided slope (the steps of :mod:`.contact_law`) between FASTSIM and the
spline at ``xi0``; ``w`` has zero gradient at ``xi0`` and a width of one table cell, so value and
slope there are FASTSIM's and the correction is of the size of the interpolation error elsewhere.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.interpolate import NdBSpline, make_interp_spline
from scipy.optimize import brentq

from loopsqueal.contact.creep_force import ContactPatch, FastsimCreepForce
from loopsqueal.contact.fastsim import fastsim
from loopsqueal.contact.kalker import KalkerCoefficients
from loopsqueal.validation import InputError, require_array, require_positive

__all__ = ["FastsimSurface", "DEFAULT_NODES", "patch_at_load"]

DEFAULT_NODES = 61
_CHUNK = 4000  # FASTSIM states per call while tabulating (memory ~ chunk x grid x 8 B per array)


def patch_at_load(semi_axis_long_m, semi_axis_lat_m, shear_modulus_pa, coefficients, load_n) -> ContactPatch:
    """The Hertz patch of states at loads ``load_n`` (k,) [N]: semi-axes ``a1, b1`` [m] of the 1 N patch
    scaled by ``N^(1/3)``, the shear modulus [Pa] and Kalker's (scalar) coefficients repeated per state.

    Parameters
    ----------
    semi_axis_long_m, semi_axis_lat_m : float
        Semi-axes of the 1 N patch [m].
    shear_modulus_pa : float
        Shear modulus [Pa].
    coefficients : KalkerCoefficients
        Kalker's coefficients (scalars).
    load_n : array_like, shape (k,)
        Normal loads [N].

    Returns
    -------
    ContactPatch
        The patches, one per state.
    """
    load = np.asarray(load_n, float)
    s = np.cbrt(load)
    return ContactPatch(
        semi_axis_long_m=semi_axis_long_m * s,
        semi_axis_lat_m=semi_axis_lat_m * s,
        normal_load_n=load,
        shear_modulus_pa=shear_modulus_pa,
        coefficients=KalkerCoefficients(
            *(np.full(load.size, float(getattr(coefficients, c))) for c in ("c11", "c22", "c23", "c33"))
        ),
    )


@dataclass(frozen=True)
class _Grid:
    """Node map of one axis: ``xi = scale * sinh(beta q)``, q uniform on [-1, 1]."""

    scale: float
    beta: float
    nodes: int

    @classmethod
    def make(cls, ref: float, nodes: int, origin_spacing: float, span: float) -> _Grid:
        dq = 2.0 / (nodes - 1)
        ratio = span / (origin_spacing / dq)  # sinh(beta) / beta
        if ratio <= 1.0:
            beta = 1e-6  # (almost) uniform
        else:
            beta = brentq(lambda b: np.sinh(b) / b - ratio, 1e-6, 50.0)
        return cls(ref * span / np.sinh(beta), beta, nodes)

    @property
    def q(self) -> np.ndarray:
        return np.linspace(-1.0, 1.0, self.nodes)

    def xi(self, q):
        return self.scale * np.sinh(self.beta * np.asarray(q))

    def to_q(self, xi):
        return np.arcsinh(np.asarray(xi) / self.scale) / self.beta

    def spacing_at(self, xi: float) -> float:
        """Node spacing in xi near ``xi``."""
        q = float(self.to_q(xi))
        return float(self.scale * self.beta * np.cosh(self.beta * q) * 2.0 / (self.nodes - 1))


@lru_cache(maxsize=16)
def _table(a1, b1, g, c11, c22, c23, c33, n_long, n_lat, pressure, nodes, origin_spacing, span):
    """Grids and spline of ``T`` (cached: the table depends only on the patch shape and FASTSIM's grid)."""
    coef = KalkerCoefficients(c11, c22, c23, c33)
    refs = (1.0 / (g * a1 * b1 * c11), 1.0 / (g * a1 * b1 * c22), 1.0 / (g * (a1 * b1) ** 1.5 * c23))
    grids = tuple(_Grid.make(r, nodes, origin_spacing, span) for r in refs)
    axes = [gr.xi(gr.q) for gr in grids]
    half = nodes // 2  # q1 >= 0 half (nodes is odd, so q = 0 is a node)
    mesh = np.meshgrid(axes[0][half:], axes[1], axes[2], indexing="ij")
    pts = np.stack([m.reshape(-1) for m in mesh], axis=1)
    vals_half = _fastsim_rows(pts, a1, b1, g, coef, n_long, n_lat, pressure).reshape(
        nodes - half, nodes, nodes, 3
    )
    vals = np.empty((nodes, nodes, nodes, 3))
    vals[half:] = vals_half
    vals[:half] = -vals_half[1:][::-1, ::-1, ::-1]  # T(-xi) = -T(xi)
    coeffs = vals
    knots = []
    q = grids[0].q
    for ax in range(3):
        spl = make_interp_spline(q, coeffs, k=3, axis=ax)
        coeffs = np.moveaxis(spl.c, 0, ax) if spl.axis != 0 else spl.c
        knots.append(spl.t)
    return grids, NdBSpline(tuple(knots), coeffs, 3)


def _fastsim_rows(pts, a1, b1, g, coef, n_long, n_lat, pressure):
    out = np.empty_like(pts)
    for lo in range(0, pts.shape[0], _CHUNK):
        out[lo : lo + _CHUNK] = fastsim(
            pts[lo : lo + _CHUNK], a1, b1, 1.0, g, coef, 1.0, n_long=n_long, n_lat=n_lat, pressure=pressure
        ).forces
    return out


class FastsimSurface:
    """The creep forces of a FASTSIM model of one contact, from a cubic spline of ``T`` (module docstring).

    Parameters
    ----------
    model : FastsimCreepForce
        The contact's creep-force model (``fastsim-falling`` or ``fastsim-coulomb``).
    semi_axis_long_m, semi_axis_lat_m : float
        Hertz semi-axes a1, b1 of the patch at a normal load of 1 N [m].
    shear_modulus_pa : float
        Shear modulus G [Pa].
    coefficients : KalkerCoefficients
        Kalker's coefficients of the patch (scalars).
    anchor_creepage : array_like, shape (3,)
        Steady creepage ``[gamma1 (-), gamma2 (-), gamma6 (1/m)]`` where value and slope are made
        FASTSIM's (see "Anchoring").
    anchor_load_n : float
        Steady normal load N0 [N].
    anchor_steps : array_like, shape (3,)
        Creepage steps of the one-sided slope to match [-, -, 1/m] (those of the contact law).
    nodes : int
        Nodes per axis (odd, >= 9).
    origin_spacing, span : float
        Node spacing at 0 and extent of the table, in units of the saturation creepage r_i.
    check_states : int
        Random states for the accuracy check (:attr:`report`); 0 skips it.
    seed : int
        Seed of the accuracy check's states.

    Attributes
    ----------
    report : dict
        ``nodes``, ``span``, ``max_error``, ``rms_error`` (of ``F / (mu_b N)`` against FASTSIM, the spin
        moment by ``s``), ``check_states``.
    outside_states : int
        States that lay outside the table and were brought onto its edge (a running count).
    """

    def __init__(
        self,
        model,
        semi_axis_long_m: float,
        semi_axis_lat_m: float,
        shear_modulus_pa: float,
        coefficients: KalkerCoefficients,
        *,
        anchor_creepage,
        anchor_load_n: float,
        anchor_steps,
        nodes: int = DEFAULT_NODES,
        origin_spacing: float = 0.15,
        span: float = 300.0,
        check_states: int = 2000,
        seed: int = 0,
    ):
        if not isinstance(model, FastsimCreepForce):
            raise InputError(f"model = {model!r}: expected a FASTSIM creep-force model (FastsimCreepForce)")
        if isinstance(nodes, bool) or not isinstance(nodes, int | np.integer) or nodes < 9 or nodes % 2 == 0:
            raise InputError(f"nodes = {nodes!r}: expected an odd integer >= 9")
        self.model = model
        self.a1 = require_positive("semi_axis_long_m", semi_axis_long_m)
        self.b1 = require_positive("semi_axis_lat_m", semi_axis_lat_m)
        self.g = require_positive("shear_modulus_pa", shear_modulus_pa)
        self.coef = KalkerCoefficients(
            *(float(np.asarray(getattr(coefficients, k))) for k in ("c11", "c22", "c23", "c33"))
        )
        self.c1 = float(np.sqrt(self.a1 * self.b1))
        require_positive("origin_spacing", origin_spacing)
        if require_positive("span", span) <= 3.0 * origin_spacing:
            raise InputError(f"span = {span!r}: expected > 3 x origin_spacing ({origin_spacing!r})")
        self.grids, self.spline = _table(
            self.a1, self.b1, self.g, self.coef.c11, self.coef.c22, self.coef.c23, self.coef.c33,
            model.n_long, model.n_lat, model.pressure,
            int(nodes), float(origin_spacing), float(span),
        )  # fmt: skip
        self._span = float(span)
        self._lim = np.array([gr.xi(1.0) for gr in self.grids])
        self._q_scale = np.array([gr.scale for gr in self.grids])
        self._q_beta = np.array([gr.beta for gr in self.grids])
        self.outside_states = 0
        self._corr = None
        g0 = require_array("anchor_creepage", anchor_creepage, shape=(3,))
        n0 = require_positive("anchor_load_n", anchor_load_n)
        steps = require_array("anchor_steps", anchor_steps, shape=(3,), positive=True)
        self._anchor(g0, n0, steps)
        self.report = {"nodes": int(nodes), "span": float(span), "check_states": int(check_states)}
        if check_states:
            self.report.update(self._check(g0, n0, int(check_states), int(seed)))

    # --- normalisation -------------------------------------------------------------------------
    def _normalise(self, gamma: np.ndarray, load: np.ndarray):
        s = np.cbrt(load)
        bound = self.model.traction_bound(gamma, self.c1 * s)
        xi = gamma / (bound * s)[:, None]
        xi[:, 2] *= s
        return xi, s, bound

    def _spline_t(self, xi: np.ndarray) -> np.ndarray:
        t = self.spline(np.arcsinh(xi / self._q_scale) / self._q_beta)
        if self._corr is not None:
            xi0, d0, g0, width = self._corr
            d = xi - xi0
            w = np.exp(-0.5 * ((d / width) ** 2).sum(axis=1))
            t = t + w[:, None] * (d0 + d @ g0.T)
        return t

    def _exact_t(self, xi: np.ndarray) -> np.ndarray:
        return _fastsim_rows(xi, self.a1, self.b1, self.g, self.coef, self.model.n_long,
                             self.model.n_lat, self.model.pressure)  # fmt: skip

    def unit_forces(self, xi) -> np.ndarray:
        """``T(xi)`` (k, 3) from the surface; a state outside the table is first brought onto its edge
        along its own direction (counted in :attr:`outside_states`).

        Parameters
        ----------
        xi : array_like, shape (k, 3)
            States in the surface's non-dimensional creepage coordinates.

        Returns
        -------
        numpy.ndarray, shape (k, 3)
            ``T(xi)``.
        """
        xi = np.atleast_2d(np.asarray(xi, float))
        ratio = (np.abs(xi) / self._lim).max(axis=1)
        outside = ratio > 1.0
        if outside.any():
            xi = xi.copy()
            xi[outside] /= ratio[outside, None]
            self.outside_states += int(outside.sum())
        return self._spline_t(xi)

    def mu(self, creepage, load_n) -> np.ndarray:
        """``mu = [F1/N, F2/N, M6/N]`` (k, 3) at creepage rows (k, 3) and loads (k,) > 0 [N], as
        ``model.mu(creepage, patch)`` of the patch at that load.

        Parameters
        ----------
        creepage : array_like, shape (k, 3)
            Creepages ``[gamma1, gamma2, gamma6]`` [-, -, 1/m].
        load_n : array_like, shape (k,)
            Normal loads [N], > 0.

        Returns
        -------
        numpy.ndarray, shape (k, 3)
            ``[F1/N, F2/N, M6/N]`` [-, -, m].
        """
        gamma = np.atleast_2d(np.asarray(creepage, float))
        load = np.asarray(load_n, float)
        if load.shape != gamma.shape[:1]:
            load = np.broadcast_to(load, gamma.shape[:1])
        xi, s, bound = self._normalise(gamma, load)
        t = self.unit_forces(xi)
        mu = t * bound[:, None]
        mu[:, 2] *= s
        if self.model.falling_creepage == "per-direction":
            mu *= self.model.direction_scale(gamma, self.c1 * s)
        return mu

    def exact_mu(self, creepage, load_n) -> np.ndarray:
        """The same through FASTSIM itself (the reference the surface is checked against).

        Parameters
        ----------
        creepage : array_like, shape (k, 3)
            Creepages ``[gamma1, gamma2, gamma6]`` [-, -, 1/m].
        load_n : array_like, shape (k,)
            Normal loads [N], > 0.

        Returns
        -------
        numpy.ndarray, shape (k, 3)
            ``[F1/N, F2/N, M6/N]`` [-, -, m].
        """
        gamma = np.atleast_2d(np.asarray(creepage, float))
        load = np.broadcast_to(np.asarray(load_n, float), gamma.shape[:1])
        patch = patch_at_load(self.a1, self.b1, self.g, self.coef, load)
        return np.atleast_2d(self.model.mu(gamma, patch))

    # --- anchoring and checking ----------------------------------------------------------------
    def _anchor(self, gamma0: np.ndarray, load0: float, steps: np.ndarray) -> None:
        xi0, s0, b0 = self._normalise(gamma0[None, :], np.array([load0]))
        xi0 = xi0[0]
        if np.any(np.abs(xi0) > self._lim):
            raise InputError(
                f"anchor_creepage = {gamma0.tolist()}: the steady state lies outside the table "
                f"(|xi| > span r); expected a larger span"
            )
        h = steps / np.array([b0[0] * s0[0], b0[0] * s0[0], b0[0]])  # the law's steps, in xi
        pts = np.vstack([xi0, xi0 + np.diag(h)])
        exact = self._exact_t(pts)
        spl = self._spline_t(pts)
        d0 = exact[0] - spl[0]
        g0 = ((exact[1:] - exact[0]) - (spl[1:] - spl[0])).T / h  # (3 outputs, 3 inputs)
        width = np.array([gr.spacing_at(x) for gr, x in zip(self.grids, xi0, strict=True)])
        self._corr = (xi0, d0, g0, width)

    def _check(self, gamma0, load0, n, seed) -> dict:
        """Error against FASTSIM over random states: normalised creepages within +-3 x the steady ones
        (at least +-5 saturation creepages), clipped to the table."""
        rng = np.random.default_rng(seed)
        xi0 = self._normalise(gamma0[None, :], np.array([load0]))[0][0]
        half = np.maximum(3.0 * np.abs(xi0), 5.0 * self._lim / self._span)
        xi = np.clip(rng.uniform(-1.0, 1.0, (n, 3)) * half, -self._lim, self._lim)
        err = self._spline_t(xi) - self._exact_t(xi)
        return {"max_error": float(np.abs(err).max()), "rms_error": float(np.sqrt(np.mean(err**2)))}
