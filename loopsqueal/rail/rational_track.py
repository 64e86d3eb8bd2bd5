"""The rational model of a track's contact mobility: data, weights and the automatic order.

:func:`fit_track_contact_mobility` samples a track's contact mobility matrix (cross terms included)
around the analysis band and fits it with :func:`loopsqueal.rail.rational.fit_rational_mobility`
(relaxed vector fitting with common poles, passivity enforced and certified; see that module),
raising the order until the fit meets the error target.
"""

from __future__ import annotations

import warnings

import numpy as np

from loopsqueal.rail.rational import RationalMobility, fit_rational_mobility
from loopsqueal.validation import InputError, require_positive

__all__ = ["fit_track_contact_mobility"]

_AUTO_PAIRS = (12, 16, 20)


def fit_track_contact_mobility(
    track,
    offsets_m,
    angles_rad,
    band_hz,
    *,
    n_freq: int = 300,
    n_pairs: int | None = None,
    target_error: float = 0.02,
    extend: float = 1.5,
    **options,
) -> RationalMobility:
    """Fit the contact mobility of a track (cross terms included) over ``band_hz``.

    Parameters
    ----------
    track : Track
        Any object with ``contact_mobility(freq_hz, offsets_m, angles_rad)``.
    offsets_m : array_like, shape (n_c, 3)
        Rail contact positions [m] (see ``Track.contact_mobility``).
    angles_rad : array_like, shape (n_c,)
        Contact angles [rad].
    band_hz : (float, float)
        Fit band [Hz], ``0 < low < high``.
    n_freq : int
        Log-spaced data frequencies over ``band / 10 .. band * 10`` (weight 1 within ``band / extend ..
        band * extend``, 0.03 outside).
    n_pairs : int, optional
        Order; if omitted, 12, 16, 20 pairs are tried until the fit is passive with
        ``max_relative_error <= target_error`` over ``band_hz`` (else the best passive one, else the
        best, with a warning).
    extend : float
        Factor by which the data extends beyond the band on both sides (>= 1).
    target_error : float
        Wanted max relative error (-) for the automatic order.
    **options
        Passed to :func:`fit_rational_mobility`.
    """
    lo = require_positive("band_hz[0]", band_hz[0])
    hi = require_positive("band_hz[1]", band_hz[1])
    if hi <= lo:
        raise InputError(f"band_hz = {band_hz!r}: expected low < high")
    require_positive("target_error", target_error)
    ext = require_positive("extend", extend)
    if ext < 1.0:
        raise InputError(f"extend = {extend!r}: expected a factor >= 1")
    # full weight over band / extend .. band * extend; 3 % of it out to a decade beyond, which pins
    # the feed-through and the out-of-band poles without costing in-band accuracy
    f = np.geomspace(lo / 10.0, hi * 10.0, int(n_freq))
    inner = (f >= lo / ext) & (f <= hi * ext)
    options.setdefault("weights", np.where(inner, 1.0, 0.03))
    y = np.asarray(track.contact_mobility(f, offsets_m, angles_rad))
    options.setdefault("error_band_hz", (lo, hi))
    if n_pairs is not None:
        return fit_rational_mobility(f, y, n_pairs=n_pairs, **options)
    fits = []
    for k in _AUTO_PAIRS:
        fit = fit_rational_mobility(f, y, n_pairs=k, **options)
        if fit.max_relative_error <= target_error and fit.is_passive:
            return fit
        fits.append(fit)
    passive = [x for x in fits if x.is_passive]
    best = min(passive or fits, key=lambda x: x.max_relative_error)
    warnings.warn(
        f"rail fit: no order in {_AUTO_PAIRS} pairs is passive with max_relative_error <= {target_error}; "
        f"using {best.order} poles with error {best.max_relative_error:.4f}, passive {best.is_passive} "
        "(give n_pairs, or widen target_error)",
        stacklevel=2,
    )
    return best
