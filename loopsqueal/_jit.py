"""Internal: numba's ``njit`` with its on-disk cache wherever a cache directory is writable.

numba caches compiled code beside the module or, where that is read-only, in the user's cache
directory; where neither can be written its ``cache=True`` raises at decoration. The compiled helpers
(:mod:`loopsqueal.stability._small_eigvals`, :mod:`loopsqueal.stability._small_assignment`) then
compile at first use in every process instead of failing.
"""

from __future__ import annotations

from numba import njit

__all__ = ["cached_njit"]


def cached_njit(fn):
    """``numba.njit(fn)``, cached on disk where a cache directory is writable.

    Parameters
    ----------
    fn : callable
        A function numba can compile in nopython mode.

    Returns
    -------
    numba dispatcher
        The compiled function (compiled at its first call, or loaded from the cache).
    """
    try:
        return njit(cache=True)(fn)
    except RuntimeError:  # "cannot cache function ...: no locator available for file ..."
        return njit(cache=False)(fn)
