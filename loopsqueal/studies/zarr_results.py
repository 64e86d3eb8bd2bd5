"""Study results written incrementally to a zarr store (``results.zarr``): chunked, appendable, resumable.

``loopsqueal run --format zarr`` (:func:`~loopsqueal.studies.run_study` ``results_format="zarr"``) writes
the same Dataset layout as ``results.nc`` (:mod:`loopsqueal.studies.results`) into a zarr (format 3)
store as the chunks finish, so a study of 10^5-10^6 cases never holds its results in memory and is read
lazily with ``xarray.open_zarr``. NetCDF stays the default for small studies.

How it stays identical to an uninterrupted run when resumed:

* the per-case arrays (``inputs``, ``active_contacts``, the ``case`` coordinate) are allocated for all
  cases at the start and each finished chunk fills its own rows;
* the instability rows are appended in the order of the chunks (a chunk that finishes early waits in
  memory -- at most the executor's window of chunks -- until the chunks before it are written), each
  chunk's rows sorted by case, criterion and frequency: the order of ``results.nc``;
* after a chunk is written the store's attributes record how many chunks and rows are committed (zarr's
  local store writes every file to a temporary name and renames it, so each write is whole or absent).
  A resumed run cuts the row arrays back to the committed rows and computes the chunks after the
  committed ones; the finished chunks are not read back (memory stays flat).

When every chunk is in, the wheel's modes, the mobility background and the input names are added and
``complete`` is set in the attributes.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from loopsqueal.studies.results import INSTABILITY_FIELDS

__all__ = ["ZARR_NAME", "ZarrResults", "zarr_state", "open_zarr_results", "run_zarr"]

ZARR_NAME = "results.zarr"
_INT = ("case", "criterion", "mode_index")
#: Cases per storage chunk of the per-case arrays, and rows per storage chunk of the instabilities.
_CASE_BLOCK = 1000
_ROW_BLOCK = 8192


def zarr_state(path, attrs: dict, keys) -> tuple:
    """Return what a ``results.zarr`` holds for a run: nothing, this run (complete or not), or another.

    Parameters
    ----------
    path : str or path-like
        The store (a directory; it need not exist).
    attrs : dict
        This run's attributes (case digest, seed, counts, criteria, ...).
    keys : iterable of str
        The attributes that identify a run; a store whose value of any of them differs (as text) is
        another run's.

    Returns
    -------
    state : {"none", "complete", "partial", "foreign"}
        No store; this run, finished; this run, with chunks left to compute; another run's store or an
        unreadable one.
    detail : pathlib.Path or str or None
        The store's path (``"complete"``, ``"partial"``), a sentence naming the mismatch
        (``"foreign"``), or None (``"none"``).
    """
    import zarr

    path = Path(path)
    if not path.exists():
        return "none", None
    try:
        have = dict(zarr.open_group(str(path), mode="r").attrs)
    except Exception as exc:  # noqa: BLE001 - an unreadable store is reported, not raised
        return "foreign", f"{path} cannot be read ({type(exc).__name__})"
    for k in keys:
        if str(have.get(k)) != str(attrs[k]):
            return "foreign", f"{path} is of another run ({k} = {have.get(k)!r}, this run {attrs[k]!r})"
    return ("complete" if have.get("complete") else "partial"), path


class ZarrResults:
    """The writer of one study's ``results.zarr`` (module docstring).

    Parameters
    ----------
    path : Path
        The store (a directory).
    n_cases, chunk_size, n_inputs : int
        Cases of the study, cases per chunk, and drawn inputs per case.
    attrs : dict
        The run's attributes (case digest, seed, counts, criteria, ...).
    resume : bool
        Continue the store's committed chunks instead of starting afresh.
    """

    def __init__(self, path, n_cases: int, chunk_size: int, n_inputs: int, attrs: dict, resume: bool):
        import zarr

        self.path = Path(path)
        self.chunk_size = int(chunk_size)
        self.n_chunks = (n_cases + chunk_size - 1) // chunk_size
        if resume:
            self.group = zarr.open_group(str(self.path), mode="r+")
            self.committed = int(self.group.attrs["committed_chunks"])
            self.rows = int(self.group.attrs["committed_rows"])
            for k in INSTABILITY_FIELDS:  # rows appended after the last commit are dropped (recomputed)
                self.group[f"inst_{k}"].resize((self.rows,))
        else:
            if self.path.exists():
                shutil.rmtree(self.path)
            self.group = zarr.open_group(str(self.path), mode="w", zarr_format=3)
            block = max(self.chunk_size, (_CASE_BLOCK // self.chunk_size) * self.chunk_size)
            g = self.group
            g.create_array(
                "case",
                shape=(n_cases,),
                chunks=(block,),
                dtype="i4",
                fill_value=-1,
                dimension_names=("case",),
            )
            g.create_array(
                "input",
                shape=(n_inputs,),
                chunks=(max(n_inputs, 1),),
                dtype="i4",
                fill_value=0,
                dimension_names=("input",),
            )
            g["input"][:] = np.arange(n_inputs, dtype=np.int32)
            g.create_array(
                "inputs",
                shape=(n_cases, n_inputs),
                chunks=(block, max(n_inputs, 1)),
                dtype="f8",
                fill_value=np.nan,
                dimension_names=("case", "input"),
            )
            g.create_array(
                "active_contacts",
                shape=(n_cases,),
                chunks=(block,),
                dtype="i4",
                fill_value=0,
                dimension_names=("case",),
            )
            for k in INSTABILITY_FIELDS:
                g.create_array(
                    f"inst_{k}",
                    shape=(0,),
                    chunks=(_ROW_BLOCK,),
                    dtype="i4" if k in _INT else "f8",
                    fill_value=0 if k in _INT else np.nan,
                    dimension_names=("instability",),
                )
            self.committed, self.rows = 0, 0
            g.attrs.update({**attrs, "committed_chunks": 0, "committed_rows": 0, "complete": False})
        self._waiting: dict = {}

    @property
    def finished_chunks(self) -> set:
        """Chunk numbers already in the store."""
        return set(range(self.committed))

    @property
    def n_done(self) -> int:
        """Cases already in the store."""
        return min(self.committed * self.chunk_size, int(self.group["case"].shape[0]))

    def add(self, res) -> None:
        """Take a finished chunk; write the chunks that are next in order.

        Parameters
        ----------
        res : ChunkResult
            A finished chunk (:class:`~loopsqueal.studies.evaluate.ChunkResult`); it waits in memory
            until the chunks before it are written.
        """
        self._waiting[int(res.case_index[0]) // self.chunk_size] = res
        while self.committed in self._waiting:
            self._write(self._waiting.pop(self.committed))

    def _write(self, res) -> None:
        g = self.group
        a, b = int(res.case_index[0]), int(res.case_index[-1]) + 1
        g["case"][a:b] = res.case_index.astype(np.int32)
        g["inputs"][a:b] = res.inputs
        g["active_contacts"][a:b] = res.active_contacts.astype(np.int32)
        o = np.lexsort((res.rows["freq_hz"], res.rows["criterion"], res.rows["case"]))
        m = int(o.size)
        if m:
            for k in INSTABILITY_FIELDS:
                arr = g[f"inst_{k}"]
                arr.resize((self.rows + m,))
                arr[self.rows : self.rows + m] = res.rows[k][o].astype(arr.dtype)
        self.committed += 1
        self.rows += m
        g.attrs.update({"committed_chunks": self.committed, "committed_rows": self.rows})

    def finish(self, static: dict, attrs: dict):
        """Add the static variables and attributes, mark the store complete; return the lazy Dataset.

        Parameters
        ----------
        static : dict
            ``name -> (dims, values)`` of the variables known once every chunk is in: the wheel's
            modes, the mobility background, the input names (:mod:`loopsqueal.studies.results`).
        attrs : dict
            Attributes added to the store's (case name, title, criterion names, ...).

        Returns
        -------
        xarray.Dataset
            The whole store, opened lazily (:func:`open_zarr_results`).

        Raises
        ------
        RuntimeError
            Not every chunk has been written.
        """
        import xarray as xr

        if self._waiting or self.committed != self.n_chunks:
            raise RuntimeError(f"{self.path}: {self.committed} of {self.n_chunks} chunks written")
        # text as variable-length strings: zarr format 3 has no specification of fixed-width unicode
        static = {
            k: (dims, np.asarray(v, dtype=object) if np.asarray(v).dtype.kind == "U" else v)
            for k, (dims, v) in static.items()
        }
        xr.Dataset(static).to_zarr(str(self.path), mode="a", consolidated=False)
        self.group.attrs.update({**attrs, "complete": True})
        return open_zarr_results(self.path)


def open_zarr_results(path):
    """Return ``xarray.open_zarr`` of a study store (lazy; zarr format 3 fill values are not masks).

    Parameters
    ----------
    path : str or path-like
        The ``results.zarr`` store.

    Returns
    -------
    xarray.Dataset
        The study's Dataset (layout: :mod:`loopsqueal.studies.results`), read lazily.
    """
    import xarray as xr

    return xr.open_zarr(str(path), consolidated=False)


def run_zarr(run, out: Path, attrs: dict, resume: bool, workers, executor, lost_timeout_s):
    """The ``results_format="zarr"`` branch of :func:`~loopsqueal.studies.run_study` (the lock held).

    Parameters
    ----------
    run : montecarlo._Run
        The study's scheduling loop (case, number of cases, seed, chunk size, criteria, wheel).
    out : pathlib.Path
        The output directory; the store is ``out / "results.zarr"``.
    attrs : dict
        The run's attributes, compared with the store's when resuming.
    resume : bool
        Continue the store's committed chunks, or return a complete store as it is.
    workers : int
        Local worker processes when no ``executor`` is given.
    executor : object with ``submit`` or None
        A ``concurrent.futures``-style executor (:func:`~loopsqueal.studies.montecarlo.dask_executor`).
    lost_timeout_s : float or None
        A cluster executor without any worker for this long fails the run [s]; None waits for ever.

    Returns
    -------
    dataset : xarray.Dataset
        The complete store, opened lazily.
    already_complete : bool
        True when ``resume`` found the store complete and nothing was computed.

    Raises
    ------
    InputError
        ``resume`` with no store in ``out``, or another run's store there.
    """
    from loopsqueal.studies.study_dataset import RUN_KEYS, static_variables
    from loopsqueal.validation import InputError

    store = out / ZARR_NAME
    state, detail = zarr_state(store, attrs, RUN_KEYS)
    if resume:
        if state == "complete":
            return open_zarr_results(store), True
        if state == "foreign":
            raise InputError(
                f"--resume: {detail}: use another --out, or drop --resume to start this run afresh there "
                "(its results are replaced)"
            )
        if state == "none":
            raise InputError(
                f"--resume: {str(out)!r} holds no {ZARR_NAME} to continue: drop --resume to start one"
            )
    out.mkdir(parents=True, exist_ok=True)
    sink = ZarrResults(
        store, run.n, run.chunk_size, len(run.case.entries), attrs, resume and state == "partial"
    )
    run.compute(workers, executor, store, [], lost_timeout_s, sink=sink)
    static, extra = static_variables(run.case, run.wheel_override)
    return sink.finish(static, extra), False
