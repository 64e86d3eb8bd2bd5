"""The time-domain set-up of a case cached on disk, keyed by its inputs: a second run starts at once.

Setting up a case (:func:`~loopsqueal.timedomain.setup.setup_from_case`) fits the track at the contact
points (a passive rational model: vector fitting and passivity enforcement) and tabulates FASTSIM on
a smooth surface per contact; for the Sirio two-contact case that is most of a short simulation's
wall time. Both depend only on the case's inputs, so the finished :class:`SimulationSetup` is stored
(pickled) under a key that is the SHA-256 of

* the deterministic case dictionary (the drawn sample of an uncertain case, or the file's tables), as
  canonical JSON;
* the wheel's modal data at the contact points and the rail model (the data files the case names are
  read, so editing a modal or track file changes the key);
* the set-up options (fit band, fit order, surface nodes);
* the source code of the package (every ``loopsqueal/**/*.py``): a change of the code is a miss, never
  a stale set-up.

The cache directory is ``$LOOPSQUEAL_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/loopsqueal`` (default
``~/.cache/loopsqueal``), sub-directory ``timedomain``. Writers are safe against each other: an entry
is written to a temporary file in that directory and renamed over its name (atomic on POSIX), so a
reader sees a whole entry or none; an entry that cannot be read (truncated by a full disk, another
version of Python) is recomputed and rewritten. The :data:`MAX_ENTRIES` most recently used entries
are kept; writing one removes the others. Pickle runs code when it loads: the cache belongs to
the user, and the module reads only files it or the same user wrote there.

Why not a library (joblib.Memory, diskcache): the key must include the content of the case's data
files and of the package, which those derive from function arguments only; the store is a few lines.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import pickle
import tomllib
from pathlib import Path

import numpy as np

from loopsqueal._files import atomic_path
from loopsqueal.timedomain.friction_surface import DEFAULT_NODES
from loopsqueal.timedomain.setup import setup_from_case

__all__ = ["CACHE_ENV", "MAX_ENTRIES", "cache_dir", "setup_key", "cached_setup_from_case"]

#: Environment variable naming the cache directory (overrides ``$XDG_CACHE_HOME/loopsqueal``).
CACHE_ENV = "LOOPSQUEAL_CACHE_DIR"
#: Bumped when the stored format changes.
_FORMAT = 1
#: Entries kept: writing one removes the least recently used beyond this many (a Sirio two-contact
#: set-up is ~12 MB, and every other version of the code or case leaves one that no key reaches again).
MAX_ENTRIES = 32
_SOURCE_DIGEST: str | None = None


def cache_dir() -> Path:
    """The set-up cache directory (module docstring); not created here.

    Returns
    -------
    pathlib.Path
        ``$LOOPSQUEAL_CACHE_DIR/timedomain``, else ``$XDG_CACHE_HOME/loopsqueal/timedomain`` (default
        ``~/.cache``).
    """
    root = os.environ.get(CACHE_ENV)
    if not root:
        xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        root = str(Path(xdg) / "loopsqueal")
    return Path(root) / "timedomain"


def _source_digest() -> str:
    """SHA-256 of the package's Python sources (computed once per process)."""
    global _SOURCE_DIGEST
    if _SOURCE_DIGEST is None:
        pkg = Path(__file__).resolve().parents[1]
        h = hashlib.sha256()
        for path in sorted(pkg.rglob("*.py")):
            h.update(str(path.relative_to(pkg)).encode())
            h.update(path.read_bytes())
        _SOURCE_DIGEST = h.hexdigest()
    return _SOURCE_DIGEST


def _default(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    return repr(obj)


def setup_key(case, raw, *, fit_band_hz=None, n_pairs=None, surface_nodes=DEFAULT_NODES) -> str:
    """Return the cache key (hex SHA-256) of the set-up of ``case`` (module docstring).

    Parameters
    ----------
    case : SquealCase
        The parsed case (its loop gives the wheel at the contacts, ``case.rail`` the rail model).
    raw : dict or None
        The deterministic case dictionary ``case`` was parsed from; None: the case file's tables.
    fit_band_hz, n_pairs, surface_nodes
        The options of :func:`~loopsqueal.timedomain.setup.setup_from_case`.

    Returns
    -------
    str
        64 hexadecimal digits over the package sources, the case dictionary, the wheel's modal data, the
        rail model and these options: equal keys mean the same set-up.
    """
    if raw is None:
        raw = tomllib.loads(Path(case.path).read_text(encoding="utf-8"))
    h = hashlib.sha256()
    h.update(f"loopsqueal-timedomain-setup {_FORMAT}\n".encode())
    h.update(_source_digest().encode())
    h.update(json.dumps(raw, sort_keys=True, default=_default).encode())
    wheel = case.loop().wheel
    for name in ("freq_hz", "damping_ratio", "shapes"):
        value = getattr(wheel, name, None)
        if value is not None:
            h.update(name.encode())
            h.update(np.ascontiguousarray(value, dtype=float).tobytes())
    h.update(repr(case.rail).encode())  # frozen dataclasses of numbers: the repr is the whole model
    options = {"fit_band_hz": fit_band_hz, "n_pairs": n_pairs, "surface_nodes": surface_nodes}
    h.update(json.dumps(options, sort_keys=True, default=_default).encode())
    return h.hexdigest()


def cached_setup_from_case(
    case, raw, *, fit_band_hz=None, n_pairs=None, surface_nodes=DEFAULT_NODES, use_cache: bool = True
):
    """:func:`~loopsqueal.timedomain.setup.setup_from_case`, read from the cache when it holds it.

    Parameters
    ----------
    case, raw, fit_band_hz, n_pairs, surface_nodes
        As :func:`setup_key`.
    use_cache : bool
        False: set up afresh and leave the cache alone.

    Returns
    -------
    setup : SimulationSetup
    hit : bool
        True when the set-up came from the cache.
    """
    options = {"fit_band_hz": fit_band_hz, "n_pairs": n_pairs, "surface_nodes": surface_nodes}
    if not use_cache:
        return setup_from_case(case, raw=raw, **options), False
    path = cache_dir() / f"{setup_key(case, raw, **options)}.pkl"
    if path.is_file():
        try:
            with open(path, "rb") as fh:
                setup = pickle.load(fh)
            with contextlib.suppress(OSError):
                os.utime(path)  # recently used: kept by the pruning below
            return setup, True
        except Exception:  # noqa: BLE001 -- a damaged entry is recomputed and rewritten
            pass
    setup = setup_from_case(case, raw=raw, **options)
    with contextlib.suppress(OSError):  # a read-only or full cache only costs the next run its set-up
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:
                pickle.dump(setup, fh, protocol=pickle.HIGHEST_PROTOCOL)
        _prune(path.parent)
    return setup, False


def _prune(directory: Path) -> None:
    """Remove the least recently used entries beyond :data:`MAX_ENTRIES` (by modification time, which a
    hit refreshes); an entry another process removes first is skipped."""
    keep = MAX_ENTRIES
    entries = []
    for p in directory.glob("*.pkl"):
        with contextlib.suppress(OSError):
            entries.append((p.stat().st_mtime, p))
    entries.sort(reverse=True)
    for _, p in entries[keep:]:
        with contextlib.suppress(OSError):
            p.unlink()
