"""Friction laws: the coefficient that bounds the tangential traction as a function of creepage.

* :class:`CoulombFriction` -- a constant coefficient ``mu0``.
* :class:`FallingFriction` -- Huang's heuristic falling friction (thesis eq. 5.1 / 6.73, after Kraft)::

      mu(gamma) = mu0 * tau(gamma),   tau(gamma) = 1 - lambda * exp(-kappa / |gamma|),

  with the falling ratio ``lambda`` in [0, 1) (eq. 5.2: ``mu -> mu0 (1 - lambda)`` at large creepage)
  and the saturation coefficient ``kappa >= 0``. ``lambda = 0`` or ``kappa = 0`` means no falling,
  and ``tau(0) = 1`` (finite, not NaN).
* :class:`PerStateFallingFriction` -- Huang's law with one ``(lambda, kappa)`` per contact of a batch,
  so that many contacts go through one FASTSIM call (the studies' batched linearisation,
  :mod:`loopsqueal.contact.registry`).

Which creepage drives ``tau``
-----------------------------
Section 6.6.1 says large longitudinal or spin creepage "attenuates or even eliminates" the lateral
falling zone. That fits ``gamma`` = the combined creepage magnitude (CONVENTIONS.md), the default
reading here::

    gamma_c = sqrt(gamma1^2 + gamma2^2 + (c gamma6)^2),   c = sqrt(a b),

where the spin (1/m) enters through the spin slip at the contact's mean semi-axis ``c``. The
alternative reading ("per-direction") scales each component by ``tau`` of its own creepage (see
:mod:`loopsqueal.contact.creep_force`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loopsqueal.validation import (
    InputError,
    require_array,
    require_in_range,
    require_nonnegative,
    require_positive,
)

__all__ = [
    "CoulombFriction",
    "FallingFriction",
    "PerStateFallingFriction",
    "FALLING_CREEPAGE_READINGS",
    "combined_creepage",
    "falling_factor",
]

FALLING_CREEPAGE_READINGS = ("combined", "per-direction")


def combined_creepage(creepage, mean_semi_axis_m) -> np.ndarray:
    """Return ``sqrt(gamma1^2 + gamma2^2 + (c gamma6)^2)`` for creepage rows ``(..., 3)``.

    Parameters
    ----------
    creepage : array_like, shape (..., 3)
        ``[gamma1 (-), gamma2 (-), gamma6 (1/m)]``.
    mean_semi_axis_m : float or array_like
        ``c = sqrt(a b)`` [m], broadcast against ``creepage[..., 0]``.

    Returns
    -------
    numpy.ndarray, shape (...)
        The combined creepage [-].
    """
    gam = np.asarray(creepage, dtype=float)
    c = np.asarray(mean_semi_axis_m, dtype=float)
    return np.sqrt(gam[..., 0] ** 2 + gam[..., 1] ** 2 + (c * gam[..., 2]) ** 2)


def falling_factor(magnitude, falling_ratio, saturation) -> np.ndarray:
    """Return ``1 - lambda exp(-kappa / |gamma|)`` (1 at 0): :meth:`FallingFriction.tau`'s formula.

    The parameters broadcast against the magnitudes, so contacts of different laws are evaluated at
    once (the time domain's :mod:`~loopsqueal.timedomain.surface_stack`).

    Parameters
    ----------
    magnitude : numpy.ndarray
        Creepage magnitudes ``|gamma|`` >= 0 [-] (not checked: the callers pass absolute values).
    falling_ratio, saturation : float or numpy.ndarray
        lambda [-] and kappa [-], broadcast against ``magnitude``.

    Returns
    -------
    numpy.ndarray
        The factor [-], the broadcast shape.
    """
    g = magnitude
    # no division by zero to silence: g = 0 divides 1 (this runs at every time step of a simulation)
    expo = np.exp(-saturation / np.where(g > 0.0, g, 1.0))
    return 1.0 - falling_ratio * np.where(g > 0.0, expo, 0.0)


@dataclass(frozen=True)
class CoulombFriction:
    """Constant friction coefficient.

    Parameters
    ----------
    mu0 : float
        Coulomb coefficient (-), > 0.
    """

    mu0: float

    def __post_init__(self):
        if require_nonnegative("mu0", self.mu0) == 0.0:
            raise InputError(f"mu0 = {self.mu0!r}: expected a value > 0")

    falling_ratio = 0.0
    saturation = 0.0
    falls = False

    def tau(self, gamma) -> np.ndarray:
        """Return the falling factor, identically 1.

        Parameters
        ----------
        gamma : array_like
            Creepage magnitude(s) [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        return np.ones_like(require_array("gamma", gamma))

    def dtau(self, gamma) -> np.ndarray:
        """Return ``d tau / d|gamma|``, identically 0.

        Parameters
        ----------
        gamma : array_like
            Creepage magnitude(s) [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        return np.zeros_like(require_array("gamma", gamma))

    def coefficient(self, gamma) -> np.ndarray:
        """Return the friction coefficient ``mu0`` at creepage magnitude(s) ``gamma`` (-).

        Parameters
        ----------
        gamma : array_like
            Creepage magnitude(s) [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        return self.mu0 * self.tau(gamma)


@dataclass(frozen=True)
class FallingFriction:
    """Huang's falling friction ``mu0 * (1 - lambda exp(-kappa/|gamma|))`` (thesis eq. 5.1).

    Parameters
    ----------
    mu0 : float
        Static (Coulomb) coefficient (-), > 0.
    falling_ratio : float
        lambda in [0, 1): relative drop of the coefficient at large creepage (eq. 5.2).
    saturation : float
        kappa >= 0: the creepage scale of the fall (-).
    """

    mu0: float
    falling_ratio: float = 0.0
    saturation: float = 0.0

    def __post_init__(self):
        if require_nonnegative("mu0", self.mu0) == 0.0:
            raise InputError(f"mu0 = {self.mu0!r}: expected a value > 0")
        require_in_range("falling_ratio", self.falling_ratio, 0.0, 1.0, high_open=True)
        require_nonnegative("saturation", self.saturation)

    @property
    def falls(self) -> bool:
        """Whether the coefficient falls at all (lambda > 0 and kappa > 0)."""
        return self.falling_ratio > 0.0 and self.saturation > 0.0

    def tau(self, gamma) -> np.ndarray:
        """Return ``tau(gamma)`` for creepage magnitude(s) ``gamma`` (-); ``tau(0) = 1``.

        Parameters
        ----------
        gamma : array_like
            Creepage magnitude(s) [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        g = np.abs(require_array("gamma", gamma))
        if not self.falls:
            return np.ones_like(g)
        return falling_factor(g, self.falling_ratio, self.saturation)

    def dtau(self, gamma) -> np.ndarray:
        """Return ``d tau / d|gamma|``, ``-lambda kappa / gamma^2 exp(-kappa/|gamma|)`` (0 at 0).

        Parameters
        ----------
        gamma : array_like
            Creepage magnitude(s) [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        g = np.abs(require_array("gamma", gamma))
        if not self.falls:
            return np.zeros_like(g)
        safe = np.where(g > 0.0, g, 1.0)
        value = -self.falling_ratio * self.saturation / safe**2 * np.exp(-self.saturation / safe)
        return np.where(g > 0.0, value, 0.0)

    def coefficient(self, gamma) -> np.ndarray:
        """Return the friction coefficient ``mu0 * tau(gamma)`` (-).

        Parameters
        ----------
        gamma : array_like
            Creepage magnitude(s) [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        return self.mu0 * self.tau(gamma)


@dataclass(frozen=True)
class PerStateFallingFriction:
    """Huang's falling friction ``mu0 (1 - lambda exp(-kappa/|gamma|))`` with parameters per contact.

    Evaluated on ``m = k n`` states the parameters are repeated ``k`` times each: the stencil of
    :func:`~loopsqueal.contact.linearise_contacts` keeps each contact's states together.

    Parameters
    ----------
    mu0 : float
        Coulomb coefficient, shared by the batch (> 0): the FASTSIM models use it directly as the
        traction bound in the per-direction reading.
    falling_ratio, saturation : numpy.ndarray, shape (n,)
        Per-contact ``lambda`` in [0, 1) and ``kappa >= 0`` (thesis eq. 5.1).
    """

    mu0: float
    falling_ratio: np.ndarray
    saturation: np.ndarray

    def __post_init__(self):
        for name in ("falling_ratio", "saturation"):
            object.__setattr__(self, name, np.atleast_1d(np.asarray(getattr(self, name), dtype=float)))
        if self.falling_ratio.shape != self.saturation.shape:
            raise InputError("falling_ratio, saturation: expected one value per contact each")
        object.__setattr__(self, "mu0", require_positive("mu0", self.mu0))
        if np.any((self.falling_ratio < 0) | (self.falling_ratio >= 1)):
            raise InputError("falling_ratio: expected values in [0, 1)")
        if np.any(self.saturation < 0):
            raise InputError("saturation: expected values >= 0")

    def _expand(self, values: np.ndarray, rows: int) -> np.ndarray:
        n = self.falling_ratio.size
        if rows % n:
            raise InputError(f"{rows} states for {n} contacts: expected a whole number of states each")
        return np.repeat(values, rows // n)

    def tau(self, gamma) -> np.ndarray:
        """Return ``tau`` of creepage magnitudes ``gamma`` (m,) or (m, 3), each row with its contact's
        ``lambda, kappa``.

        Parameters
        ----------
        gamma : array_like, shape (m,) or (m, 3)
            Creepage magnitudes [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        g = np.abs(np.asarray(gamma, dtype=float))
        lam = self._expand(self.falling_ratio, g.shape[0])
        kap = self._expand(self.saturation, g.shape[0])
        if g.ndim == 2:
            lam, kap = lam[:, None], kap[:, None]
        return falling_factor(g, lam, kap)

    def coefficient(self, gamma) -> np.ndarray:
        """Return ``mu0 tau(gamma)`` (-), rows as :meth:`tau`.

        Parameters
        ----------
        gamma : array_like, shape (m,) or (m, 3)
            Creepage magnitudes [-].

        Returns
        -------
        numpy.ndarray
            Same shape as ``gamma``.
        """
        return self.mu0 * self.tau(gamma)
