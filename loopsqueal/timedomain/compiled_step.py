"""The nonlinear time step compiled with numba: the integrator of :mod:`.integrate` and the contact law
of :mod:`.contact_law` on FASTSIM surfaces, one machine-code loop.

Why it is written here
----------------------
A step of the nonlinear integration does little arithmetic: two 8 x 8 solves, a 400-state product and
the creep forces of two contacts on five stencil rows each. In numpy it is some seventy calls on arrays
of a few entries, each costing microseconds of interpretation, so that a step of the two-contact Sirio
case took ~600 us where its arithmetic takes ~40 (issue 15). No library integrates a piecewise-smooth
contact loop or evaluates several tensor-product splines at scalar points without that overhead; numba
compiles the same operations. The numpy path -- :meth:`.contact_law.NonlinearContactLaw.forces`,
:class:`.surface_stack.SurfaceStack` and the loop of :func:`.integrate.integrate_loop` -- stays the
reference: ``tests/timedomain/test_compiled_step.py`` checks the forces and Jacobians of this module
against it state by state (equal to the bit on the machines seen: the same operations in the same
order, with libm's ``exp``, ``arcsinh`` and ``cbrt`` where numpy may use its own SIMD ones) and
integrations against it step by step (to ~1e-15 of the signals: the small matrix products are BLAS's
here and numpy's own loops in places there).

What it covers
--------------
The loop of :func:`.integrate.integrate_loop` for a :class:`.contact_law.NonlinearContactLaw` whose
every contact is a FASTSIM surface that :class:`.surface_stack.SurfaceStack` evaluates with the
traction bound at once (Huang's or Coulomb's law on the combined creepage, no per-direction scale):
the cases the CLI simulates. Any other law (FASTSIM called directly, another creep-force model, a
frictionless contact, the per-direction reading) runs the numpy loop. The algorithm is the same step
for step: the linearly implicit prediction, the exact forces and residual, Newton corrections with
backtracking, the W-method's Jacobian refresh, the counts of Newton and unconverged steps, and the
states brought onto the table's edge (:attr:`.friction_surface.FastsimSurface.outside_states`).

The spline is evaluated with de Boor's basis recursion (Piegl & Tiller, *The NURBS Book*, 2nd ed.,
algorithms A2.1 and A2.2) on the knots and coefficients of scipy's ``NdBSpline`` of each surface.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from loopsqueal._jit import cached_njit
from loopsqueal.timedomain.contact_law import _FLOOR, _REL, NonlinearContactLaw

__all__ = ["KernelLaw", "kernel_law", "run_steps"]


class KernelLaw(NamedTuple):
    """The arrays of a :class:`~.contact_law.NonlinearContactLaw` the compiled step reads (``n_c``
    contacts; made by :func:`kernel_law`).

    Parameters
    ----------
    gamma0 : numpy.ndarray, shape (n_c, 3)
        Steady creepages [-, -, 1/m].
    v0 : float
        Rolling speed [m/s].
    n0, delta0, kh : numpy.ndarray, shape (n_c,)
        Steady loads [N], static approaches [m] and Hertz stiffnesses at N0 [N/m].
    f0 : numpy.ndarray, shape (n_c, 3)
        Steady creep forces [N, N, N m].
    floor : numpy.ndarray, shape (3,)
        Floors of the Jacobian's creepage steps [-, -, 1/m].
    rel : float
        Relative creepage and load step of the Jacobian [-].
    c1 : numpy.ndarray, shape (n_c,)
        ``sqrt(a1 b1)`` of the 1 N patch [m].
    lim, q_scale, q_beta : numpy.ndarray, shape (n_c, 3)
        The table's edge in ``xi`` and its node map ``xi = scale sinh(beta q)`` [-].
    xi0, d0, width : numpy.ndarray, shape (n_c, 3)
        Anchoring: the steady state, the value difference and the window's width [-].
    g0 : numpy.ndarray, shape (n_c, 3, 3)
        Anchoring: the slope difference [-].
    t0, t1, t2 : numpy.ndarray
        The spline's knots on the three axes [-].
    coef : numpy.ndarray, shape (n_c, n1, n2, n3, 3)
        The spline's coefficients, contact by contact [-].
    mu0, lam, kap, falls : numpy.ndarray, shape (n_c,)
        Friction law: ``mu0`` [-], falling ratio ``lambda`` [-], saturation ``kappa`` [-], and 1.0
        where the law falls (Huang), 0.0 where it does not (Coulomb).
    """

    gamma0: np.ndarray
    v0: float
    n0: np.ndarray
    delta0: np.ndarray
    kh: np.ndarray
    f0: np.ndarray
    floor: np.ndarray
    rel: float
    c1: np.ndarray
    lim: np.ndarray
    q_scale: np.ndarray
    q_beta: np.ndarray
    xi0: np.ndarray
    d0: np.ndarray
    g0: np.ndarray
    width: np.ndarray
    t0: np.ndarray
    t1: np.ndarray
    t2: np.ndarray
    coef: np.ndarray
    mu0: np.ndarray
    lam: np.ndarray
    kap: np.ndarray
    falls: np.ndarray


def kernel_law(law) -> KernelLaw | None:
    """The compiled step's view of ``law``, or None when the step does not cover it (module docstring).

    Parameters
    ----------
    law : object
        A contact law of the time domain.

    Returns
    -------
    KernelLaw or None
        The law's arrays, contiguous and of the kernel's types.
    """
    if not isinstance(law, NonlinearContactLaw):
        return None
    stack = law._surface_stack()
    if stack is None or not stack._bound_at_once or any(stack._per_direction):
        return None
    sfs = stack.surfaces
    spl = sfs[0].spline
    if np.asarray(spl.k).tolist() != [3, 3, 3]:
        return None

    def arr(a, shape=None):
        out = np.ascontiguousarray(np.asarray(a, dtype=float))
        return out if shape is None else out.reshape(shape)

    n_c = len(sfs)
    per_contact = {  # the stack's (n_c, 1, ...) arrays as (n_c, ...)
        name: arr(getattr(stack, "_" + name), (n_c, -1) if name != "c1" else (n_c,))
        for name in ("c1", "lim", "q_scale", "q_beta", "xi0", "d0", "width")
    }
    per_contact.update(
        (name, arr(getattr(stack, "_" + name), (n_c,))) for name in ("mu0", "lam", "kap", "falls")
    )
    return KernelLaw(
        gamma0=arr(law.gamma0),
        v0=float(law.v0),
        n0=arr(law.n0),
        delta0=arr(law.delta0),
        kh=arr(law.kh),
        f0=arr(law.f0),
        floor=arr(_FLOOR),
        rel=float(_REL),
        g0=arr([sf._corr[2] for sf in sfs]),
        t0=arr(spl.t[0]),
        t1=arr(spl.t[1]),
        t2=arr(spl.t[2]),
        coef=arr(np.stack([sf.spline.c for sf in sfs])),
        **per_contact,
    )


@cached_njit
def _basis(t, n, x, out):
    """Cubic B-spline basis at ``x``: the knot span ``i`` (A2.1, clamped to the table) and the four
    non-zero functions ``B_{i-3..i}`` in ``out`` (A2.2)."""
    lo, hi = 3, n - 1
    if x >= t[hi]:
        i = hi
    else:
        while hi - lo > 1:  # t[lo] <= x < t[hi] or x below the table (then the first span)
            mid = (lo + hi) // 2
            if x < t[mid]:
                hi = mid
            else:
                lo = mid
        i = lo
    left = np.empty(4)
    right = np.empty(4)
    out[0] = 1.0
    for j in range(1, 4):
        left[j] = x - t[i + 1 - j]
        right[j] = t[i + j] - x
        saved = 0.0
        for r in range(j):
            temp = out[r] / (right[r + 1] + left[j - r])
            out[r] = saved + right[r + 1] * temp
            saved = left[j - r] * temp
        out[j] = saved
    return i


@cached_njit
def _row_mu(p, c, g, load, mu):
    """``mu`` (3,) of contact ``c`` at creepage ``g`` (3,) and load > 0 (SurfaceStack.mu, one row);
    returns 1 when the state was brought onto the table's edge."""
    s = np.cbrt(load)
    cs = p.c1[c] * s
    bound = p.mu0[c]
    if p.falls[c] != 0.0:
        g_c = np.sqrt(g[0] ** 2 + g[1] ** 2 + (cs * g[2]) ** 2)
        expo = np.exp(-p.kap[c] / g_c) if g_c > 0.0 else 0.0
        bound = p.mu0[c] * (1.0 - p.lam[c] * expo)
    xi = np.empty(3)
    for j in range(3):
        xi[j] = g[j] / (bound * s)
    xi[2] *= s
    ratio = 0.0
    for j in range(3):
        ratio = max(ratio, abs(xi[j]) / p.lim[c, j])
    outside = 0
    if ratio > 1.0:
        outside = 1
        for j in range(3):
            xi[j] /= ratio
    b0, b1, b2 = np.empty(4), np.empty(4), np.empty(4)
    i0 = _basis(p.t0, p.coef.shape[1], np.arcsinh(xi[0] / p.q_scale[c, 0]) / p.q_beta[c, 0], b0)
    i1 = _basis(p.t1, p.coef.shape[2], np.arcsinh(xi[1] / p.q_scale[c, 1]) / p.q_beta[c, 1], b1)
    i2 = _basis(p.t2, p.coef.shape[3], np.arcsinh(xi[2] / p.q_scale[c, 2]) / p.q_beta[c, 2], b2)
    t = np.zeros(3)
    for a in range(4):
        for b in range(4):
            wab = b0[a] * b1[b]
            for e in range(4):
                w = wab * b2[e]
                for o in range(3):
                    t[o] += w * p.coef[c, i0 - 3 + a, i1 - 3 + b, i2 - 3 + e, o]
    d = xi - p.xi0[c]
    wsum = 0.0
    for j in range(3):
        wsum += (d[j] / p.width[c, j]) ** 2
    win = np.exp(-0.5 * wsum)
    for o in range(3):
        lin = 0.0
        for j in range(3):
            lin += d[j] * p.g0[c, o, j]
        mu[o] = (t[o] + win * (p.d0[c, o] + lin)) * bound
    mu[2] *= s
    return outside


@cached_njit
def _forces(p, y, with_jacobian, u, jac, outside):
    """The law's forces ``u`` (n_c, 4) at outputs ``y`` (n_c, 4) and, when asked, the Jacobian
    ``jac`` (n_c, 4, 4) (NonlinearContactLaw.forces); counts table-edge states into ``outside``."""
    n_c = p.n0.shape[0]
    gam = np.empty(3)
    row = np.empty(3)
    mu = np.empty(3)
    ft = np.empty((5, 3))
    h = np.empty(3)
    for c in range(n_c):
        for j in range(3):
            gam[j] = p.gamma0[c, j] + y[c, j] / p.v0
        load = p.n0[c] * max(1.0 + y[c, 3] / p.delta0[c], 0.0) ** 1.5
        u[c, 3] = load - p.n0[c]
        contact = load > 0.0
        if not with_jacobian:
            if contact:
                outside[c] += _row_mu(p, c, gam, load, mu)
                for j in range(3):
                    u[c, j] = load * mu[j] - p.f0[c, j]
            else:
                for j in range(3):
                    u[c, j] = 0.0 - p.f0[c, j]
            continue
        for j in range(3):
            h[j] = max(p.rel * abs(gam[j]), p.floor[j])
        h_load = p.rel * max(load, 1e-3 * p.n0[c])
        if contact:
            for k in range(5):  # the stencil: the state, one creepage stepped each, the load stepped
                for j in range(3):
                    row[j] = gam[j] + h[j] if k == j + 1 else gam[j] + 0.0
                load_k = load + h_load if k == 4 else load
                outside[c] += _row_mu(p, c, row, load_k, mu)
                for j in range(3):
                    ft[k, j] = load_k * mu[j]
        else:
            ft[:, :] = 0.0
        for i in range(3):
            u[c, i] = ft[0, i] - p.f0[c, i]
        dn = p.kh[c] * np.cbrt(load / p.n0[c]) if contact else 0.0
        for i in range(4):
            for j in range(4):
                jac[c, i, j] = 0.0
        if contact:
            for i in range(3):
                for j in range(3):
                    jac[c, i, j] = (ft[1 + j, i] - ft[0, i]) / (h[j] * p.v0)
                jac[c, i, 3] = (ft[4, i] - ft[0, i]) / h_load * dn
        jac[c, 3, 3] = dn


@cached_njit
def _remainder(p, j0, y, with_jacobian, jr, r, u, outside):
    """``r = u(y) - J0 y`` and, when asked, ``jr = blockdiag(du/dy) - J0`` (integrate_loop's
    ``remainder``); ``u`` (4 n_c,) receives the forces."""
    n_c = p.n0.shape[0]
    uc = np.empty((n_c, 4))
    jac = np.empty((n_c, 4, 4))
    _forces(p, y.reshape(n_c, 4), with_jacobian, uc, jac, outside)
    u[:] = uc.reshape(-1)
    r[:] = u - j0 @ y
    if with_jacobian:
        jr[:, :] = -j0
        for c in range(n_c):
            for i in range(4):
                for j in range(4):
                    jr[4 * c + i, 4 * c + j] += jac[c, i, j]


@cached_njit
def _exceeds(res, tol):
    for i in range(res.size):
        if abs(res[i]) > tol[i]:
            return True
    return False


@cached_njit
def _size(res, tol):
    out = 0.0
    for i in range(res.size):
        out = max(out, abs(res[i]) / tol[i])
    return out


@cached_njit
def _finite(a, b):
    return np.isfinite(a).all() and np.isfinite(b).all()


@cached_njit
def run_steps(p, mats, dt, state, first, last, record_every, jacobian_every, max_newton, records, counts):
    """Steps ``first..last`` of :func:`~.integrate.integrate_loop`'s nonlinear loop.

    Parameters
    ----------
    p : KernelLaw
        The contact law.
    mats : tuple
        ``(phi, gamma0, gamma1, c_phi, c_g0, g1, j0, tol)``: the discrete loop's matrices, the
        tolerances.
    dt : float
        Step [s].
    state : tuple
        ``(x, y, r, jr, u)``, updated in place.
    first, last : int
        The steps to take.
    record_every, jacobian_every, max_newton : int
        As :func:`~.integrate.integrate_loop`.
    records : tuple
        ``(t, y, u, x)`` arrays, written at every ``record_every``-th step from row ``counts[0]``.
    counts : numpy.ndarray of int64
        ``[next record row, Newton steps, unconverged steps, diverged, outside states of each
        contact...]``, updated in place; diverged is set to 1 at the first non-finite system to
        solve or recorded state (LAPACK is not given one) and the run stops there.

    Returns
    -------
    int
        The last step taken.
    """
    phi, gamma0, gamma1, c_phi, c_g0, g1, j0, tol = mats
    x, y, r, jr, u = state
    t_rec, y_rec, u_rec, x_rec = records
    m = y.size
    eye = np.eye(m)
    outside = counts[4:]
    r_z, jr_z, u_z = np.empty(m), np.empty((m, m)), np.empty(m)
    r_t, jr_t, u_t = np.empty(m), np.empty((m, m)), np.empty(m)
    for step in range(first, last + 1):
        rhs = c_phi @ x + c_g0 @ r
        a, b = eye - g1 @ jr, rhs + g1 @ (r - jr @ y)
        if not _finite(a, b):
            counts[3] = 1
            return step
        z = np.linalg.solve(a, b)
        refresh = step % jacobian_every == 0
        if not refresh:
            jr_z[:, :] = jr
        _remainder(p, j0, z, refresh, jr_z, r_z, u_z, outside)
        res = z - rhs - g1 @ r_z
        if _exceeds(res, tol):
            counts[1] += 1
            converged = False
            for _ in range(max_newton):
                a = eye - g1 @ jr_z
                if not _finite(a, res):
                    counts[3] = 1
                    return step
                dz = np.linalg.solve(a, res)
                size = _size(res, tol)
                for _half in range(6):  # backtracking: across a kink a full step can overshoot
                    trial = z - dz
                    _remainder(p, j0, trial, True, jr_t, r_t, u_t, outside)
                    res_t = trial - rhs - g1 @ r_t
                    if _size(res_t, tol) < size:
                        break
                    dz = 0.5 * dz
                z = trial
                res = res_t
                r_z[:] = r_t
                jr_z[:, :] = jr_t
                u_z[:] = u_t
                if not _exceeds(res, tol):
                    converged = True
                    break
            if not converged:
                counts[2] += 1
        x[:] = phi @ x + gamma0 @ r + gamma1 @ r_z
        y[:] = z
        r[:] = r_z
        jr[:, :] = jr_z
        u[:] = u_z
        if step % record_every == 0:
            if not np.isfinite(x).all():
                counts[3] = 1
                return step
            k = counts[0]
            y_rec[k] = y
            u_rec[k] = u
            x_rec[k] = x
            t_rec[k] = step * dt
            counts[0] = k + 1
    return last
