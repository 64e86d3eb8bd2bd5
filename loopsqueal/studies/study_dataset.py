"""A study's results as an xarray Dataset: the parts of finished chunks, their assembly, and the
variables that do not depend on the cases (the wheel's modes, the background mobility).

:mod:`loopsqueal.studies.montecarlo` runs the chunks and calls these; :mod:`.zarr_results` writes the
same variables chunk by chunk. The layout is that of :mod:`loopsqueal.studies.results`: one row per
instability found (``inst_*``), the drawn inputs per case, and the static variables.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from loopsqueal._files import atomic_path
from loopsqueal.studies.evaluate import ChunkResult, load_context
from loopsqueal.studies.results import CRITERION_NAMES, INSTABILITY_FIELDS
from loopsqueal.studies.uncertain import UncertainCase
from loopsqueal.validation import InputError

__all__ = [
    "RUN_KEYS",
    "part_dataset",
    "write_netcdf",
    "read_part",
    "background_mobility",
    "import_results_libraries",
    "assemble",
    "static_variables",
]

#: The attributes that say which run a part or a store belongs to (a resume refuses another run's).
RUN_KEYS = ("case_digest", "seed", "n_cases", "chunk_size", "criteria")


def part_dataset(res: ChunkResult, attrs: dict, input_names):
    """One finished chunk as a Dataset, the form of ``out_dir/parts/part_*.nc``.

    Parameters
    ----------
    res : ChunkResult
        The chunk's cases, drawn inputs, active contacts and instability rows.
    attrs : dict
        The run's attributes (:data:`RUN_KEYS` among them), stored with the part.
    input_names : sequence of str
        The names of the drawn inputs, in the order of ``res.inputs``' columns.

    Returns
    -------
    xarray.Dataset
        ``case_index``, ``inputs``, ``active_contacts``, ``inst_<field>`` and ``input_name``.
    """
    import xarray as xr

    data = {
        "case_index": (("case",), res.case_index.astype(np.int32)),
        "inputs": (("case", "input"), res.inputs),
        "active_contacts": (("case",), res.active_contacts.astype(np.int32)),
    }
    for k in INSTABILITY_FIELDS:
        v = res.rows[k]
        data[f"inst_{k}"] = (("instability",), v.astype(np.int32) if v.dtype.kind == "i" else v)
    data["input_name"] = (("input",), np.array(list(input_names), dtype=str))
    return xr.Dataset(data, attrs=attrs)


def write_netcdf(ds, path: Path) -> None:
    """Write ``ds`` to NetCDF at ``path`` through a temporary file renamed at the end (nothing
    half-written is ever at ``path``).

    Parameters
    ----------
    ds : xarray.Dataset
        The data.
    path : pathlib.Path
        The file to write.

    Returns
    -------
    None
    """
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="scipy")


def read_part(path: Path, attrs: dict) -> ChunkResult:
    """Read a part written by an earlier start of this run back (``--resume``).

    Parameters
    ----------
    path : pathlib.Path
        The part's file.
    attrs : dict
        This run's attributes; the part's :data:`RUN_KEYS` must equal them.

    Returns
    -------
    ChunkResult
        The chunk as it was computed.

    Raises
    ------
    InputError
        The part belongs to another run (its key, its value and this run's are named).
    """
    import xarray as xr

    with xr.open_dataset(path, engine="scipy") as ds:
        for key in RUN_KEYS:
            have = ds.attrs.get(key)
            have = have.item() if hasattr(have, "item") else have
            if str(have) != str(attrs[key]):
                raise InputError(
                    f"--resume: {path} belongs to another run ({key} = {have!r}, this run "
                    f"{attrs[key]!r}); use another --out directory or run without --resume"
                )
        rows = {k: np.asarray(ds[f"inst_{k}"].values) for k in INSTABILITY_FIELDS}
        return ChunkResult(
            np.asarray(ds["case_index"].values),
            np.asarray(ds["inputs"].values),
            np.asarray(ds["active_contacts"].values),
            rows,
        )


def background_mobility(case: UncertainCase, wheel_override):
    """The wheel mobility ``|Y^w|`` at the centre case's driving contact, lateral and normal (Figs 6.9, 7.8).

    The driving contact is the one with the largest falling ratio (the falling friction that can
    destabilise; the first contact when none falls).

    Parameters
    ----------
    case : UncertainCase
        The study's case.
    wheel_override : str or path-like or None
        A modal file replacing the case's wheel.

    Returns
    -------
    tuple
        ``(freq_hz, |Y_yy|, |Y_zz|, index)``: the mode-aware grid [Hz], the two magnitudes [m/(N s)]
        and the driving contact's index.
    """
    from loopsqueal.frames import ContactPoint
    from loopsqueal.stability import mode_aware_grid

    ctx = load_context(case, wheel_override)
    det = case.case_dict(case.centre())
    falls = [c["friction"].get("falling_ratio", 0.0) for c in det["contact"]]
    k = int(np.argmax(falls))
    c = det["contact"][k]
    point = ContactPoint.from_mm_deg(c["wheel_pos_mm"], c["angle_deg"], "c1")
    hi = ctx.band_hz[1] if ctx.band_hz else 1.2 * float(np.max(ctx.wheel.freq_hz))
    from loopsqueal.loop import build_loop
    from loopsqueal.studies.batch_contacts import build_contacts

    loop = build_loop(ctx.wheel, build_contacts([det], [det["loop"]["v0_m_s"]])[0], det["loop"]["v0_m_s"])
    f = mode_aware_grid(loop, (10.0, hi), points_per_mode=8)
    y = ctx.wheel.mobility(f, points=[point])
    return f, np.abs(y[:, 1, 1]), np.abs(y[:, 2, 2]), k


def import_results_libraries() -> None:
    """Import what the results are written with, now rather than when the last chunk is in.

    xarray's import and its first Dataset (which imports ``dask.array`` when Dask is installed) take
    ~0.7 s here; done while the workers compute the first chunks, that time is no longer added to
    the study's end (measured: issue 15's closing note).

    Returns
    -------
    None
    """
    import xarray as xr

    xr.Dataset({"x": (("a",), np.zeros(1))}, coords={"a": np.zeros(1, dtype=np.int32)})


def assemble(case: UncertainCase, parts: list, attrs: dict, wheel_override):
    """The study's Dataset from its finished chunks, in case order, with the static variables.

    Parameters
    ----------
    case : UncertainCase
        The study's case.
    parts : list of ChunkResult
        Every chunk of the study, in any order.
    attrs : dict
        The run's attributes.
    wheel_override : str or path-like or None
        A modal file replacing the case's wheel.

    Returns
    -------
    xarray.Dataset
        The layout of :mod:`loopsqueal.studies.results`; rows sorted by case, criterion, frequency.
    """
    import xarray as xr

    idx = np.concatenate([p.case_index for p in parts])
    order = np.argsort(idx)
    inputs = np.concatenate([p.inputs for p in parts])[order]
    active = np.concatenate([p.active_contacts for p in parts])[order]
    rows = {k: np.concatenate([p.rows[k] for p in parts]) for k in INSTABILITY_FIELDS}
    o = np.lexsort((rows["freq_hz"], rows["criterion"], rows["case"]))
    rows = {k: v[o] for k, v in rows.items()}
    static, extra = static_variables(case, wheel_override)
    data = {
        "inputs": (("case", "input"), inputs),
        "active_contacts": (("case",), active.astype(np.int32)),
        **static,
    }
    for k in INSTABILITY_FIELDS:
        v = rows[k]
        data[f"inst_{k}"] = (
            ("instability",),
            v.astype(np.int32) if v.dtype.kind in "iu" else v.astype(float),
        )
    ds = xr.Dataset(
        data,
        coords={
            "case": np.arange(idx.size, dtype=np.int32),
            "input": np.arange(len(case.entries), dtype=np.int32),
        },
        attrs={**attrs, **extra},
    )
    return ds


def static_variables(case: UncertainCase, wheel_override):
    """The variables and attributes of a study's results that do not depend on the cases.

    Parameters
    ----------
    case : UncertainCase
        The study's case.
    wheel_override : str or path-like or None
        A modal file replacing the case's wheel.

    Returns
    -------
    tuple of dict
        ``(variables, attributes)``: the wheel's modes (frequency [Hz], damping ratio, label), the
        background mobility and the input names; the case's name and title, the criteria, the
        background's contact.
    """
    from loopsqueal.studies.bands import mode_label

    wheel = load_context(case, wheel_override).wheel
    labels = [mode_label(wheel.labels, k) for k in range(wheel.n_modes)]
    f_bg, y_t, y_n, k_bg = background_mobility(case, wheel_override)
    static = {
        "mode_freq_hz": (("mode",), np.asarray(wheel.freq_hz, dtype=float)),
        "mode_damping_ratio": (("mode",), np.asarray(wheel.damping_ratio, dtype=float)),
        "mode_label": (("mode",), np.array(labels, dtype=str)),
        "mobility_freq_hz": (("mobility_freq",), f_bg),
        "mobility_tangential": (("mobility_freq",), y_t),
        "mobility_normal": (("mobility_freq",), y_n),
        "input_name": (("input",), np.array(list(case.input_names), dtype=str)),
    }
    extra = {
        "case_name": case.name,
        "title": str(case.template.get("title", case.name)),
        "criterion_names": ",".join(CRITERION_NAMES),
        "mobility_contact": int(k_bg),
    }
    return static, extra
