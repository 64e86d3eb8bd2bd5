"""Internal: the rigid-rail closed loop as a diagonal wheel plus a low-rank contact coupling.

With a rigid rail the reduced closed loop (:func:`loopsqueal.loop.statespace.closed_loop_state_matrix`,
thesis 6.1-6.2, 7.1) is the quadratic eigenproblem ``(s^2 I - s C + K) q = 0`` with
``K = Omega^2 + Phi_t^T K2c K_H Phi_n + Phi_n^T K_H Phi_n`` and ``C = -2 Z Omega + Phi_t^T K1 Phi_t``:
the uncoupled wheel ``D(s) = diag(s^2 + 2 zeta_k w_k s + w_k^2)`` plus a coupling of rank ``4 n_c``,

    s^2 I - s C + K = D(s) + V M(s),   V = [Phi_t^T, Phi_n^T],
    M(s) = [[K2c K_H Phi_n - s K1 Phi_t], [K_H Phi_n]]  (4 n_c x n).

So ``v = -D^-1 V c`` with ``c`` the null vector of the small matrix ``S(s) = I + M(s) D(s)^-1 V``
(matrix determinant lemma: ``det(D + V M) = det D det S``). This module evaluates ``S`` for many
``s`` at once (one real matrix product for all of them) and returns the dominant wheel mode of each
pole from the null vector of ``S``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LowRankLoop", "low_rank_loop", "rigid_mode_index"]

#: Poles evaluated together (bounds the (poles x modes x 4 n_c) temporaries).
_CHUNK = 128


@dataclass(frozen=True)
class LowRankLoop:
    """``D(s) + V (M0 + s M1)`` of the rigid-rail loop (module docstring).

    Attributes
    ----------
    omega : (n,) wheel natural frequencies [rad/s]
    damping : (n,) ``2 zeta_k w_k`` [1/s]
    v : (n, r) ``[Phi_t^T, Phi_n^T]`` [1/sqrt(kg) and mixed units]
    m0, m1 : (r, n) static and rate parts of ``M(s)``
    """

    omega: np.ndarray
    damping: np.ndarray
    v: np.ndarray
    m0: np.ndarray
    m1: np.ndarray

    def d(self, s) -> np.ndarray:
        """``d_k(s) = s^2 + 2 zeta_k w_k s + w_k^2``, shape (len(s), n)."""
        s = np.asarray(s, dtype=complex)[:, None]
        return s * (s + self.damping) + self.omega**2

    def small(self, s, d=None) -> np.ndarray:
        """``S(s) = I + M(s) D(s)^-1 V`` for each ``s``, shape (len(s), r, r)."""
        s = np.asarray(s, dtype=complex)
        d = self.d(s) if d is None else d
        a0, a1 = self.apply(1.0 / d)
        r = self.v.shape[1]
        return np.eye(r) + a0 + s[:, None, None] * a1

    def apply(self, weights):
        """``(M0 W_i V, M1 W_i V)`` for ``W_i = diag(weights[i])`` (complex, shape (k, n)).

        Returns two stacks of shape (k, r, r), formed by one real matrix product over all ``k``.
        """
        k, n = weights.shape
        r = self.v.shape[1]
        m01 = np.vstack([self.m0, self.m1])  # (2r, n)
        w = np.ascontiguousarray(weights.T)  # (n, k)
        re = (m01 @ (w.real[:, :, None] * self.v[:, None, :]).reshape(n, k * r)).reshape(2, r, k, r)
        im = (m01 @ (w.imag[:, :, None] * self.v[:, None, :]).reshape(n, k * r)).reshape(2, r, k, r)
        out = np.empty((2, k, r, r), dtype=complex)
        out.real = re.transpose(0, 2, 1, 3)
        out.imag = im.transpose(0, 2, 1, 3)
        return out[0], out[1]


def low_rank_loop(loop) -> LowRankLoop:
    """Return the low-rank form of a rigid-rail :class:`~loopsqueal.loop.SquealLoop`."""
    phi = loop.wheel_contact_shapes.T
    n_c = loop.n_contacts
    t = [4 * c + i for c in range(n_c) for i in (0, 1, 3)]
    nn = [4 * c + 2 for c in range(n_c)]
    pt, pn = phi[t], phi[nn]
    kh = np.diag(loop.contact_stiffness_n_per_m)
    w = 2.0 * np.pi * loop.wheel_freq_hz
    return LowRankLoop(
        omega=w,
        damping=2.0 * loop.wheel_damping_ratio * w,
        v=np.hstack([pt.T, pn.T]),
        m0=np.vstack([loop.k2c @ kh @ pn, kh @ pn]),
        m1=np.vstack([-loop.k1 @ pt, np.zeros_like(pn)]),
    )


def rigid_mode_index(loop, lam) -> np.ndarray:
    """Dominant wheel mode of each pole ``lam`` of the rigid-rail loop.

    ``v = -D^-1 V c`` with ``c`` the right singular vector of ``S(s)`` of least singular value; the
    mode of largest energy share ``(|s|^2 + w_k^2) |v_k|^2`` is returned.
    """
    lr = low_rank_loop(loop)
    lam = np.asarray(lam, dtype=complex)
    modes = np.empty(lam.size, dtype=int)
    for start in range(0, lam.size, _CHUNK):
        s = lam[start : start + _CHUNK]
        d = lr.d(s)
        c = np.linalg.svd(lr.small(s, d))[2][:, -1, :].conj()  # (k, r)
        v = (c @ lr.v.T) / d
        energy = (np.abs(s)[:, None] ** 2 + lr.omega**2) * np.abs(v) ** 2
        modes[start : start + s.size] = np.argmax(energy, axis=1)
    return modes
