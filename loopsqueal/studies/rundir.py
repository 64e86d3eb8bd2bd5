"""A study's output directory: one run at a time (a lock naming its holder), and what it already holds.

The lock is ``DIR/.loopsqueal.lock``: a file holding the PID, host and start time of the run, locked
with ``flock`` while the run lives. The kernel releases a ``flock`` when its process dies however it
dies (SIGKILL included), so a lock file left by a dead run is found free and taken over, with a
notice; a live run's lock is refused with its PID and host. Where ``flock`` is not available (some
network file systems) the PID is checked instead: a lock of a process that no longer exists on this
host is stale. The lock file is removed when the run ends.

:func:`directory_state` says what ``DIR`` holds for a run with given attributes: nothing,
finished parts of that run, its complete ``results.nc``, or something else (a foreign directory).
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import socket
import time
from pathlib import Path

from loopsqueal.validation import InputError

__all__ = ["LOCK_NAME", "run_lock", "lock_holder", "directory_state", "forget_inherited_locks", "RUN_FILES"]

LOCK_NAME = ".loopsqueal.lock"
#: What a run writes into its directory (besides the lock).
RUN_FILES = ("results.nc", "summary.json", "occurrence.png", "parts")

_log = logging.getLogger("loopsqueal")
_HELD: dict = {}  # resolved directory -> [fd, depth] of the locks this process holds


def forget_inherited_locks() -> None:
    """In a process forked from a run: close its copies of the run's lock descriptors.

    ``flock`` locks belong to the open file description, which a fork shares: closing the child's
    copy leaves the parent's lock held, and the child no longer keeps it alive after the parent
    lets go (the local study workers call this as they start).

    Returns
    -------
    None
    """
    for fd, _depth in _HELD.values():
        with contextlib.suppress(OSError):
            os.close(fd)
    _HELD.clear()


def _proc_start(pid: int):
    """Start time of process ``pid`` (clock ticks since boot, Linux), or None where unknown."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read().decode(errors="replace")
        return int(stat.rsplit(")", 1)[1].split()[19])
    except (OSError, ValueError, IndexError):
        return None


def _alive(pid: int, start) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    now = _proc_start(pid)
    return start is None or now is None or now == start  # a reused PID has another start time


def _me() -> dict:
    return {
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "proc_start": _proc_start(os.getpid()),
        "started": time.strftime("%Y-%m-%d %H:%M:%S"),
    }


def lock_holder(out_dir) -> dict | None:
    """The holder recorded in ``out_dir``'s lock file (``pid``, ``host``, ``started``), or None.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The run's output directory.

    Returns
    -------
    dict or None
        The lock file's JSON object; None when there is no readable lock file.
    """
    try:
        text = (Path(out_dir) / LOCK_NAME).read_text(encoding="utf-8")
        info = json.loads(text)
        return info if isinstance(info, dict) else None
    except (OSError, ValueError):
        return None


def _describe(info: dict | None) -> str:
    if not info:
        return "a run whose lock file cannot be read"
    return f"PID {info.get('pid')} on host {info.get('host')!r}, started {info.get('started')}"


def _refuse(out: Path, info) -> InputError:
    return InputError(
        f"--out {str(out)!r}: another run uses this directory ({_describe(info)}; lock file "
        f"{out / LOCK_NAME}): wait for it to finish, stop it, or choose another --out"
    )


def _acquire_flock(out: Path, path: Path):
    import fcntl

    for _ in range(10):
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise _refuse(out, lock_holder(out)) from None
        except OSError:
            os.close(fd)
            raise
        try:
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fd
        os.close(fd)  # the holder removed the file as we opened it: try the new one
    raise _refuse(out, lock_holder(out))


def _acquire_pidfile(out: Path, path: Path):
    """Fallback without ``flock``: exclusive creation, a dead holder's file replaced."""
    for _ in range(10):
        try:
            return os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            info = lock_holder(out)
            if info and info.get("host") == socket.gethostname() and isinstance(info.get("pid"), int):
                if not _alive(info["pid"], info.get("proc_start")):
                    with contextlib.suppress(FileNotFoundError):
                        path.unlink()
                    continue
            raise _refuse(out, info) from None
    raise _refuse(out, lock_holder(out))


@contextlib.contextmanager
def run_lock(out_dir):
    """Hold the lock of ``out_dir`` (created if missing) inside the block; re-entrant in one process.

    Directories it created are removed again at the end if they are still empty.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The run's output directory.

    Raises
    ------
    InputError
        Another live run holds it (the message names its PID and host).
    """
    out = Path(out_dir)
    created = [d for d in (out, *out.parents) if not d.exists()]
    out.mkdir(parents=True, exist_ok=True)
    key = out.resolve()
    if key in _HELD:
        _HELD[key][1] += 1
        try:
            yield
        finally:
            _HELD[key][1] -= 1
        return
    path = out / LOCK_NAME
    try:
        fd = _acquire_flock(out, path)
    except InputError:
        raise
    except (ImportError, OSError):
        fd = _acquire_pidfile(out, path)
    previous = None
    with contextlib.suppress(OSError, ValueError):
        raw = os.pread(fd, 65536, 0)
        previous = json.loads(raw.decode()) if raw.strip() else None
    if isinstance(previous, dict) and previous.get("pid") != os.getpid():
        _log.warning("%s: took over the stale lock of a run that is gone (%s)", out, _describe(previous))
    payload = (json.dumps(_me()) + "\n").encode()
    os.ftruncate(fd, 0)
    os.pwrite(fd, payload, 0)
    _HELD[key] = [fd, 1]
    try:
        yield
    finally:
        del _HELD[key]
        with contextlib.suppress(OSError):
            path.unlink()  # while still locked: a waiting run re-checks the inode
        os.close(fd)
        for d in created:  # a refused or failed run leaves no empty directory behind
            with contextlib.suppress(OSError):
                d.rmdir()


def directory_state(out_dir, attrs: dict, keys=("case_digest", "seed", "n_cases", "chunk_size", "criteria")):
    """What ``out_dir`` holds for a run with ``attrs``.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The run's output directory.
    attrs : dict
        The run's identifying attributes (case digest, seed, number of cases, ...).
    keys : sequence of str
        The attributes compared with those stored in ``results.nc`` and the parts.

    Returns
    -------
    (state, detail)
        ``"empty"`` (missing, or nothing of a run in it), ``"complete"`` (its ``results.nc`` is this
        run's), ``"parts"`` (finished parts, none of another run checked here), ``"foreign"``
        (``results.nc`` of another run; ``detail`` says which attribute differs), ``"other"``
        (files that are no run's output: ``detail`` lists a few).
    """
    out = Path(out_dir)
    if not out.is_dir():
        return "empty", None
    results = out / "results.nc"
    if results.is_file():
        import xarray as xr

        try:
            with xr.open_dataset(results, engine="scipy") as ds:
                have = {k: (v.item() if hasattr(v, "item") else v) for k, v in ds.attrs.items()}
        except Exception as exc:  # noqa: BLE001 - any unreadable file is reported, not raised
            return "foreign", f"{results} cannot be read ({type(exc).__name__})"
        for k in keys:
            if str(have.get(k)) != str(attrs[k]):
                return (
                    "foreign",
                    f"{results} is of another run ({k} = {have.get(k)!r}, this run {attrs[k]!r})",
                )
        return "complete", results
    parts = out / "parts"
    if parts.is_dir() and any(parts.glob("part_*.nc")):
        return "parts", parts
    others = sorted(p.name for p in out.iterdir() if p.name not in (*RUN_FILES, LOCK_NAME))
    if others:
        return "other", others[:5]
    return "empty", None
