"""Input checks shared by every layer.

Every public function of loopsqueal validates what it is given and refuses bad input with an
:class:`InputError` whose message names the field, the value received and what was expected.
Nothing is coerced silently: a value of the wrong shape, a NaN or an out-of-range number is an
error, never clipped.

This module sits below every other layer (it imports nothing from loopsqueal).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = [
    "InputError",
    "RunFailed",
    "require_finite",
    "require_positive",
    "require_nonnegative",
    "require_in_range",
    "require_array",
    "require_choice",
    "require_per_item",
    "require_plain_numbers",
    "resolve_data_file",
    "read_text_file",
    "json_object_pairs",
]


class InputError(ValueError):
    """Bad input: the message names the field, the value and what was expected."""


class RunFailed(RuntimeError):
    """The work failed while running, not through its input (workers lost, a file not written).

    The message says what happened and what to do next; the command line exits with code 1.
    """


def _show(value) -> str:
    arr = np.asarray(value)
    if arr.ndim == 0:
        return repr(value.item() if hasattr(value, "item") else value)
    if arr.size <= 6:
        return np.array2string(arr, separator=", ")
    return f"array of shape {arr.shape}"


def _as_float(name: str, value) -> float:
    if isinstance(value, bool):
        raise InputError(f"{name} = {value!r}: expected a real number, got a boolean")
    if isinstance(value, str | bytes):
        raise InputError(f"{name} = {value!r}: expected a real number, got text")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r}: expected a real number") from None
    return out


def require_finite(name: str, value) -> float:
    """Return ``value`` as a float, refusing NaN, infinity and non-numbers.

    Parameters
    ----------
    name : str
        Field name used in error messages.
    value : float
        The value.

    Returns
    -------
    float
        The value, checked.
    """
    out = _as_float(name, value)
    if not math.isfinite(out):
        raise InputError(f"{name} = {value!r}: expected a finite number")
    return out


def require_positive(name: str, value) -> float:
    """Return ``value`` as a float, refusing anything not finite and > 0.

    Parameters
    ----------
    name : str
        Field name used in error messages.
    value : float
        The value.

    Returns
    -------
    float
        The value, checked.
    """
    out = require_finite(name, value)
    if out <= 0.0:
        raise InputError(f"{name} = {value!r}: expected a value > 0")
    return out


def require_nonnegative(name: str, value) -> float:
    """Return ``value`` as a float, refusing anything not finite and >= 0.

    Parameters
    ----------
    name : str
        Field name used in error messages.
    value : float
        The value.

    Returns
    -------
    float
        The value, checked.
    """
    out = require_finite(name, value)
    if out < 0.0:
        raise InputError(f"{name} = {value!r}: expected a value >= 0")
    return out


def require_in_range(
    name: str, value, low: float, high: float, *, low_open: bool = False, high_open: bool = False
) -> float:
    """Return ``value`` as a float inside ``[low, high]`` (ends open as asked).

    Parameters
    ----------
    name : str
        Field name used in error messages.
    value : float
        The value.
    low, high : float
        The range.
    low_open, high_open : bool
        Whether each end is excluded.

    Returns
    -------
    float
        The value, checked.
    """
    out = require_finite(name, value)
    below = out <= low if low_open else out < low
    above = out >= high if high_open else out > high
    if below or above:
        lo = "(" if low_open else "["
        hi = ")" if high_open else "]"
        raise InputError(f"{name} = {value!r}: expected a value in {lo}{low}, {high}{hi}")
    return out


def _row_lengths(value) -> str | None:
    """Describe the first level of nested lists whose rows differ in length, or None if rectangular."""
    level = [value]
    depth = 0
    while level:
        if not all(isinstance(v, list | tuple | np.ndarray) for v in level):
            if any(isinstance(v, list | tuple | np.ndarray) for v in level):
                return f"a mix of numbers and lists at nesting level {depth}"
            return None
        lengths = [len(v) for v in level]
        if len(set(lengths)) > 1:
            shown = lengths if len(lengths) <= 8 else [*lengths[:8], "..."]
            where = "rows" if depth == 1 else f"lists at nesting level {depth}"
            return f"{where} of uneven length ({', '.join(map(str, shown))})"
        level = [x for v in level for x in v]
        depth += 1
    return None


def require_array(
    name: str,
    value,
    *,
    shape: Sequence[int | None] | None = None,
    ndim: int | None = None,
    finite: bool = True,
    positive: bool = False,
    nonnegative: bool = False,
    dtype=float,
) -> np.ndarray:
    """Return ``value`` as an array after checking its shape and values.

    Parameters
    ----------
    name : str
        Field name used in error messages.
    shape : sequence of int or None, optional
        Expected shape; ``None`` entries accept any length along that axis.
    ndim : int, optional
        Expected number of dimensions (when ``shape`` is not given).
    finite, positive, nonnegative : bool
        Value checks applied element-wise.
    value : array_like
        The value.
    dtype : type
        numpy dtype of the result.

    Returns
    -------
    numpy.ndarray
        The checked array.
    """
    if not isinstance(value, np.ndarray):
        uneven = _row_lengths(value) if isinstance(value, list | tuple) else None
        if uneven is not None:
            want = ""
            if shape is not None:
                want = " of shape (" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
            raise InputError(f"{name} has {uneven}: expected a rectangular array{want}")
    try:
        raw = np.asarray(value) if not isinstance(value, np.ndarray) else value
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r:.80}: expected a rectangular array of numbers") from None
    if raw.dtype.kind in "USb" or (
        raw.dtype.kind == "O" and any(isinstance(v, str | bytes | bool) for v in raw.flat)
    ):
        raise InputError(f"{name} = {_show(value)}: expected numbers, got text or booleans")
    try:
        arr = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {_show(value)}: expected numbers") from None
    if shape is not None:
        ok = arr.ndim == len(shape) and all(
            s is None or s == n for s, n in zip(shape, arr.shape, strict=False)
        )
        if not ok:
            want = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
            raise InputError(f"{name} has shape {arr.shape}: expected shape {want}")
    elif ndim is not None and arr.ndim != ndim:
        raise InputError(f"{name} has {arr.ndim} dimension(s) (shape {arr.shape}): expected {ndim}")
    # the checks run on every call of the numerical hot paths (a study evaluates its loop ~20 times per
    # case, the time domain its contact law twice per step): array methods, without the dispatch of
    # the module functions
    if finite and not np.isfinite(arr).all():
        raise InputError(f"{name} = {_show(value)}: expected finite numbers (no NaN or infinity)")
    if positive and not (arr > 0).all():
        raise InputError(f"{name} = {_show(value)}: expected every entry > 0")
    if nonnegative and not (arr >= 0).all():
        raise InputError(f"{name} = {_show(value)}: expected every entry >= 0")
    return arr


def require_choice(name: str, value, choices: Sequence[str]) -> str:
    """Return ``value`` if it is one of ``choices``.

    Parameters
    ----------
    name : str
        Field name used in error messages.
    value : str
        The value.
    choices : sequence of str
        The accepted values.

    Returns
    -------
    str
        ``value``.
    """
    if value not in choices:
        raise InputError(f"{name} = {value!r}: expected one of {', '.join(map(repr, choices))}")
    return value


def require_per_item(
    name: str, value, n: int, *, positive: bool = False, nonnegative: bool = False, item: str = "state"
) -> np.ndarray:
    """Return ``value`` broadcast to shape ``(n,)``: a scalar, or exactly one value per item.

    Parameters
    ----------
    name : str
        Field name used in error messages.
    n : int
        Number of items (states, contacts, cases).
    positive, nonnegative : bool
        Value checks applied element-wise.
    item : str
        What one entry belongs to, for the error message.
    value : float or array_like
        A scalar or one value per item.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The values.
    """
    arr = require_array(name, value, positive=positive, nonnegative=nonnegative)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape[0] not in (1, n)):
        raise InputError(f"{name} has shape {arr.shape}: expected a scalar or one value per {item} ({n})")
    return np.broadcast_to(arr, (n,)).astype(float)


def require_plain_numbers(name: str, value) -> None:
    """Refuse anything but (nested lists of) plain numbers, as read from JSON or TOML.

    numpy would quietly turn ``"900"`` or ``true`` into a number; a file field that holds text,
    a boolean or a null is an error naming the field and the offending item.

    Parameters
    ----------
    name : str
        Field name used in error messages.
    value : object
        The value read from the file.
    """
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, list | tuple):
            stack.extend(item)
        elif isinstance(item, bool) or not isinstance(item, int | float):
            raise InputError(f"{name} contains {item!r}: expected numbers only")


def resolve_data_file(
    what: str, path_or_name, folder: Path, names: Sequence[str], suffix: str = ".toml"
) -> Path:
    """Return the file a user named: an existing path, or a bundled file ``folder/NAME{suffix}``.

    Parameters
    ----------
    what : str
        What the file holds ("case", "track"), for the error message.
    path_or_name : str or path-like
        A file path, or the bare name of a bundled file.
    folder : Path
        Folder of the bundled files.
    names : sequence of str
        The bundled names, listed in the error message.
    suffix : str
        Suffix of the bundled files.

    Returns
    -------
    pathlib.Path
        The file.
    """
    if not isinstance(path_or_name, str | Path):
        raise InputError(f"{what} = {path_or_name!r}: expected a file path or a bundled {what} name")
    path = Path(path_or_name)
    if path.is_file():
        return path
    if path.is_dir():
        raise InputError(f"{what} = {str(path_or_name)!r}: is a directory: expected a {suffix} file")
    bundled = Path(folder) / f"{path_or_name}{suffix}"
    if isinstance(path_or_name, str) and path.suffix == "" and bundled.is_file():
        return bundled
    raise InputError(
        f"{what} = {str(path_or_name)!r}: no such file, and not a bundled {what} "
        f"(expected a {suffix} path or one of {', '.join(map(repr, names))})"
    )


_BOMS = {
    b"\xef\xbb\xbf": "UTF-8",
    b"\xff\xfe": "UTF-16",
    b"\xfe\xff": "UTF-16",
}


def read_text_file(path, what: str = "file") -> str:
    """Return the UTF-8 text of ``path``, refusing what a user could mistake for a readable file.

    A directory, a file that cannot be read, a byte-order mark (some editors save one; TOML and JSON
    readers take it for text) and bytes that are not UTF-8 each raise an :class:`InputError` naming
    the file and what was expected.

    Parameters
    ----------
    path : str or path-like
        The file.
    what : str
        What the file holds, for the error message.

    Returns
    -------
    str
        The text.
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path}: is a directory: expected a {what}")
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file: expected a {what}") from None
    except OSError as exc:
        raise InputError(
            f"{path}: cannot be read ({exc.strerror or exc}): expected a readable {what}"
        ) from None
    for bom, enc in _BOMS.items():
        if data.startswith(bom):
            raise InputError(
                f"{path}: starts with a {enc} byte-order mark (BOM): expected plain UTF-8 without a BOM "
                "(save the file again as 'UTF-8', not 'UTF-8 with BOM')"
            )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"{path}: byte {exc.start} ({data[exc.start : exc.start + 1]!r}) is not UTF-8: "
            "expected UTF-8 text"
        ) from None


def json_object_pairs(pairs):
    """``object_pairs_hook`` for :func:`json.loads` that refuses a key given twice in one object.

    Python's JSON reader keeps the last of duplicate keys silently; a file with ``"freq_hz"`` twice
    is ambiguous and is an error naming the key.

    Parameters
    ----------
    pairs : list of (str, object)
        The key-value pairs of one JSON object.

    Returns
    -------
    dict
        The object.
    """
    out = {}
    for key, value in pairs:
        if key in out:
            raise InputError(f"key {key!r} appears twice in one object: expected each key once")
        out[key] = value
    return out
