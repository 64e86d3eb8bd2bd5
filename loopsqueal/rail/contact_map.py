"""The linear map from a track's rail-frame mobilities to the contact mobility of one contact geometry.

The contact mobility of ``n_c`` contacts on a track is, block by block (thesis eqs 7.15-7.19, A.11),
``Y_ij = T_i Y_0(x_i - x_j) T_j^T`` for contacts on the same rail and zero between rails (eq. 7.9),
with ``T_i`` the 4x6 real contact rows of contact ``i`` and ``Y_0(x)`` the 6x6 rail-frame transfer
mobility at distance ``x`` along the rail. For a fixed geometry this is one linear map from the
rail-frame mobilities at the distinct distances to the ``4 n_c x 4 n_c`` contact mobility:
:class:`ContactMap` builds its real matrix once, so a frequency evaluation costs the rail-frame
mobilities and one matrix product. A study's loop keeps its geometry for every evaluation of the
certificate's refinement (some twenty calls of a few points each), and the congruences assembled block
by block in every call were most of the rail's cost per call (issue 15).

Both tracks use it: the exact :class:`~loopsqueal.rail.track.Track` and the tabulated
:class:`~loopsqueal.rail.track_table.TabulatedTrack` differ only in how they give ``Y_0``.
"""

from __future__ import annotations

import numpy as np

from loopsqueal.validation import InputError

__all__ = ["ContactMap"]


class ContactMap:
    """``Y_0(x)`` at the geometry's distances -> contact mobility, as one real matrix (module doc).

    Parameters
    ----------
    positions_m : array_like, shape (n_c,)
        Contact positions x along the rail [m] (each relative to the nominal point of its own rail).
    rows : sequence of array_like, shape (4, 6)
        Real contact rows ``T_i`` of each contact [-, and m for the lever arms]
        (:func:`loopsqueal.frames.contact_transformation`).
    rail_labels : sequence, optional
        A label per contact naming its rail; contacts on different rails do not couple. Default: one
        rail.

    Attributes
    ----------
    distances_m : numpy.ndarray, shape (m,)
        The distinct distances ``x_i - x_j`` [m] of contacts on one rail, sorted: where ``Y_0`` is
        needed.
    n_contacts : int
    """

    def __init__(self, positions_m, rows, rail_labels=None):
        xs = np.asarray(positions_m, dtype=float).reshape(-1)
        n_c = xs.size
        t = np.asarray(rows, dtype=float)
        if n_c == 0 or t.shape != (n_c, 4, 6):
            raise InputError(f"rows have shape {t.shape}: expected ({n_c}, 4, 6), one 4x6 block per contact")
        labels = [0] * n_c if rail_labels is None else list(rail_labels)
        if len(labels) != n_c:
            raise InputError(f"rail_labels has {len(labels)} entries: expected one per contact ({n_c})")
        pairs = [(i, j) for i in range(n_c) for j in range(n_c) if labels[i] == labels[j]]
        self.distances_m = np.unique([xs[i] - xs[j] for i, j in pairs])
        self.n_contacts = n_c
        # weights[d, p, q, i, a, j, b] = T_i[a, p] T_j[b, q] for the pairs at distance d
        w = np.zeros((self.distances_m.size, 6, 6, n_c, 4, n_c, 4))
        for i, j in pairs:
            d = int(np.searchsorted(self.distances_m, xs[i] - xs[j]))
            w[d, :, :, i, :, j, :] = np.einsum("ap,bq->pqab", t[i], t[j])
        self._weights = w.reshape(self.distances_m.size * 36, 16 * n_c * n_c).astype(complex)

    def apply(self, rail_frame) -> np.ndarray:
        """Return the contact mobility from the rail-frame mobilities at :attr:`distances_m`.

        Parameters
        ----------
        rail_frame : array_like, shape (m, n, 6, 6)
            ``Y_0`` at each of :attr:`distances_m` and ``n`` frequencies, DOF order
            [ux, uy, uz, rx, ry, rz] [m/(N s), rad/(N m s), mixed for the cross terms].

        Returns
        -------
        numpy.ndarray, shape (n, 4 n_c, 4 n_c), complex
            Block (i, j): velocity at contact i per force at contact j, contact DOFs [x, y, z, spin].
        """
        y0 = np.asarray(rail_frame, dtype=complex)
        m, n = y0.shape[0], y0.shape[1]
        if y0.shape != (self.distances_m.size, n, 6, 6):
            raise InputError(
                f"rail_frame has shape {y0.shape}: expected ({self.distances_m.size}, n, 6, 6), one 6x6 "
                "mobility per distance and frequency"
            )
        flat = np.moveaxis(y0, 0, 1).reshape(n, m * 36)
        m4 = 4 * self.n_contacts
        return (flat @ self._weights).reshape(n, m4, m4)
