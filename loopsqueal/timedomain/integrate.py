"""Step-by-step integration of the squeal loop (thesis 6.5 / 7.2): exact linear blocks, implicit forces.

Scheme
------
The contact law is split into its linearisation at the steady state and a remainder,
``u = J0 y + r(y)``. The linear part is closed exactly with the plant (:mod:`.plant`)::

    M = (I - J0 D)^-1,  A_cl = A + B M J0 C,  B_cl = B M,  C_cl = C + D M J0 C,  D_cl = D M,

and discretised exactly with ``scipy.linalg.expm`` (the first-order-hold formulas of Franklin, Powell
& Workman, *Digital Control of Dynamic Systems*, 3rd ed., sec. 6.3.2; the same as python-control's
``c2d(..., "foh")``): ``x+ = Phi x + Gamma0 r + Gamma1 r+``. So a linear law (a prescribed
linearisation) is integrated *exactly* -- the simulation reproduces the closed-loop poles to rounding
error whatever the step -- and in the nonlinear regime only the remainder is stepped.

The end-of-step output solves the implicit equation ``y+ = C_cl (Phi x + Gamma0 r) + G1 r(y+)``
(``G1 = C_cl Gamma1 + D_cl``). It is first predicted with the remainder linearised about the start,
``r(y+) ~ r + (J(y) - J0)(y+ - y)`` (a linearly implicit, Rosenbrock-type solve of 4 n_c unknowns,
which keeps the very stiff adhesion branch of the creep law stable: during stick ``dF/dv^s`` is of
the order of the creep coefficients, ``G c^2 C_ij / V0``). The exact forces at the prediction --
which the next step needs anyway -- then give the residual of the implicit equation; where the
linearisation missed (a stick-slip transition, a contact opening or closing: the kinks of the force
law) Newton iterations with the fresh Jacobian and a backtracking line search bring it within
tolerance. The state is advanced with
the exact end forces, so state and forces stay consistent (a prediction-only update lets single
steps overshoot into spikes of the sliding velocity). An optional shift ``alpha`` of the hold towards
the end of the step (``Gamma0 - alpha Gamma``, ``Gamma1 + alpha Gamma``) adds numerical damping on a
stiff branch; it acts on the remainder only but is not energy-consistent, so the default is 0.

The step is tied to the highest frequency kept, ``dt = 1 / (points_per_period * f_max)``.

The nonlinear loop runs compiled where :mod:`.compiled_step` covers the law (FASTSIM surfaces at every
contact, the CLI's cases): the same algorithm, step for step, in machine code. The numpy loop below is
its reference and runs every other law.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from loopsqueal.validation import InputError, require_in_range, require_positive

__all__ = ["DiscreteLoop", "discretise_loop", "integrate_loop", "RawHistory"]


def _block_diag(blocks: np.ndarray) -> np.ndarray:
    n_c = blocks.shape[0]
    out = np.zeros((n_c, 4, n_c, 4))
    idx = np.arange(n_c)
    out[idx, :, idx, :] = blocks  # block c on the diagonal, one assignment for all
    return out.reshape(4 * n_c, 4 * n_c)


def _progress_bar(n_steps: int, dt_s: float, enabled):
    import sys

    from tqdm import tqdm

    show = sys.stderr.isatty() if enabled is None else bool(enabled)
    return tqdm(
        total=n_steps, unit="step", desc=f"simulating {n_steps * dt_s:.3g} s", disable=not show, leave=False
    )


@dataclass(frozen=True)
class DiscreteLoop:
    """Exact discretisation of the plant closed on ``J0`` (see module docstring).

    Attributes
    ----------
    dt_s : float
        Step [s].
    phi, gamma0, gamma1 : numpy.ndarray
        ``x+ = Phi x + Gamma0 r + Gamma1 r+`` (first-order hold on the remainder ``r``).
    c_cl, d_cl : numpy.ndarray
        Output matrices of the plant closed on ``J0``.
    j0 : numpy.ndarray
        The linear law ``J0`` (block diagonal over the contacts).
    a_cl, b_cl : numpy.ndarray
        State and input matrices of the closed plant (continuous time).
    """

    dt_s: float
    phi: np.ndarray
    gamma0: np.ndarray
    gamma1: np.ndarray
    c_cl: np.ndarray
    d_cl: np.ndarray
    j0: np.ndarray
    a_cl: np.ndarray
    b_cl: np.ndarray


def discretise_loop(plant, j0_blocks: np.ndarray, dt_s: float, *, hold_shift: float = 0.0) -> DiscreteLoop:
    """Close ``plant`` on the linear law ``J0`` (blocks (n_c, 4, 4)); discretise with step ``dt_s`` [s].

    Parameters
    ----------
    plant : LoopPlant
        The linear plant (:func:`~loopsqueal.timedomain.plant.build_plant`).
    j0_blocks : numpy.ndarray, shape (n_c, 4, 4)
        The linear law ``J0`` the plant is closed on.
    dt_s : float
        Step [s].
    hold_shift : float
        Shift of the first-order hold towards the step end [-].

    Returns
    -------
    DiscreteLoop
        The discretised loop.
    """
    dt = require_positive("dt_s", dt_s)
    alpha = require_in_range("hold_shift", hold_shift, 0.0, 0.5)
    j0 = _block_diag(np.asarray(j0_blocks, float))
    m = j0.shape[0]
    mm = np.linalg.inv(np.eye(m) - j0 @ plant.d)
    a_cl = plant.a + plant.b @ mm @ j0 @ plant.c
    b_cl = plant.b @ mm
    c_cl = plant.c + plant.d @ mm @ j0 @ plant.c
    d_cl = plant.d @ mm
    nx = a_cl.shape[0]
    big = np.zeros((nx + 2 * m, nx + 2 * m))
    big[:nx, :nx] = a_cl * dt
    big[:nx, nx : nx + m] = b_cl * dt
    big[nx : nx + m, nx + m :] = np.eye(m)
    e = scipy.linalg.expm(big)
    phi = e[:nx, :nx]
    g_a = e[:nx, nx : nx + m]  # zero-order-hold Gamma
    g_b = e[:nx, nx + m :]
    gamma0 = g_a - g_b - alpha * g_a
    gamma1 = g_b + alpha * g_a
    return DiscreteLoop(dt, phi, gamma0, gamma1, c_cl, d_cl, j0, a_cl, b_cl)


@dataclass(frozen=True)
class RawHistory:
    """Recorded signals of one integration (every ``record_every`` steps).

    Attributes
    ----------
    time_s : (n_rec,)
    outputs : (n_rec, n_c, 4) -- ``[v^s_1, v^s_2, v^s_6, delta]`` [m/s, m/s, rad/s, m]
    forces : (n_rec, n_c, 4) -- dynamic ``[f_1, f_2, f_6, f_3]`` on the rail [N, N, N m, N]
    normal_load_n : (n_rec, n_c) -- total normal loads [N]
    states : (n_rec, n_x) -- full states (wheel ``q, p``, rail, ``delta``)
    newton : dict -- ``steps``, ``newton_steps`` (steps that needed Newton corrections) and
        ``unconverged_steps`` (those still above the tolerance after ``max_newton`` iterations)
    """

    time_s: np.ndarray
    outputs: np.ndarray
    forces: np.ndarray
    normal_load_n: np.ndarray
    states: np.ndarray
    newton: dict | None = None


def integrate_loop(
    disc: DiscreteLoop,
    law,
    x0,
    n_steps: int,
    *,
    record_every: int = 1,
    jacobian_every: int = 1,
    newton_tol: float = 1e-7,
    max_newton: int = 8,
    progress=None,
    compiled: bool | None = None,
) -> RawHistory:
    """Integrate ``n_steps`` steps from state ``x0`` with the contact ``law`` (see module docstring).

    ``jacobian_every`` > 1 refreshes the law's Jacobian only every so many steps (a W-method: the
    linearly implicit update stays consistent with an approximate Jacobian; only the forces are
    exact at every step). ``newton_tol`` is the tolerance on the implicit end-of-step equation,
    relative to the law's :meth:`output_scale` (the rolling speed, the static approach); a step whose
    linearly implicit prediction misses it is corrected by up to ``max_newton`` Newton iterations.
    The steps that needed them, and those that did not converge, are counted in
    :attr:`RawHistory.newton`. ``progress`` shows a tqdm bar of simulated time (None: when standard
    error is a terminal). ``compiled`` runs the nonlinear loop compiled (:mod:`.compiled_step`, the
    same algorithm in machine code): None where that module covers the law, False never (the numpy
    loop, its reference), True or an error.

    Raises
    ------
    InputError
        If the state becomes non-finite (the step is too large for the law's stiffness).

    Parameters
    ----------
    disc : DiscreteLoop
        From :func:`discretise_loop`.
    law : LinearContactLaw or NonlinearContactLaw
        The contact law.
    x0 : array_like
        Initial state.
    n_steps : int
        Number of steps.
    record_every : int
        Record every so many steps.
    jacobian_every, newton_tol, max_newton, progress, compiled
        See above.

    Returns
    -------
    RawHistory
        The recorded states, outputs and forces.
    """
    if not isinstance(n_steps, int | np.integer) or n_steps < 1:
        raise InputError(f"n_steps = {n_steps!r}: expected an integer >= 1")
    if not isinstance(record_every, int | np.integer) or record_every < 1:
        raise InputError(f"record_every = {record_every!r}: expected an integer >= 1")
    if not isinstance(jacobian_every, int | np.integer) or jacobian_every < 1:
        raise InputError(f"jacobian_every = {jacobian_every!r}: expected an integer >= 1")
    if not isinstance(max_newton, int | np.integer) or max_newton < 0:
        raise InputError(f"max_newton = {max_newton!r}: expected an integer >= 0")
    require_positive("newton_tol", newton_tol)
    kernel = None
    if compiled is None or compiled:
        from loopsqueal.timedomain.compiled_step import kernel_law

        kernel = kernel_law(law)
        if compiled and kernel is None:
            raise InputError(
                f"compiled = True: the compiled step does not cover this law ({type(law).__name__}); "
                "expected FASTSIM surfaces at every contact with a combined-creepage Huang or Coulomb law"
            )
    n_c = law.n_contacts
    m = 4 * n_c
    x = np.array(x0, dtype=float)
    c_phi = disc.c_cl @ disc.phi
    c_g0 = disc.c_cl @ disc.gamma0
    g1 = disc.c_cl @ disc.gamma1 + disc.d_cl
    eye = np.eye(m)
    linear = bool(getattr(law, "is_linear", False))
    tol = newton_tol * (np.ones(m) if linear else np.asarray(law.output_scale(), float).reshape(m))

    def remainder(y, jr_old=None):
        if jr_old is None:
            u, jac = law.forces(y.reshape(n_c, 4), with_jacobian=True)
            jr_new = _block_diag(jac) - disc.j0
        else:
            u, jr_new = law.forces(y.reshape(n_c, 4)), jr_old
        u = u.reshape(-1)
        return u - disc.j0 @ y, jr_new, u

    y = disc.c_cl @ x
    r = np.zeros(m)
    jr = np.zeros((m, m))
    u = disc.j0 @ y
    if not linear:
        for _ in range(3):  # consistent start through the rail's feed-through
            r, jr, u = remainder(y)
            y = disc.c_cl @ x + disc.d_cl @ r
    n_rec = n_steps // record_every + 1
    t_rec = np.empty(n_rec)
    y_rec = np.empty((n_rec, m))
    u_rec = np.empty((n_rec, m))
    x_rec = np.empty((n_rec, x.size))
    newton_steps = unconverged = 0

    def record(k):
        t_rec[k] = step * disc.dt_s
        y_rec[k], u_rec[k], x_rec[k] = y, u, x

    step = 0
    record(0)
    k_rec = 1
    bar = _progress_bar(n_steps, disc.dt_s, progress)
    every = max(n_steps // 200, 1)
    if kernel is not None:
        newton_steps, unconverged, k_rec = _run_compiled(
            kernel, law, disc, (c_phi, c_g0, g1, tol), (x, y, r, jr, u), (t_rec, y_rec, u_rec, x_rec),
            n_steps, every, bar, record_every, jacobian_every, max_newton,
        )  # fmt: skip
    else:
        for step in range(1, n_steps + 1):
            if step % every == 0:
                bar.update(every)
            if linear:
                x = disc.phi @ x
                y = disc.c_cl @ x
                u = disc.j0 @ y
            else:
                # implicit end-of-step equation z = rhs + g1 r(z): one linearly implicit (Rosenbrock) solve
                # with the Jacobian at the start, then the exact forces at z -- which the next step needs
                # anyway -- and Newton corrections only if the linearisation missed (stick-slip
                # transitions, contact opening or closing)
                rhs = c_phi @ x + c_g0 @ r
                z = np.linalg.solve(eye - g1 @ jr, rhs + g1 @ (r - jr @ y))
                refresh = step % jacobian_every == 0
                r_z, jr_z, u_z = remainder(z, None if refresh else jr)
                res = z - rhs - g1 @ r_z
                if (np.abs(res) > tol).any():
                    newton_steps += 1
                    for _ in range(max_newton):
                        dz = np.linalg.solve(eye - g1 @ jr_z, res)
                        size = (np.abs(res) / tol).max()
                        for _half in range(6):  # backtracking: across a kink a full step can overshoot
                            trial = z - dz
                            r_t, jr_t, u_t = remainder(trial)
                            res_t = trial - rhs - g1 @ r_t
                            if (np.abs(res_t) / tol).max() < size:
                                break
                            dz = 0.5 * dz
                        z, r_z, jr_z, u_z, res = trial, r_t, jr_t, u_t, res_t
                        if not (np.abs(res) > tol).any():
                            break
                    else:
                        unconverged += 1
                x = disc.phi @ x + disc.gamma0 @ r + disc.gamma1 @ r_z
                y, r, jr, u = z, r_z, jr_z, u_z
            if step % record_every == 0:
                if not np.isfinite(x).all():
                    raise InputError(f"integration diverged at t = {step * disc.dt_s:.6g} s: reduce dt_s")
                record(k_rec)
                k_rec += 1
    bar.close()
    return _history(law, t_rec, y_rec, u_rec, x_rec, k_rec, n_steps, newton_steps, unconverged)


def _run_compiled(
    kernel, law, disc, products, start, records, n_steps, every, bar, record_every, jacobian_every, max_newton
):
    """The nonlinear loop in :func:`.compiled_step.run_steps`, ``every`` steps a call (the progress
    bar's updates), from the products ``(c_phi, c_g0, g1, tol)`` and the start ``(x, y, r, jr, u)``;
    returns the Newton and unconverged counts and the number of records."""
    from loopsqueal._jit import call_compiled
    from loopsqueal.timedomain.compiled_step import run_steps

    contiguous = np.ascontiguousarray
    c_phi, c_g0, g1, tol = products
    mats = tuple(contiguous(a) for a in (disc.phi, disc.gamma0, disc.gamma1, c_phi, c_g0, g1, disc.j0, tol))
    state = tuple(contiguous(a) for a in start)  # the kernel updates them in place
    counts = np.zeros(4 + law.n_contacts, dtype=np.int64)
    counts[0] = 1  # row 0 holds the initial state
    for first in range(1, n_steps + 1, every):
        last = min(first + every - 1, n_steps)
        step = call_compiled(run_steps, kernel, mats, disc.dt_s, state, first, last, record_every,
                             jacobian_every, max_newton, records, counts)  # fmt: skip
        if counts[3]:
            raise InputError(f"integration diverged at t = {step * disc.dt_s:.6g} s: reduce dt_s")
        bar.update(last - first + 1)
    stack = law._surface_stack()
    for sf, n_out in zip(stack.surfaces, counts[4:], strict=True):
        sf.outside_states += int(n_out)
    return int(counts[1]), int(counts[2]), int(counts[0])


def _history(law, t_rec, y_rec, u_rec, x_rec, k_rec, n_steps, newton_steps, unconverged) -> RawHistory:
    n_c = law.n_contacts
    y_out = y_rec[:k_rec].reshape(k_rec, n_c, 4)
    u_out = u_rec[:k_rec].reshape(k_rec, n_c, 4)
    load = law.normal_load(y_out)
    newton = {"steps": int(n_steps), "newton_steps": int(newton_steps), "unconverged_steps": int(unconverged)}
    return RawHistory(t_rec[:k_rec], y_out, u_out, load, x_rec[:k_rec], newton)
