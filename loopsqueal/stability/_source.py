"""Internal: what the frequency criteria evaluate -- ``Q(j omega)`` on a grid, refinable with a model.

``as_source`` accepts every ``system`` of the stability functions (:mod:`._system`): a loop (the grid
mode-aware, Q evaluated anywhere; with a frequency-data block, that block's own grid and no
refinement), a python-control ``StateSpace`` / ``TransferFunction`` Q (a grid resolving its poles,
evaluated anywhere), an FRD Q (its own grid), a ``LoopResponse`` or ``(freq_hz, Q)`` (stored data).
"""

from __future__ import annotations

import numpy as np

from loopsqueal.blocks import StateSpaceBlock
from loopsqueal.stability._system import as_frd_open_loop, as_lti_open_loop, is_loop
from loopsqueal.stability.grid import MIN_FREQ_HZ, mode_aware_grid, pole_resonances, resonance_grid
from loopsqueal.validation import InputError, require_array

__all__ = ["OpenLoopSource", "as_source", "loop_grid_hz", "open_loop_evaluator"]


class OpenLoopSource:
    """``Q(j omega)`` on a grid, with ``evaluate(freq_hz)`` when a model is behind it.

    Attributes
    ----------
    freq_hz, open_loop : the grid [Hz] and ``Q`` on it, (n,) and (n, m, m)
    evaluate : callable or None, ``Q`` at further frequencies [Hz]
    q_at_infinity : (m, m) or None, ``Q(j inf)`` when known (an LTI's ``D``)
    """

    def __init__(self, freq_hz, open_loop, evaluate=None, q_at_infinity=None):
        self.freq_hz = np.asarray(freq_hz, dtype=float)
        self.open_loop = np.asarray(open_loop, dtype=complex)
        self.evaluate = evaluate
        self.q_at_infinity = q_at_infinity
        self._eigenvalues = None
        self.certificate = None  # set by _adaptive.resolved_source

    @property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of Q on the grid, (n_freq, m), computed once."""
        if self._eigenvalues is None:
            from loopsqueal.stability._small_eigvals import eigvals  # numba: imported when first needed

            self._eigenvalues = eigvals(self.open_loop)
        return self._eigenvalues

    @property
    def can_refine(self) -> bool:
        return self.evaluate is not None


def _band_select(f, band_hz):
    if band_hz is None:
        return f
    band = require_array("band_hz", band_hz, shape=(2,), nonnegative=True)
    sel = f[(f >= band[0]) & (f <= band[1])]
    if sel.size < 2:
        raise InputError(f"band_hz = {tuple(band)}: fewer than 2 frequencies of the data grid lie in it")
    return sel


def _grid(f_default, freq_hz, band_hz):
    if freq_hz is not None:
        return np.sort(require_array("freq_hz", freq_hz, ndim=1, positive=True))
    return f_default(band_hz)


def loop_grid_hz(loop, band_hz=None) -> np.ndarray:
    """The frequencies [Hz] :func:`as_source` evaluates a loop on, without evaluating it.

    Parameters
    ----------
    loop : SquealLoop
        The loop.
    band_hz : (float, float), optional
        Band [Hz]; default the tool's band.

    Returns
    -------
    numpy.ndarray
        The loop's data grid within the band, else its mode-aware grid [Hz], ascending.
    """
    data = loop.data_grid_hz
    if data is not None:
        return _band_select(data, band_hz)
    return mode_aware_grid(loop, band_hz)


def as_source(system, freq_hz=None, band_hz=None) -> OpenLoopSource:
    """Return an :class:`OpenLoopSource` for any ``system`` of the stability functions (module docstring)."""
    if isinstance(system, OpenLoopSource):
        return system
    if is_loop(system):
        data = system.data_grid_hz
        if data is not None:
            f = _band_select(data, band_hz) if freq_hz is None else np.sort(np.asarray(freq_hz, float))
            return OpenLoopSource(f, system.open_loop(f))
        f = _grid(lambda b: mode_aware_grid(system, b), freq_hz, band_hz)
        return OpenLoopSource(f, system.open_loop(f), system.open_loop)
    if isinstance(system, tuple) and len(system) == 2:
        f = require_array("freq_hz", system[0], ndim=1, nonnegative=True)
        q = np.asarray(system[1], dtype=complex)
        if q.ndim != 3 or q.shape[0] != f.size or q.shape[1] != q.shape[2]:
            raise InputError(f"open loop has shape {q.shape}: expected ({f.size}, m, m)")
        order = np.argsort(f)
        return OpenLoopSource(f[order], q[order])
    if hasattr(system, "open_loop") and hasattr(system, "freq_hz"):
        return OpenLoopSource(system.freq_hz, system.open_loop)
    frd = as_frd_open_loop(system)
    if frd is not None:
        f_all = np.asarray(frd.omega, dtype=float) / (2.0 * np.pi)
        data = np.moveaxis(np.asarray(frd.frdata, dtype=complex), -1, 0)
        if freq_hz is not None:
            raise InputError("freq_hz: an FRD open loop is evaluated on its own grid only (omit freq_hz)")
        keep = f_all >= 0
        f, data = f_all[keep], data[keep]
        sel = np.isin(f, _band_select(f, band_hz))
        return OpenLoopSource(f[sel], data[sel])
    q = as_lti_open_loop(system)
    block = StateSpaceBlock(q)

    def default(band):
        f_r, z_r = pole_resonances(block.poles())
        return resonance_grid(f_r, z_r, band)

    f = _grid(default, freq_hz, band_hz)
    f = np.maximum(f, MIN_FREQ_HZ) if f.size and f[0] <= 0 else f
    return OpenLoopSource(f, block.mobility(f), block.mobility, np.asarray(q.D, dtype=float))


def open_loop_evaluator(system):
    """``Q`` at any frequencies [Hz] for a model (a loop without frequency data, an LTI), else None."""
    if isinstance(system, OpenLoopSource):
        return system.evaluate
    if is_loop(system):
        return None if system.data_grid_hz is not None else system.open_loop
    if isinstance(system, tuple) or hasattr(system, "schur_mobility") or as_frd_open_loop(system) is not None:
        return None
    return StateSpaceBlock(as_lti_open_loop(system)).mobility
