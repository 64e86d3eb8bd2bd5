"""Closed-loop poles of the squeal loop: growth rate [1/s] and frequency [Hz] of every mode.

The poles are the roots ``s`` of ``det(I - Q(s)) = 0`` -- equivalently the eigenvalues of the
closed-loop state matrix of :mod:`loopsqueal.loop.statespace`, built from the same relations
(thesis 6.1-6.2, 7.1). The wheel and the contact springs are exact at complex ``s``.

* Rigid rail: the eigenvalues of the reduced ``2 n`` state matrix, exact (method ``"statespace"``),
  found by simultaneous (Aberth) iteration on ``det D(s) det S(s)``, the uncoupled wheel times a small
  ``4 n_c`` matrix (:mod:`._modal_poles`), checked against the traces of the state matrix, with an
  eigen-solve of the state matrix as the fallback (real poles, clusters, no convergence).
* State-space rail (``rail_statespace``): the eigenvalues of the ``control.interconnect`` closed loop,
  exact (method ``"statespace-rail"``).
* Rail given as a mobility (known on the imaginary axis only): the rail is **frozen** at
  ``j Im s`` -- each pole solves ``det(I - Q(s)) = 0`` with ``Y^r(j Im s)``. By default every
  rigid-rail pole is continued to the rail loop by Newton's method (below); if any does not converge
  near its start, or two converge onto one pole, the binned solution is used: the band of wheel modes is
  split into a few bins; in each the state matrix with the rail frozen at the bin centre is
  eigen-solved and one pole per wheel mode of the bin kept (largest energy share of those modes), and
  each pole is then moved to its own frozen frequency by Newton's method on the small determinant
  ``prod_k d_k(s) det M(s)`` (``4 n_c`` square, wheel exact at ``s``, rail re-frozen at each iterate;
  method ``"frozen-rail"``); ``refine="inverse"`` uses two-sided Rayleigh-quotient inverse iteration
  on ``A(Y^r(j Im s))`` and ``refine="eig"`` a full eigen-solve per pole (for checking). Freezing is
  accurate for lightly damped poles (the error is first order in ``Re s dY^r/ds``); poles that the
  rail damps heavily are approximate.
* Strongly unstable poles (``Re s`` of thousands of 1/s) may have no rigid-rail pole to continue from:
  the unstable count is checked against :func:`~.nyquist.generalized_nyquist_response` and missing
  poles are searched from a grid of right-half-plane starts (:mod:`._unstable_search`); a
  ``RuntimeWarning`` tells when the counts disagree. Freezing is poor for such poles: on the
  ``sirio-two-contact-inner`` centre case the frozen-rail pole is 2591.9 Hz, +5072 1/s, while with
  the rational fit of the track exact at complex ``s`` it is 2646.8 Hz, +2236 1/s (frequency -2.1 %,
  growth rate +127 %). Where the rail is known at complex ``s`` (a rational fit,
  ``RationalMobility.evaluate(s=...)``) :func:`~._unstable_search.refine_with_exact_rail` gives the
  better answer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from loopsqueal.loop.statespace import closed_loop_state_matrix
from loopsqueal.stability._modal_poles import rigid_mode_index, rigid_poles
from loopsqueal.stability._unstable_search import recover_unstable_poles
from loopsqueal.validation import require_choice

__all__ = ["ClosedLoopPoles", "closed_loop_poles_response", "dominant_modes"]


@dataclass(frozen=True)
class ClosedLoopPoles:
    """Closed-loop poles with ``Im s >= 0`` (one of each complex pair), sorted by frequency.

    Attributes
    ----------
    poles : (k,) complex [rad/s]
    mode_index : (k,) index of the wheel mode dominating each pole's eigenvector
    method : ``"statespace"``, ``"statespace-rail"`` or ``"frozen-rail"``
    """

    poles: np.ndarray
    mode_index: np.ndarray
    method: str

    @property
    def freq_hz(self) -> np.ndarray:
        """Frequencies ``Im s / 2 pi`` [Hz]."""
        return self.poles.imag / (2.0 * np.pi)

    @property
    def growth_rate_per_s(self) -> np.ndarray:
        """Growth rates ``Re s`` [1/s] (> 0 unstable)."""
        return self.poles.real

    @property
    def unstable(self) -> np.ndarray:
        """Boolean mask of the unstable poles."""
        return self.poles.real > 0.0

    @property
    def unstable_count(self) -> int:
        """Number of unstable poles counted over the whole plane (a complex pair counts twice)."""
        u = self.unstable
        return int(np.sum(np.where(self.poles[u].imag > 0, 2, 1)))

    def unstable_table(self) -> list[dict]:
        """Unstable poles as ``[{'freq_hz', 'growth_rate_per_s', 'mode_index'}]``, by frequency."""
        u = np.flatnonzero(self.unstable)
        return [
            {
                "freq_hz": float(self.freq_hz[i]),
                "growth_rate_per_s": float(self.growth_rate_per_s[i]),
                "mode_index": int(self.mode_index[i]),
            }
            for i in u
        ]

    def plot(self, path=None):
        """Draw the poles (see :func:`loopsqueal.plots.plot_poles`)."""
        from loopsqueal.plots import plot_poles

        return plot_poles(self, path)


def dominant_modes(vectors, n_modes: int, omega) -> np.ndarray:
    """Return, per eigenvector column ``[q, p, ...]``, the wheel mode of largest energy share."""
    q = vectors[:n_modes]
    p = vectors[n_modes : 2 * n_modes]
    energy = np.abs(p) ** 2 + (omega[:, None] ** 2) * np.abs(q) ** 2
    return np.argmax(energy, axis=0)


def _keep_upper(lam, vec, n_modes, omega):
    keep = lam.imag >= -1e-9 * np.maximum(np.abs(lam), 1.0)
    lam, vec = lam[keep], vec[:, keep]
    order = np.argsort(lam.imag)
    lam, vec = lam[order], vec[:, order]
    lam = np.where(np.abs(lam.imag) <= 1e-9 * np.maximum(np.abs(lam), 1.0), lam.real + 0j, lam)
    return lam, dominant_modes(vec, n_modes, omega)


def _rigid(loop, structured: bool = True):
    """Rigid-rail poles: Aberth iteration on the low-rank form (``O(n^2)``, :mod:`._modal_poles`),
    falling back to (or, ``structured=False``, directly) the eigenvalues of the ``2 n`` state matrix."""
    lam = rigid_poles(loop) if structured else None
    if lam is None:
        lam = scipy.linalg.eigvals(closed_loop_state_matrix(loop), check_finite=False, overwrite_a=True)
        keep = lam.imag >= -1e-9 * np.maximum(np.abs(lam), 1.0)
        lam = lam[keep]
        lam = lam[np.argsort(lam.imag)]
        lam = np.where(np.abs(lam.imag) <= 1e-9 * np.maximum(np.abs(lam), 1.0), lam.real + 0j, lam)
    return ClosedLoopPoles(lam, rigid_mode_index(loop, lam), "statespace")


def _bins(loop, n_bins):
    order = np.argsort(loop.wheel_freq_hz)
    n_bins = max(1, min(n_bins, order.size))
    groups = np.array_split(order, n_bins)
    mids = np.array([np.median(loop.wheel_freq_hz[g]) for g in groups])
    return mids, groups


def _dominant_state(vec, n_m, omega, kh):
    """Index of the largest energy share per eigenvector ``[q, p, delta]``: a mode, or n_m + spring."""
    q, p, d = vec[:n_m], vec[n_m : 2 * n_m], vec[2 * n_m :]
    e_modes = np.abs(p) ** 2 + (omega[:, None] ** 2) * np.abs(q) ** 2
    e_spring = kh[:, None] * np.abs(d) ** 2
    return np.argmax(np.vstack([e_modes, e_spring]), axis=0)


def _frozen_newton(loop, lam, max_iter=25, tol=1e-12):
    """Newton on ``prod_k d_k(s) det M(s)`` with the rail frozen at ``j Im s`` (vectorised over poles).

    ``M(s) = [[Y_nt, Y_nn], [I - K1 Y_tt, -K1 Y_tn - K2c]]`` (the normal constraints and the friction
    law in the unknown forces ``[F_t, F_n]``), ``det M = +-det(Y_nn) det(I - Q)``; multiplied by the
    wheel's ``d_k(s) = s^2 + 2 zeta_k w_k s + w_k^2`` it is analytic at the wheel poles. The step is
    ``1 / (sum_k d_k'/d_k + tr(M^-1 M'))``; the rail is re-frozen at each iterate. Returns the
    poles and a mask of those that converged.
    """
    n_c = loop.n_contacts
    t = [4 * c + i for c in range(n_c) for i in (0, 1, 3)]
    nn = [4 * c + 2 for c in range(n_c)]
    w = 2.0 * np.pi * loop.wheel_freq_hz
    z = loop.wheel_damping_ratio
    m = 4 * n_c
    pairs = loop._pair_products  # (n, m*m)
    k1, k2c = loop.k1, loop.k2c
    inv_kh = 1.0 / loop.contact_stiffness_n_per_m
    s = lam.astype(complex).copy()
    active = np.ones(s.size, dtype=bool)
    ok = np.zeros(s.size, dtype=bool)
    for _ in range(max_iter):
        a = np.flatnonzero(active)
        if a.size == 0:
            break
        sa = s[a]
        d = sa[:, None] ** 2 + 2.0 * z * w * sa[:, None] + w**2
        dd = 2.0 * sa[:, None] + 2.0 * z * w
        h = sa[:, None] / d
        hp = (w**2 - sa[:, None] ** 2) / d**2
        y = (h @ pairs).reshape(a.size, m, m) + loop.rail_mobility(np.abs(sa.imag) / (2.0 * np.pi))
        yp = (hp @ pairs).reshape(a.size, m, m)
        y[:, nn, nn] += sa[:, None] * inv_kh
        yp[:, nn, nn] += inv_kh
        big = np.zeros((a.size, m, m), dtype=complex)
        bigp = np.zeros_like(big)
        big[:, :n_c, : 3 * n_c] = y[:, nn][:, :, t]
        big[:, :n_c, 3 * n_c :] = y[:, nn][:, :, nn]
        big[:, n_c:, : 3 * n_c] = np.eye(3 * n_c) - k1 @ y[:, t][:, :, t]
        big[:, n_c:, 3 * n_c :] = -k1 @ y[:, t][:, :, nn] - k2c
        bigp[:, :n_c, : 3 * n_c] = yp[:, nn][:, :, t]
        bigp[:, :n_c, 3 * n_c :] = yp[:, nn][:, :, nn]
        bigp[:, n_c:, : 3 * n_c] = -k1 @ yp[:, t][:, :, t]
        bigp[:, n_c:, 3 * n_c :] = -k1 @ yp[:, t][:, :, nn]
        try:
            tr = np.trace(np.linalg.solve(big, bigp), axis1=1, axis2=2)
        except np.linalg.LinAlgError:
            break
        step = 1.0 / (np.sum(dd / d, axis=1) + tr)
        s[a] = sa - step
        done = np.abs(step) < tol * np.abs(sa)
        ok[a[done]] = True
        active[a[done]] = False
        far = np.abs(s[a] - lam[a]) > 0.05 * np.abs(lam[a])  # wandered off: give up on this pole
        active[a[far]] = False
    ok &= np.abs(s - lam) <= 0.05 * np.abs(lam)
    return s, ok


def _frozen_from_rigid(loop):
    """Continue every rigid-rail pole to the frozen-rail loop by Newton; None if any fails.

    Fails (and the caller uses the binned eigen-solutions) when a pole does not converge within 5 % of
    its rigid-rail start, or two starts converge onto the same pole.
    """
    from dataclasses import replace

    start = _rigid(replace(loop, rail=None))
    lam, ok = _frozen_newton(loop, start.poles)
    if not ok.all():
        return None
    if np.any(lam.imag <= 0):
        return None
    order = np.argsort(lam.imag)
    srt = lam[order]
    if np.any(np.abs(np.diff(srt)) <= 1e-9 * np.abs(srt[1:])):
        return None
    return ClosedLoopPoles(srt, start.mode_index[order], "frozen-rail")


def _frozen(loop, n_bins, iterations, refine, check_nyquist):
    result = _frozen_seeded(loop, n_bins, iterations, refine)
    if not check_nyquist:
        return result
    lam, mode = recover_unstable_poles(loop, result.poles, result.mode_index)
    return ClosedLoopPoles(lam, mode, result.method)


def _frozen_seeded(loop, n_bins, iterations, refine):
    if refine == "newton":
        quick = _frozen_from_rigid(loop)
        if quick is not None:
            return quick
    w = 2.0 * np.pi * loop.wheel_freq_hz
    n_m = loop.n_modes
    kh = loop.contact_stiffness_n_per_m
    mids, groups = _bins(loop, n_bins)
    rail_mid = loop.rail_mobility(mids)
    poles, modes = [], []
    for b in range(mids.size):
        a = closed_loop_state_matrix(loop, rail_mobility=rail_mid[b])
        lam, vr = np.linalg.eig(a)  # left vectors only for the inverse-iteration fallback (below)
        vl = vr.conj()
        # each bin keeps the eigenvalues (Im > 0) whose eigenvector is dominated by one of its own
        # wheel modes; eigenvalues dominated by a spring state are no poles (a spring on a frozen rail)
        dom = _dominant_state(vr, n_m, w, kh)
        sel = np.flatnonzero((lam.imag > 0) & np.isin(dom, groups[b]))
        lam, vl, vr = lam[sel], vl[:, sel].copy(), vr[:, sel].copy()
        todo = np.arange(lam.size)
        if refine == "newton":
            lam_n, ok = _frozen_newton(loop, lam)
            lam = np.where(ok, lam_n, lam)
            todo = np.flatnonzero(~ok)  # the few that did not converge: inverse iteration
        for _ in range(iterations if todo.size else 0):
            rail = loop.rail_mobility(np.abs(lam.imag) / (2.0 * np.pi))
            new = lam.copy()
            for i in todo:
                ai = closed_loop_state_matrix(loop, rail_mobility=rail[i])
                if refine == "eig":  # checking mode
                    ev, vecs = np.linalg.eig(ai)
                    j = np.argmin(np.abs(ev - lam[i]))
                    new[i], vr[:, i] = ev[j], vecs[:, j]
                    continue
                # two-sided Rayleigh-quotient inverse iteration on the matrix frozen at this pole
                shifted = ai - lam[i] * np.eye(ai.shape[0])
                shifted += np.eye(ai.shape[0]) * (1e-12 * np.abs(ai).max())
                lu = scipy.linalg.lu_factor(shifted, check_finite=False)
                x = scipy.linalg.lu_solve(lu, vr[:, i], check_finite=False)
                y = scipy.linalg.lu_solve(lu, vl[:, i], trans=2, check_finite=False)
                x, y = x / np.linalg.norm(x), y / np.linalg.norm(y)
                vr[:, i], vl[:, i] = x, y
                new[i] = (y.conj() @ ai @ x) / (y.conj() @ x)
            lam = new
        poles.append(lam)
        modes.append(dominant_modes(vr, n_m, w))
    lam = np.concatenate(poles)
    mode = np.concatenate(modes)
    lam = _separate_duplicates(loop, lam, mode)
    # a heavily damped pole can leave the upper half-plane under the frozen-rail iteration (freezing
    # at j|Im s| means nothing there); such poles are far from instability and are dropped
    keep = lam.imag > 0
    lam, mode = lam[keep], mode[keep]
    order = np.argsort(lam.imag)
    return ClosedLoopPoles(lam[order], mode[order], "frozen-rail")


def _separate_duplicates(loop, lam, mode, iterations=6):
    """Re-solve poles that converged onto another one (same value and same dominant wheel mode; a
    double pole of an uncoupled degenerate mode pair has two different dominant modes and is kept):
    eigenvalue of the frozen matrix nearest to the pole but distinct from the poles already found."""
    lam = lam.copy()
    for i in range(lam.size):
        others = np.delete(lam, i)
        same = (np.abs(lam - lam[i]) <= 1e-7 * abs(lam[i])) & (mode == mode[i])
        same[i] = False
        if not same.any():
            continue
        target = lam[i]
        for _ in range(iterations):
            rail = loop.rail_mobility(np.array([abs(target.imag) / (2.0 * np.pi)]))[0]
            ev = np.linalg.eigvals(closed_loop_state_matrix(loop, rail_mobility=rail))
            ev = ev[ev.imag > 0]
            taken = np.array([np.min(np.abs(others - e)) <= 1e-7 * abs(e) for e in ev])
            cand = ev[~taken]
            if cand.size == 0:
                break
            target = cand[np.argmin(np.abs(cand - target))]
        lam[i] = target
    return lam


def _statespace_rail(loop, rail_statespace):
    from loopsqueal.loop.statespace import interconnected_closed_loop

    sys = interconnected_closed_loop(loop, rail_statespace)
    lam, vec = np.linalg.eig(sys.A)
    # the spring states add one invariant (approach = integral of the relative velocity) per contact
    # when wheel and rail both carry displacement states: n_c eigenvalues at 0, no dynamics
    small = np.argsort(np.abs(lam))[: loop.n_contacts]
    zero = small[np.abs(lam[small]) < 1e-6 * 2.0 * np.pi * loop.wheel_freq_hz.min()]
    keep = np.setdiff1d(np.arange(lam.size), zero)
    w = 2.0 * np.pi * loop.wheel_freq_hz
    lam, modes = _keep_upper(lam[keep], vec[:, keep], loop.n_modes, w)
    return ClosedLoopPoles(lam, modes, "statespace-rail")


def closed_loop_poles_response(
    loop,
    *,
    rail_statespace=None,
    n_bins: int = 6,
    iterations: int = 4,
    refine: str = "newton",
    check_nyquist: bool = True,
):
    """Return the closed-loop poles of a squeal loop.

    Parameters
    ----------
    loop : SquealLoop
        The loop.
    rail_statespace : control.StateSpace, optional
        The rail as a state-space system (forces -> velocities at the stacked contact DOFs, e.g. a
        rational fit); the poles are then the eigenvalues of the ``control.interconnect`` closed loop
        (method ``"statespace-rail"``, exact, poles of the rail included) and ``loop.rail`` is unused.
    n_bins : int
        Frequency bins of the frozen-rail solution (rail models only).
    iterations : int
        Fixed-point passes moving each pole to its own frozen rail frequency (rail models only).
    refine : {"newton", "inverse", "eig"}
        Newton on the small determinant ``det M(s)`` (default; poles that do not converge fall back
        to inverse iteration), two-sided Rayleigh-quotient inverse iteration per pole (one LU of the
        state matrix per pass), or a full eigen-solve per pole (slowest, for checking).
    check_nyquist : bool
        Rail models only: count the unstable poles found against the generalized Nyquist count; when
        fewer are found, search for the missing (strongly unstable) poles by frozen-frequency
        eigen-solves across the band and a two-dimensional Newton iteration, and warn
        (``RuntimeWarning``) if the counts still disagree (see :mod:`._unstable_search`).
    """
    require_choice("refine", refine, ("newton", "inverse", "eig"))
    if rail_statespace is not None:
        return _statespace_rail(loop, rail_statespace)
    if loop.rail_is_rigid:
        return _rigid(loop)
    return _frozen(loop, n_bins, iterations, refine, check_nyquist)
