"""Mobility of the linearised Hertz contact spring (thesis eqs 6.22-6.23, 7.20-7.23).

The contact zone is a massless spring of stiffness ``k_H`` in the normal direction (section 5.1.4, eq 6.15:
``f_3 = k_H d_3^c``), linearised about the nominal normal load. Its compression rate per normal force is
the mobility ``Y_33^c = j omega / k_H``; at a complex frequency ``s`` it is ``s / k_H``. It acts on the
normal DOF only (index 2 of a contact's ``[x, y, z, spin]``), and enters the sliding-velocity mobility as
``Y = Y^w + Y^r + Y^c`` (eq 6.25). The stiffness itself comes from the Hertz contact of each point.

The transfer function ``s / k_H`` is improper (a pure derivative): it has no state-space realisation, so
it is returned as a :class:`control.TransferFunction`; time-domain models use the stiffness relation
``f_3 = k_H d_3^c`` instead.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from loopsqueal.validation import InputError, require_array, require_positive

if TYPE_CHECKING:  # python-control is imported where it is used (a study's workers never need it)
    import control

__all__ = [
    "contact_spring_mobility",
    "contact_spring_mobility_array",
    "contact_spring_mobility_matrix",
]

_NORMAL = 2  # index of the normal DOF z in a contact's [x, y, z, spin]


def _complex_frequency(freq_hz, s) -> np.ndarray:
    if (freq_hz is None) == (s is None):
        raise InputError("give exactly one of freq_hz [Hz] or s [rad/s]")
    if freq_hz is not None:
        return 2j * np.pi * require_array("freq_hz", freq_hz, ndim=1)
    return require_array("s", s, ndim=1, dtype=complex)


def contact_spring_mobility(stiffness_n_per_m, *, name: str = "contact_spring") -> control.TransferFunction:
    """Return ``Y_33^c(s) = s / k_H`` as a SISO transfer function (eq 6.23).

    Parameters
    ----------
    stiffness_n_per_m : float
        Linearised Hertz contact stiffness ``k_H`` [N/m], > 0.
    name : str
        System name; the input is ``f_z`` (normal force [N]), the output ``v_z`` (compression rate [m/s]).

    Returns
    -------
    control.TransferFunction
        ``s / k_H`` [m/(N s)].
    """
    import control

    k = require_positive("stiffness_n_per_m", stiffness_n_per_m)
    return control.tf([1.0 / k, 0.0], [1.0], inputs=["f_z"], outputs=["v_z"], name=name)


def contact_spring_mobility_array(stiffness_n_per_m, *, freq_hz=None, s=None) -> np.ndarray:
    """Return ``j omega / k_H`` (or ``s / k_H``) on a frequency grid, shape (n_freq,) [m/(N s)].

    Parameters
    ----------
    stiffness_n_per_m : float
        Linearised Hertz contact stiffness ``k_H`` [N/m], > 0.
    freq_hz : array_like, shape (n_freq,), optional
        Frequencies [Hz].
    s : array_like, shape (n_freq,), optional
        Complex frequencies [rad/s], instead of ``freq_hz``.

    Returns
    -------
    numpy.ndarray, shape (n_freq,)
        The mobility [m/(N s)], complex.
    """
    k = require_positive("stiffness_n_per_m", stiffness_n_per_m)
    return _complex_frequency(freq_hz, s) / k


def contact_spring_mobility_matrix(stiffnesses_n_per_m, *, freq_hz=None, s=None) -> np.ndarray:
    """Return ``Y^c`` for stacked contacts, shape (n_freq, 4 n, 4 n): ``s / k_H,c`` on each normal DOF.

    Parameters
    ----------
    stiffnesses_n_per_m : array_like, shape (n_contacts,)
        Linearised Hertz stiffness of each contact [N/m], each > 0 (eqs 7.22-7.23).
    freq_hz, s : array_like, shape (n_freq,)
        Exactly one: frequencies [Hz] or complex frequencies [rad/s].

    Returns
    -------
    numpy.ndarray, shape (n_freq, 4 n, 4 n)
        ``Y^c``, complex.
    """
    k = require_array("stiffnesses_n_per_m", stiffnesses_n_per_m, ndim=1, positive=True)
    if k.size == 0:
        raise InputError("stiffnesses_n_per_m is empty: expected one stiffness per contact")
    sv = _complex_frequency(freq_hz, s)
    out = np.zeros((sv.size, 4 * k.size, 4 * k.size), dtype=complex)
    idx = 4 * np.arange(k.size) + _NORMAL
    out[:, idx, idx] = sv[:, None] / k[None, :]
    return out
