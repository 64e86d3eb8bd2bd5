"""The FASTSIM surfaces of every contact evaluated in one pass: the creep forces of a time step.

Every step of the nonlinear integration evaluates each contact's creep forces on the five rows of its
Jacobian stencil (:meth:`~.contact_law.NonlinearContactLaw.forces`), once or twice per step, some
10^5 steps for 0.5 s of squeal. Contact by contact, :meth:`~.friction_surface.FastsimSurface.mu` makes
some thirty numpy calls on arrays of 5 x 3 entries, which cost far more than their arithmetic: they
were half of a step of the two-contact Sirio case (issue 15). The surfaces of a case share their
spline's knots -- the nodes are uniform in ``q`` on every axis whatever the patch
(:mod:`.friction_surface`) -- so :class:`SurfaceStack` evaluates every contact with one spline call
(the contacts' coefficients side by side along the outputs) and does every other step of
:meth:`~.friction_surface.FastsimSurface.mu` on arrays holding all the contacts. Each entry goes
through the same operations in the same order as there, so the forces are the same to the bit
(``tests/timedomain/test_surface_stack.py``). So does the traction bound when every contact reads a
Huang or Coulomb law on the combined creepage (``mu0 tau(gamma_c)``, the formula of
:func:`~loopsqueal.contact.friction.falling_factor`); any other law, and the per-direction scale, are
asked of each contact's model.

No library evaluates several tensor-product splines of one knot set at once; scipy's ``NdBSpline``
does, given the coefficients stacked along its trailing (output) axis, which is what is used here.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import NdBSpline

from loopsqueal.contact.friction import CoulombFriction, FallingFriction, combined_creepage, falling_factor
from loopsqueal.validation import InputError

__all__ = ["SurfaceStack"]


class SurfaceStack:
    """The surfaces of ``n_c`` contacts as one evaluation (module docstring).

    Parameters
    ----------
    surfaces : sequence of FastsimSurface
        One per contact, anchored, with splines on the same knots (:meth:`compatible`).
    """

    def __init__(self, surfaces):
        self.surfaces = tuple(surfaces)
        if not self.compatible(self.surfaces):
            raise InputError("surfaces: expected anchored FASTSIM surfaces whose splines share their knots")
        sfs = self.surfaces
        self._c1 = np.array([sf.c1 for sf in sfs])[:, None]  # (n_c, 1)
        self._lim = np.array([sf._lim for sf in sfs])[:, None, :]  # (n_c, 1, 3)
        self._q_scale = np.array([sf._q_scale for sf in sfs])[:, None, :]
        self._q_beta = np.array([sf._q_beta for sf in sfs])[:, None, :]
        xi0, d0, g0, width = zip(*(sf._corr for sf in sfs), strict=True)
        self._xi0 = np.array(xi0)[:, None, :]
        self._d0 = np.array(d0)[:, None, :]
        self._g0_t = [np.asarray(g).T for g in g0]
        self._width = np.array(width)[:, None, :]
        first = sfs[0].spline
        coef = np.concatenate([sf.spline.c for sf in sfs], axis=-1)  # (n1, n2, n3, 3 n_c)
        self._spline = NdBSpline(first.t, coef, first.k)
        self._per_direction = [sf.model.falling_creepage == "per-direction" for sf in sfs]
        # the traction bound of every contact at once when each reads its falling law on the combined
        # creepage and the law is Huang's or Coulomb's (``mu0 tau(gamma_c)``, tau from
        # contact.friction.falling_factor); other laws are asked contact by contact
        laws = [sf.model.law for sf in sfs]
        self._bound_at_once = all(
            sf.model.falling_creepage == "combined" and type(law) in (FallingFriction, CoulombFriction)
            for sf, law in zip(sfs, laws, strict=True)
        )
        self._mu0 = np.array([float(law.mu0) for law in laws])[:, None]
        self._lam = np.array([float(law.falling_ratio) for law in laws])[:, None]
        self._kap = np.array([float(law.saturation) for law in laws])[:, None]
        self._falls = np.array([bool(law.falls) for law in laws])[:, None]
        self._rows = np.arange(len(sfs))

    @staticmethod
    def compatible(surfaces) -> bool:
        """Whether the surfaces can be stacked: at least one, all anchored, splines of one knot set.

        Parameters
        ----------
        surfaces : sequence of FastsimSurface or None

        Returns
        -------
        bool
        """
        sfs = tuple(surfaces)
        if not sfs or any(sf is None or sf._corr is None for sf in sfs):
            return False
        t0, k0 = sfs[0].spline.t, np.asarray(sfs[0].spline.k)
        return all(
            np.array_equal(np.asarray(sf.spline.k), k0)
            and len(sf.spline.t) == len(t0)
            and all(np.array_equal(a, b) for a, b in zip(sf.spline.t, t0, strict=True))
            for sf in sfs
        )

    def mu(self, creepage, load_n) -> np.ndarray:
        """``mu = [F1/N, F2/N, M6/N]`` of every contact, as each surface's ``mu`` gives it.

        Parameters
        ----------
        creepage : numpy.ndarray, shape (n_c, k, 3)
            Creepage rows ``[gamma1, gamma2, gamma6]`` of each contact [-, -, 1/m].
        load_n : numpy.ndarray, shape (n_c, k)
            Normal loads [N], > 0.

        Returns
        -------
        numpy.ndarray, shape (n_c, k, 3)
            ``[F1/N, F2/N, M6/N]`` [-, -, m]; contact ``c``'s rows are its surface's
            ``mu(creepage[c], load_n[c])``, to the bit.
        """
        gamma = np.asarray(creepage, float)
        load = np.asarray(load_n, float)
        n_c, k = load.shape
        if gamma.shape != (n_c, k, 3) or n_c != len(self.surfaces):
            raise InputError(
                f"creepage has shape {gamma.shape}: expected ({len(self.surfaces)}, {k}, 3), one block "
                "of rows per contact"
            )
        s = np.cbrt(load)
        cs = self._c1 * s
        if self._bound_at_once:  # FastsimCreepForce.traction_bound of every contact, entry by entry
            g_c = np.abs(combined_creepage(gamma, cs))
            tau = np.where(self._falls, falling_factor(g_c, self._lam, self._kap), 1.0)
            bound = self._mu0 * tau
        else:
            bound = np.empty_like(load)
            for c, sf in enumerate(self.surfaces):
                bound[c] = sf.model.traction_bound(gamma[c], cs[c])
        xi = gamma / (bound * s)[..., None]
        xi[..., 2] *= s
        ratio = (np.abs(xi) / self._lim).max(axis=-1)
        outside = ratio > 1.0
        if outside.any():  # onto the table's edge along its own direction (FastsimSurface.unit_forces)
            xi = xi.copy()
            xi[outside] /= ratio[outside, None]
            for c, sf in enumerate(self.surfaces):
                sf.outside_states += int(outside[c].sum())
        q = np.arcsinh(xi / self._q_scale) / self._q_beta
        every = self._spline(q.reshape(n_c * k, 3)).reshape(n_c, k, n_c, 3)
        t = every[self._rows, :, self._rows]  # each contact's rows on its own surface
        d = xi - self._xi0
        w = np.exp(-0.5 * ((d / self._width) ** 2).sum(axis=-1))
        lin = np.empty_like(d)
        for c in range(n_c):
            np.matmul(d[c], self._g0_t[c], out=lin[c])
        t = t + w[..., None] * (self._d0 + lin)
        mu = t * bound[..., None]
        mu[..., 2] *= s
        for c, sf in enumerate(self.surfaces):
            if self._per_direction[c]:
                mu[c] *= sf.model.direction_scale(gamma[c], cs[c])
        return mu
