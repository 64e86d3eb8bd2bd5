"""The block protocol: a mobility block at the stacked contact DOFs, and python-control adapters.

Every block of the squeal loop -- a wheel, a rail, a user's own python-control system -- is a
*mobility at the stacked contact DOFs* (``CONVENTIONS.md`` in the repository, "Blocks"):

* ``4 n_c`` inputs and outputs, the DOFs ``[x, y, z, spin]`` of each contact in its contact frame, in
  contact order (thesis eq. 6.1, 7.48);
* input: the force (moment for spin) applied *to the body* [N, N m]; output: the body's velocity at the
  same DOF [m/s, rad/s] -- a passive body's mobility is positive real;
* frequency-first arrays ``(n_freq, n_dofs, n_dofs)``.

:class:`MobilityBlock` is the protocol (``n_dofs`` and ``mobility(freq_hz)`` on real frequencies).
Two capabilities are optional and found with :func:`is_exact` and :func:`is_rational`:

* ``mobility_at(s)`` -- exact values at complex ``s`` [rad/s] (closed-loop pole searches);
* ``to_statespace()`` -- a ``control.StateSpace`` realisation (exact poles by eigenvalues).

Optional attributes: ``is_passive`` (True / False / None = unknown; a passive block adds no
right-half-plane pole to the loop), ``freq_hz`` (a block known only on its own grid, e.g. measured
data: it refuses other frequencies), ``poles()`` and ``name``.

python-control's systems meet the protocol through :func:`as_block`: a ``StateSpace`` or a proper
``TransferFunction`` becomes a :class:`StateSpaceBlock` (exact at any ``s``, with its realisation), a
``FrequencyResponseData`` a :class:`FrequencyDataBlock` (its own grid only; no silent interpolation or
extrapolation). The project's own blocks meet it directly: the modal wheel at contact points
(:class:`loopsqueal.wheel.modal_block.ModalBlock`, from ``WheelModes.at_contacts``), a track at contact
points (:class:`loopsqueal.rail.track_block.TrackBlock`, from ``Track.at_contacts``) and a rational rail
fit (:class:`loopsqueal.rail.rational.RationalMobility`). ``WheelModes`` and ``Track`` themselves meet
it at their nominal point (one contact, angle 0).

Why an own adapter instead of ``control.StateSpace.frequency_response``: the loop evaluates blocks at
thousands of frequencies and at complex ``s`` many times; the adapter diagonalises ``A`` once and sums
the pole-residue form in one matrix product per batch (``O(n m^2)`` per frequency instead of a solve),
falling back to direct solves when ``A`` is not safely diagonalisable.

Signal names (one scheme for every block): a block at ``n_c`` contacts has inputs ``f_x[c], f_y[c],
f_z[c], f_spin[c]`` and outputs ``v_x[c], v_y[c], v_z[c], v_spin[c]`` for ``c = 0 .. n_c - 1``
(:func:`contact_signal_names`); a block whose size is not a multiple of 4 uses ``f[i]`` and ``v[i]``.
"""

from __future__ import annotations

import sys
from typing import Protocol, runtime_checkable

import numpy as np
import scipy.linalg

from loopsqueal.validation import InputError, require_array

__all__ = [
    "MobilityBlock",
    "StateSpaceBlock",
    "FrequencyDataBlock",
    "as_block",
    "is_exact",
    "is_rational",
    "block_poles",
    "contact_signal_names",
    "CONTACT_SIGNAL_DOFS",
]

#: DOF suffixes of the contact signal names, in the stacked order of each contact.
CONTACT_SIGNAL_DOFS = ("x", "y", "z", "spin")

#: Largest condition number of the eigenvector matrix for which the pole-residue form is used; beyond
#: it (nearly defective ``A``) the response is computed by direct solves. With ``cond(V) = 1e8`` the
#: residue form loses at most ~1e-8 relative accuracy (round-off ``eps * cond``).
_MAX_EIGVEC_CONDITION = 1e8

#: Relative tolerance for a frequency to be "on" an FRD block's grid (Hz <-> rad/s round trips).
_GRID_RTOL = 1e-9


@runtime_checkable
class MobilityBlock(Protocol):
    """A mobility block at the stacked contact DOFs (module docstring).

    Attributes
    ----------
    n_dofs : int
        Inputs = outputs = ``4 n_c``.

    Methods
    -------
    mobility(freq_hz)
        Mobility on real frequencies [Hz] -> complex array ``(n_freq, n_dofs, n_dofs)``
        [m/(N s); rad/(N m s) for spin].
    """

    @property
    def n_dofs(self) -> int: ...

    def mobility(self, freq_hz) -> np.ndarray: ...


def is_exact(block) -> bool:
    """True when ``block`` can be evaluated exactly at complex ``s`` (``mobility_at``).

    Parameters
    ----------
    block : MobilityBlock
        The block.

    Returns
    -------
    bool
        Whether ``mobility_at`` is available.
    """
    return callable(getattr(block, "mobility_at", None))


def is_rational(block) -> bool:
    """True when ``block`` has a state-space realisation (``to_statespace``).

    Parameters
    ----------
    block : MobilityBlock
        The block.

    Returns
    -------
    bool
        Whether ``to_statespace`` is available.
    """
    return callable(getattr(block, "to_statespace", None))


def block_poles(block) -> np.ndarray:
    """Poles of a rational block [rad/s] (all of them, conjugates included).

    Parameters
    ----------
    block : MobilityBlock
        A rational block.

    Returns
    -------
    numpy.ndarray
        The poles [rad/s], complex.
    """
    if callable(getattr(block, "poles", None)):
        return np.asarray(block.poles(), dtype=complex)
    if is_rational(block):
        return np.linalg.eigvals(np.asarray(block.to_statespace().A, dtype=float))
    raise InputError(f"block {type(block).__name__}: has no poles (not rational)")


def contact_signal_names(prefix: str, n_dofs: int) -> list[str]:
    """Signal names ``<prefix>_<dof>[c]`` of a block at ``n_dofs / 4`` contacts (module docstring).

    Parameters
    ----------
    prefix : str
        Signal prefix (``f``, ``v``, ``fw``, ...).
    n_dofs : int
        Number of DOFs, ``4 n_c``.

    Returns
    -------
    list of str
        The names, contact by contact.
    """
    if n_dofs % 4:
        return [f"{prefix}[{i}]" for i in range(n_dofs)]
    return [f"{prefix}_{d}[{c}]" for c in range(n_dofs // 4) for d in CONTACT_SIGNAL_DOFS]


def _sizes(sys) -> tuple[int, int]:
    return int(sys.ninputs), int(sys.noutputs)


class StateSpaceBlock:
    """A python-control ``StateSpace`` (or proper ``TransferFunction``) as a mobility block.

    Parameters
    ----------
    system : control.StateSpace or control.TransferFunction
        Continuous-time, square (inputs = outputs), proper.
    name : str, optional
        Label (default the system's own name).

    Notes
    -----
    ``A = V diag(lambda) V^-1`` is computed once; then ``Y(s) = sum_k R_k / (s - lambda_k) + D`` with
    ``R_k = (C v_k)(w_k^T B)``. For a real system the terms of a conjugate pair combine into
    ``(s P_k + Q_k) / (s^2 - 2 Re(lambda_k) s + |lambda_k|^2)`` with real ``P_k = 2 Re R_k`` and
    ``Q_k = -2 Re(R_k conj(lambda_k))``, so a batch of ``s`` is two real matrix products; for a
    reciprocal block (symmetric residues) only the distinct pairs of DOFs are summed -- the cost of the
    modal wheel's own modal sum. A nearly defective ``A`` (eigenvector condition > 1e8) is evaluated by
    direct solves instead.
    """

    def __init__(self, system, name: str | None = None):
        import control

        if isinstance(system, control.TransferFunction):
            try:
                system = control.ss(system)
            except control.ControlMIMONotImplemented:
                raise InputError(
                    f"block {name or system.name}: a MIMO TransferFunction needs slycot to become a "
                    "state-space model (pip install slycot), or give the block as a control.StateSpace"
                ) from None
            except ValueError as exc:
                raise InputError(
                    f"block {name or system.name}: {exc} (an improper block, e.g. a pure derivative, has no "
                    "state-space form: give a proper transfer function, a mobility whose numerator degree "
                    "does not exceed its denominator degree)"
                ) from None
        if not isinstance(system, control.StateSpace):
            raise InputError(
                f"block = {type(system).__name__}: expected a control.StateSpace or TransferFunction"
            )
        if system.dt not in (0, None):
            raise InputError(f"block {system.name}: dt = {system.dt!r}: expected a continuous-time system")
        n_in, n_out = _sizes(system)
        if n_in != n_out or n_in == 0:
            raise InputError(
                f"block {system.name}: {n_out} outputs x {n_in} inputs: expected a square mobility "
                "(as many velocity outputs as force inputs)"
            )
        self.system = system
        self.name = name or system.name
        self.A = np.asarray(system.A, dtype=float)
        self.B = np.asarray(system.B, dtype=float)
        self.C = np.asarray(system.C, dtype=float)
        self.D = np.asarray(system.D, dtype=float)
        for key, arr in (("A", self.A), ("B", self.B), ("C", self.C), ("D", self.D)):
            if not np.all(np.isfinite(arr)):
                raise InputError(f"block {self.name}: {key} has non-finite entries: expected finite numbers")
        self._terms = None
        self._lam = None
        self.is_passive = None

    @property
    def n_dofs(self) -> int:
        """Inputs = outputs."""
        return int(self.D.shape[0])

    @property
    def n_states(self) -> int:
        """Number of states."""
        return int(self.A.shape[0])

    def poles(self) -> np.ndarray:
        """Eigenvalues of ``A`` [rad/s].

        Returns
        -------
        numpy.ndarray
            The poles [rad/s], complex.
        """
        self._decompose()
        return self._lam.copy()

    def _decompose(self):
        """Eigen-decompose ``A`` once and form the real pole-residue terms (class notes)."""
        if self._lam is not None:
            return
        n, m = self.n_states, self.n_dofs
        self._terms = None
        if n == 0:
            self._lam = np.zeros(0, dtype=complex)
            return
        lam, vec = scipy.linalg.eig(self.A, check_finite=False)
        self._lam = lam
        cond = np.linalg.cond(vec)
        if not np.isfinite(cond) or cond > _MAX_EIGVEC_CONDITION:
            return  # direct solves (nearly defective A)
        residues = (self.C @ vec).T[:, :, None] * np.linalg.solve(vec, self.B.astype(complex))[:, None, :]
        tol = 1e-9 * np.maximum(np.abs(lam), 1.0)
        real = np.abs(lam.imag) <= tol
        upper = lam.imag > tol
        if np.sum(~real) != 2 * np.sum(upper):
            return  # not conjugate-symmetric: direct solves
        # a real system: R/(s - l) + conj(R)/(s - conj(l)) = (s P + Q) / (s^2 - 2 Re(l) s + |l|^2) with
        # P = 2 Re R, Q = -2 Re(R conj(l)): real matrices, half the terms
        lu = lam[upper]
        pr = 2.0 * residues[upper].real
        qr = -2.0 * (residues[upper] * np.conj(lu)[:, None, None]).real
        rr = residues[real].real
        mats = np.concatenate([rr, pr, qr])  # (n_real + 2 n_pairs, m, m)
        self._symmetric = bool(
            np.allclose(mats, np.swapaxes(mats, 1, 2), rtol=0.0, atol=1e-12 * max(np.abs(mats).max(), 1e-300))
            and np.allclose(self.D, self.D.T)
        )
        if self._symmetric:  # a reciprocal block: the distinct pairs of DOFs only
            iu, ju = np.triu_indices(m)
            col = np.empty((m, m), dtype=int)
            col[iu, ju] = col[ju, iu] = np.arange(iu.size)
            self._gather = col.ravel()
            flat = np.ascontiguousarray(mats[:, iu, ju])
        else:
            self._gather = None
            flat = np.ascontiguousarray(mats.reshape(mats.shape[0], m * m))
        # terms whose matrix vanishes are skipped: a modal mobility, s times a receptance, has Q_k = 0
        # to round-off (measured against |l_k| P_k, the same units)
        size = np.abs(flat).max(axis=1)
        n_r, n_p = rr.shape[0], lu.size
        pair_scale = np.maximum(size[n_r : n_r + n_p] * np.abs(lu), size[n_r + n_p :])
        scale = np.concatenate([size[:n_r], pair_scale / np.abs(lu), pair_scale])
        keep = size > 1e-12 * np.maximum(scale, 1e-300)
        self._terms = (lam[real].real, lu, flat[keep], keep)

    def mobility_at(self, s) -> np.ndarray:
        """Exact response ``C (sI - A)^-1 B + D`` at complex ``s`` [rad/s], shape (n_s, m, m).

        Parameters
        ----------
        s : array_like of complex
            Laplace variable [rad/s].

        Returns
        -------
        numpy.ndarray, shape (n_s, m, m)
            The response [m/(N s), ...], complex.
        """
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        if s.ndim != 1:
            raise InputError(f"s has shape {s.shape}: expected a 1-D array of complex frequencies [rad/s]")
        self._decompose()
        m = self.n_dofs
        out = np.broadcast_to(self.D.astype(complex), (s.size, m, m)).copy()
        if self.n_states == 0:
            return out
        if self._terms is not None:
            lr, lu, flat, keep = self._terms
            step = max(1, 65536 // max(flat.shape[0], 1))  # frequency blocks of ~0.5 MB temporaries
            acc = np.empty((s.size, flat.shape[1]), dtype=complex)
            with np.errstate(divide="ignore", invalid="ignore"):
                for start in range(0, s.size, step):
                    sk = s[start : start + step, None]
                    d = 1.0 / ((sk - lu.real) ** 2 + lu.imag**2)  # 1 / ((s - l)(s - conj l))
                    h = np.hstack([1.0 / (sk - lr), sk * d, d])[:, keep]
                    acc.real[start : start + step] = h.real @ flat
                    acc.imag[start : start + step] = h.imag @ flat
            acc = acc[:, self._gather] if self._gather is not None else acc
            return out + acc.reshape(s.size, m, m)
        eye = np.eye(self.n_states)
        for k, sk in enumerate(s):
            out[k] += self.C @ scipy.linalg.solve(sk * eye - self.A, self.B, check_finite=False)
        return out

    def mobility(self, freq_hz) -> np.ndarray:
        """Response on real frequencies [Hz] (``s = j 2 pi f``), shape (n_freq, m, m).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz].

        Returns
        -------
        numpy.ndarray, shape (n_freq, m, m)
            The response [m/(N s), ...], complex.
        """
        f = require_array("freq_hz", freq_hz, ndim=1)
        return self.mobility_at(2j * np.pi * f)

    def to_statespace(self):
        """The system as a ``control.StateSpace`` with the contact signal names.

        Returns
        -------
        control.StateSpace
            The realisation, signals named.
        """
        import control

        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            inputs=contact_signal_names("f", self.n_dofs),
            outputs=contact_signal_names("v", self.n_dofs),
            name=self.name,
        )

    def __repr__(self) -> str:
        return f"StateSpaceBlock({self.name!r}, {self.n_dofs} DOFs, {self.n_states} states)"


class FrequencyDataBlock:
    """A python-control ``FrequencyResponseData`` (measured or computed data) as a mobility block.

    It is known on its own grid only: :meth:`mobility` returns the stored data at frequencies of that
    grid and refuses any other frequency (no interpolation, no extrapolation). The loop's frequency
    criteria run on this grid (:attr:`freq_hz`).

    Parameters
    ----------
    system : control.FrequencyResponseData
        Square, frequencies > 0 [rad/s].
    name : str, optional
    """

    def __init__(self, system, name: str | None = None):
        import control

        if not isinstance(system, control.FrequencyResponseData):
            raise InputError(f"block = {type(system).__name__}: expected a control.FrequencyResponseData")
        n_in, n_out = _sizes(system)
        if n_in != n_out or n_in == 0:
            raise InputError(
                f"block {system.name}: {n_out} outputs x {n_in} inputs: expected a square mobility "
                "(as many velocity outputs as force inputs)"
            )
        omega = np.asarray(system.omega, dtype=float)
        if omega.size < 2 or np.any(omega <= 0) or np.any(np.diff(omega) <= 0):
            raise InputError(
                f"block {system.name}: frequencies must be > 0 and strictly increasing (at least 2)"
            )
        data = np.moveaxis(np.asarray(system.frdata, dtype=complex), -1, 0)
        if not np.all(np.isfinite(data)):
            raise InputError(f"block {system.name}: the response has non-finite values")
        self.system = system
        self.name = name or system.name
        self.freq_hz = omega / (2.0 * np.pi)
        self.data = data
        self.is_passive = None

    @property
    def n_dofs(self) -> int:
        """Inputs = outputs."""
        return int(self.data.shape[1])

    def grid_index(self, freq_hz) -> np.ndarray:
        """Positions of ``freq_hz`` [Hz] on the block's grid; InputError for a frequency not on it.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz] on the grid.

        Returns
        -------
        numpy.ndarray of int
            Their positions on the grid.
        """
        f = require_array("freq_hz", freq_hz, ndim=1)
        k = np.clip(np.searchsorted(self.freq_hz, f), 1, self.freq_hz.size - 1)
        lo = np.where(np.abs(f - self.freq_hz[k - 1]) <= np.abs(f - self.freq_hz[k]), k - 1, k)
        bad = np.abs(f - self.freq_hz[lo]) > _GRID_RTOL * np.maximum(np.abs(f), 1e-300)
        if np.any(bad):
            x = float(f[np.flatnonzero(bad)[0]])
            raise InputError(
                f"block {self.name}: frequency {x:.9g} Hz is not on its grid ({self.freq_hz.size} points, "
                f"{self.freq_hz[0]:.6g}-{self.freq_hz[-1]:.6g} Hz): a frequency-data block is evaluated on "
                "its own frequencies only (no interpolation or extrapolation)"
            )
        return lo

    def mobility(self, freq_hz) -> np.ndarray:
        """Stored response at grid frequencies [Hz], shape (n_freq, m, m).

        Parameters
        ----------
        freq_hz : array_like
            Frequencies [Hz] on the grid.

        Returns
        -------
        numpy.ndarray, shape (n_freq, m, m)
            The stored response, complex.
        """
        return self.data[self.grid_index(freq_hz)]

    def __repr__(self) -> str:
        return f"FrequencyDataBlock({self.name!r}, {self.n_dofs} DOFs, {self.freq_hz.size} frequencies)"


def _own_block(obj, what: str):
    if isinstance(obj, MobilityBlock):
        return obj
    raise InputError(
        f"{what} = {type(obj).__name__}: expected a python-control system (StateSpace, TransferFunction, "
        "FrequencyResponseData) or a mobility block (n_dofs and mobility(freq_hz))"
    )


def as_block(obj, *, name: str | None = None, n_dofs: int | None = None, what: str = "block"):
    """Return ``obj`` as a :class:`MobilityBlock`.

    Parameters
    ----------
    obj : control.StateSpace, control.TransferFunction, control.FrequencyResponseData or MobilityBlock
        A python-control system (wrapped by an adapter) or an object meeting the protocol (returned
        as it is).
    name : str, optional
        Label of the adapter.
    n_dofs : int, optional
        Required size (``4 n_c``); a block of another size is refused.
    what : str
        Name of the argument in error messages (``"wheel"``, ``"rail"``).

    Returns
    -------
    MobilityBlock
        The block.
    """
    # a python-control system exists only once python-control is imported: the study's workers, whose
    # blocks are the package's own, do not pay its import (2-3 s) for this check
    control = sys.modules.get("control")
    if control is None:
        block = _own_block(obj, what)
    elif isinstance(obj, control.FrequencyResponseData):
        block = FrequencyDataBlock(obj, name=name)
    elif isinstance(obj, control.StateSpace | control.TransferFunction):
        if not isinstance(obj, control.StateSpace) and obj.ninputs != obj.noutputs:
            raise InputError(
                f"{what} {obj.name}: {obj.noutputs} outputs x {obj.ninputs} inputs: "
                "expected a square mobility"
            )
        block = StateSpaceBlock(obj, name=name)
    elif isinstance(obj, control.LTI):
        raise InputError(f"{what} = {type(obj).__name__}: expected a StateSpace, TransferFunction or FRD")
    else:
        block = _own_block(obj, what)
    if n_dofs is not None and int(block.n_dofs) != int(n_dofs):
        raise InputError(
            f"{what} has {block.n_dofs} inputs and outputs: expected {n_dofs} (4 per contact: x, y, z, spin "
            f"of each of {n_dofs // 4} contacts, in contact order)"
        )
    return block
