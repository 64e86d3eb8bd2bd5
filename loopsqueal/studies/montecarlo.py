"""Monte Carlo over an uncertain case (thesis 6.6.2, 7.3: 450 random cases per study).

:func:`run_study` splits the cases into fixed chunks of consecutive indices (``chunk_size``), sends each
chunk to an executor -- anything with a ``concurrent.futures``-style ``submit`` (:mod:`.executors`: in
process for one worker, a :class:`~concurrent.futures.ProcessPoolExecutor` by default, or a Dask
``distributed`` executor, :func:`~loopsqueal.studies.executors.dask_executor`) -- and assembles an
xarray Dataset (:mod:`.study_dataset`, in the layout of :mod:`loopsqueal.studies.results`).

Reproducibility: case ``i`` draws from its own seed (:func:`~loopsqueal.studies.uncertain.case_seed`),
the chunks are the same index ranges whatever the executor, and every chunk runs with exactly one BLAS
thread in every BLAS library (:func:`~loopsqueal.studies.executors.run_chunk`), so a seed gives
bit-identical data (``Dataset.identical``) with one worker, local processes or a Dask cluster. The
one-thread rule is what made that true: with ``--workers 1`` the chunks used to run in the command's
own process, where SciPy's OpenBLAS (loaded after the thread limit was set) kept its default threads,
and a threaded BLAS rounds differently in the last place from the one-thread workers (2 of 1322
crossings of ``sirio-two-contact-inner``, seed 5).

Memory: chunks are generated one at a time from the case count, never listed, so ``n_cases = 10**8``
starts computing at once; what grows is the finished results only.

Resuming: with ``out_dir`` the run holds ``out_dir/.loopsqueal.lock`` (:mod:`.rundir`: one run per
directory) and each finished chunk is written at once to ``out_dir/parts/`` (write-then-rename).
``resume=True`` reads the finished chunks back and computes only the rest, refusing parts of another
case file, seed, case count or chunk size; a directory whose ``results.nc`` is this run's is complete
(nothing recomputed), and a directory with nothing to continue is an error. When all chunks are in,
``out_dir/results.nc`` is written and the parts removed. With ``results_format="zarr"`` the chunks go
straight into ``out_dir/results.zarr`` instead, in chunk order, and nothing is kept in memory
(:mod:`loopsqueal.studies.zarr_results`): the format for studies beyond memory.

Stopping: Ctrl-C (``KeyboardInterrupt``; the command line turns SIGTERM into one) cancels the chunks in
flight, stops the local worker processes and raises :class:`StudyInterrupted`, the finished parts
kept. Local workers ignore SIGINT themselves (the terminal sends it to the whole process group) and
die with their parent however it dies (``PR_SET_PDEATHSIG`` on Linux, and a watch on the parent
elsewhere). A worker process that dies, and a Dask cluster without any worker for
``lost_workers_timeout_s``, fail the run with :class:`StudyFailed`, parts kept for ``--resume``.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import numpy as np

from loopsqueal._signals import deferred_interrupts
from loopsqueal.studies.evaluate import ChunkResult, load_context
from loopsqueal.studies.executors import (
    DEFAULT_CONNECT_TIMEOUT_S,
    DaskExecutor,
    SerialExecutor,
    _process_pool,
    _stop_pool,
    _window,
    check_scheduler_address,
    dask_executor,
    one_blas_thread,
    run_chunk,
)
from loopsqueal.studies.results import CRITERION_NAMES, StudyResult
from loopsqueal.studies.rundir import directory_state, run_lock
from loopsqueal.studies.study_dataset import (
    assemble,
    import_results_libraries,
    part_dataset,
    read_part,
    write_netcdf,
)
from loopsqueal.studies.uncertain import UncertainCase, load_uncertain_case
from loopsqueal.validation import InputError, RunFailed

__all__ = [
    "run_study",
    "dask_executor",
    "DaskExecutor",
    "check_scheduler_address",
    "SerialExecutor",
    "StudyInterrupted",
    "StudyFailed",
    "run_chunk",
    "one_blas_thread",
    "DEFAULT_CHUNK_SIZE",
    "RESULT_FORMATS",
    "DEFAULT_LOST_WORKERS_TIMEOUT_S",
    "DEFAULT_CONNECT_TIMEOUT_S",
]

DEFAULT_CHUNK_SIZE = 10
#: Result stores of a study with an output directory.
RESULT_FORMATS = ("netcdf", "zarr")
#: A Dask run with no worker for this long fails (StudyFailed) [s].
DEFAULT_LOST_WORKERS_TIMEOUT_S = 60.0


class StudyInterrupted(KeyboardInterrupt):
    """The study was stopped (Ctrl-C, or a signal turned into a ``KeyboardInterrupt``).

    Attributes
    ----------
    n_done, n_cases : int, finished cases (kept in ``parts_dir`` when there is one) and all cases
    parts_dir : Path or None
    signum : int, the signal (``SIGINT`` for a plain ``KeyboardInterrupt``)
    """

    def __init__(self, n_done: int, n_cases: int, parts_dir, signum: int = signal.SIGINT):
        kept = f", kept in {parts_dir}" if parts_dir is not None else " (no --out: not kept)"
        super().__init__(f"{n_done} of {n_cases} cases finished{kept}")
        self.n_done, self.n_cases, self.parts_dir, self.signum = n_done, n_cases, parts_dir, signum
        self.hint = str(self)


class StudyFailed(RunFailed):
    """The study could not go on (a worker process died, every Dask worker gone); parts are kept."""


def _chunks(n: int, chunk_size: int, finished: set):
    """The chunks still to compute, one at a time: consecutive index ranges ``[k c, (k + 1) c)``."""
    for k in range((n + chunk_size - 1) // chunk_size):
        if k not in finished:
            yield tuple(range(k * chunk_size, min(n, (k + 1) * chunk_size)))


def _progress(total: int, enabled):
    from tqdm import tqdm

    show = sys.stderr.isatty() if enabled is None else bool(enabled)
    return tqdm(total=total, unit="case", disable=not show, leave=False)


def run_study(
    case,
    n_cases: int | None = None,
    seed: int = 0,
    *,
    workers: int = 1,
    executor=None,
    out_dir=None,
    resume: bool = False,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    criteria=("max-eig",),
    band_criterion: str | None = None,
    progress=None,
    wheel_override=None,
    lost_workers_timeout_s: float | None = DEFAULT_LOST_WORKERS_TIMEOUT_S,
    results_format: str = "netcdf",
) -> StudyResult:
    """Run the Monte Carlo of an uncertain case.

    Parameters
    ----------
    case : UncertainCase, path or bundled case name
        The study (validated before any case runs).
    n_cases : int, optional
        Number of cases (default: the case file's ``[study] cases``, else 450).
    seed : int
        Study seed (>= 0).
    workers : int
        Local worker processes when no ``executor`` is given (1 = in this process).
    executor : object with ``submit``, optional
        A ``concurrent.futures``-style executor (not shut down here), e.g. from :func:`dask_executor`.
    out_dir : path, optional
        Write finished chunks to ``out_dir/parts`` as they arrive and ``out_dir/results.nc`` at the end.
    resume : bool
        Continue the run in ``out_dir``: reuse its finished chunks, or return its complete
        ``results.nc`` (:attr:`StudyResult.already_complete`) without computing anything. A
        directory with neither, or with another run's results, is an :class:`InputError`.
    chunk_size : int
        Cases per task.
    criteria : tuple of str
        ``"max-eig"`` and/or ``"poles"`` (:mod:`loopsqueal.studies.evaluate`).
    band_criterion : str, optional
        Criterion of the bands and summary (default: the case file's ``[study] criterion`` if computed,
        else the first of ``criteria``).
    progress : bool, optional
        Progress bar (default: only when standard error is a terminal).
    wheel_override : path, optional
        Modal file replacing the case's wheel.
    lost_workers_timeout_s : float or None
        A cluster executor (one with ``alive_workers()``, :class:`DaskExecutor`) without any worker
        for this long fails the run with :class:`StudyFailed` [s]; None waits for ever.
    results_format : {"netcdf", "zarr"}
        ``"netcdf"``: ``out_dir/results.nc`` written at the end (finished chunks in ``out_dir/parts``
        meanwhile). ``"zarr"``: ``out_dir/results.zarr`` filled as the chunks finish, nothing held in
        memory (:mod:`loopsqueal.studies.zarr_results`); needs ``out_dir``.

    Raises
    ------
    InputError
        Bad input, before anything runs; ``out_dir`` held by another live run (its PID and host named).
    StudyInterrupted
        Ctrl-C (or a signal the caller turned into ``KeyboardInterrupt``): finished parts kept.
    StudyFailed
        Workers lost: finished parts kept, ``resume=True`` continues later.

    Returns
    -------
    StudyResult
        The study's dataset (layout: :mod:`loopsqueal.studies.results`; lazily read from
        ``results.zarr`` with ``results_format="zarr"``) and its wall time [s];
        ``already_complete`` is True when ``resume=True`` found the run finished.
    """
    t0 = time.perf_counter()
    if not isinstance(case, UncertainCase):
        case = load_uncertain_case(case)
    n = case.default_cases if n_cases is None else n_cases
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise InputError(f"n_cases = {n_cases!r}: expected a positive integer")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InputError(f"seed = {seed!r}: expected a non-negative integer")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InputError(f"chunk_size = {chunk_size!r}: expected a positive integer")
    criteria = tuple(criteria)
    for c in criteria:
        if c not in CRITERION_NAMES:
            raise InputError(f"criteria: {c!r} is not one of {list(CRITERION_NAMES)}")
    if not criteria:
        raise InputError("criteria = (): expected at least one criterion")
    if band_criterion is None:
        band_criterion = case.criterion if case.criterion in criteria else criteria[0]
    if band_criterion not in criteria:
        raise InputError(
            f"band_criterion = {band_criterion!r}: expected one of the computed {list(criteria)}"
        )
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError(f"workers = {workers!r}: expected a positive integer")
    if resume and out_dir is None:
        raise InputError("resume: needs an output directory (--out)")
    if results_format not in RESULT_FORMATS:
        raise InputError(f"--format = {results_format!r}: expected one of {list(RESULT_FORMATS)}")
    if results_format == "zarr" and out_dir is None:
        raise InputError("--format zarr: needs an output directory (--out)")
    load_context(case, wheel_override)  # wheel and rail load once here: errors before any case runs
    attrs = {
        "case_digest": case.digest,
        "seed": int(seed),
        "n_cases": int(n),
        "chunk_size": int(chunk_size),
        "criteria": ",".join(criteria),
        "band_criterion": band_criterion,
        "wheel_override": "" if wheel_override is None else str(wheel_override),
    }
    if lost_workers_timeout_s is not None and not float(lost_workers_timeout_s) > 0:
        raise InputError(f"lost_workers_timeout_s = {lost_workers_timeout_s!r}: expected a time > 0 [s]")
    run = _Run(case, int(n), int(seed), int(chunk_size), criteria, wheel_override, attrs, progress)
    with one_blas_thread():
        if out_dir is None:
            ds = run.compute(workers, executor, None, [], lost_workers_timeout_s)
            return StudyResult(ds, time.perf_counter() - t0)
        out = Path(out_dir)
        if results_format == "zarr":
            from loopsqueal.studies.zarr_results import run_zarr

            with run_lock(out):
                ds, complete = run_zarr(run, out, attrs, resume, workers, executor, lost_workers_timeout_s)
            return StudyResult(ds, time.perf_counter() - t0, already_complete=complete)
        with run_lock(out):
            state, detail = directory_state(out, attrs)
            parts_dir = out / "parts"
            done: list = []
            if resume:
                if state == "complete":
                    from loopsqueal.studies.results import open_results

                    return StudyResult(open_results(detail).dataset, already_complete=True)
                if state == "foreign":
                    raise InputError(
                        f"--resume: {detail}: use another --out, or drop --resume to start this run afresh "
                        "there (its results are replaced)"
                    )
                if state in ("empty", "other"):
                    what = f" (it holds {', '.join(detail)})" if state == "other" else ""
                    raise InputError(
                        f"--resume: {str(out)!r} holds no run to continue (no parts/, no results.nc){what}: "
                        "drop --resume to start one"
                    )
                done = [read_part(p, attrs) for p in sorted(parts_dir.glob("part_*.nc"))]
            else:
                for p in parts_dir.glob("part_*.nc") if parts_dir.is_dir() else ():
                    p.unlink()
            parts_dir.mkdir(parents=True, exist_ok=True)
            ds = run.compute(workers, executor, parts_dir, done, lost_workers_timeout_s)
            try:
                write_netcdf(ds, out / "results.nc")
            except KeyboardInterrupt as exc:  # every part is kept: --resume assembles them
                signum = getattr(exc, "signum", signal.SIGINT)
                raise StudyInterrupted(run.n, run.n, parts_dir, signum) from None
            for p in parts_dir.glob("part_*.nc"):
                p.unlink()
            with contextlib.suppress(OSError):
                parts_dir.rmdir()
    return StudyResult(ds, time.perf_counter() - t0)


class _Run:
    """One study's chunks through one executor: the scheduling loop of :func:`run_study`."""

    def __init__(self, case, n, seed, chunk_size, criteria, wheel_override, attrs, progress):
        self.case, self.n, self.seed, self.chunk_size = case, n, seed, chunk_size
        self.criteria, self.wheel_override, self.attrs, self.progress = (
            criteria,
            wheel_override,
            attrs,
            progress,
        )

    def _submit(self, executor, chunk):
        return executor.submit(
            run_chunk,
            str(self.case.path),
            self.case.digest,
            chunk,
            self.seed,
            self.wheel_override,
            self.criteria,
        )

    def compute(self, workers, executor, parts_dir, done: list, lost_timeout_s, sink=None):
        """Compute every chunk not in ``done`` (or not in ``sink``, a zarr store); return the Dataset."""
        if sink is None:
            finished = {int(p.case_index[0]) // self.chunk_size for p in done}
            n_done = sum(int(p.case_index.size) for p in done)
        else:
            finished, n_done = sink.finished_chunks, sink.n_done
        own = None
        if executor is None:
            own = SerialExecutor() if workers == 1 else _process_pool(workers)
            executor = own
        pending: dict = {}
        stopped = False
        try:
            queue = _chunks(self.n, self.chunk_size, finished)
            window = _window(executor)
            nxt = next(queue, None)
            no_workers_since = None
            warmed = False
            with _progress(self.n - n_done, self.progress) as bar:
                while nxt is not None or pending:
                    while nxt is not None and len(pending) < window:
                        pending[self._submit(executor, nxt)] = nxt
                        nxt = next(queue, None)
                    if not warmed:
                        import_results_libraries()  # while the first chunks compute
                        warmed = True
                    ready, _ = wait(pending, timeout=1.0, return_when=FIRST_COMPLETED)
                    if not ready:
                        no_workers_since = self._check_workers(
                            executor, no_workers_since, lost_timeout_s, n_done, parts_dir
                        )
                        continue
                    no_workers_since = None
                    for fut in ready:
                        ch = pending.pop(fut)
                        res = self._result(fut, n_done, parts_dir)
                        with deferred_interrupts():  # a chunk is written and counted, or neither
                            if sink is not None:
                                sink.add(res)  # written in chunk order; nothing kept here
                            elif parts_dir is not None:
                                write_netcdf(
                                    part_dataset(res, self.attrs, self.case.input_names),
                                    parts_dir / f"part_{int(res.case_index[0]):07d}.nc",
                                )
                            if sink is None:
                                done.append(res)
                            n_done += len(ch)
                            bar.update(len(ch))
        except KeyboardInterrupt as exc:
            stopped = True
            for fut in pending:
                fut.cancel()
            if isinstance(own, ProcessPoolExecutor):
                _stop_pool(own)
            raise StudyInterrupted(n_done, self.n, parts_dir, getattr(exc, "signum", signal.SIGINT)) from None
        except StudyFailed:
            stopped = True
            for fut in pending:
                fut.cancel()
            if isinstance(own, ProcessPoolExecutor):
                _stop_pool(own)
            raise
        finally:
            if own is not None and not stopped:
                try:
                    own.shutdown(wait=True)
                except KeyboardInterrupt as exc:  # every chunk was in: stopped while the pool closed
                    if isinstance(own, ProcessPoolExecutor):
                        _stop_pool(own)
                    raise StudyInterrupted(
                        n_done, self.n, parts_dir, getattr(exc, "signum", signal.SIGINT)
                    ) from None
        if sink is not None:
            return None  # the store is finished by its owner (zarr_results.run_zarr)
        return assemble(self.case, done, self.attrs, self.wheel_override)

    def _kept(self, n_done: int, parts_dir) -> str:
        if parts_dir is None:
            return f"{n_done} of {self.n} cases had finished (no output directory: not kept)"
        return f"{n_done} of {self.n} cases finished and kept in {parts_dir} (resume continues them)"

    def _result(self, fut, n_done, parts_dir) -> ChunkResult:
        try:
            return fut.result()
        except BrokenProcessPool:
            raise StudyFailed(
                f"a worker process died (killed, or out of memory?); {self._kept(n_done, parts_dir)}"
            ) from None
        except Exception as exc:
            if type(exc).__name__ == "KilledWorker":  # distributed: the chunk killed every worker it met
                raise StudyFailed(
                    f"Dask workers died while running one chunk ({exc}); {self._kept(n_done, parts_dir)}"
                ) from None
            raise

    def _check_workers(self, executor, since, timeout_s, n_done, parts_dir):
        """Fail the run when a cluster has had no worker for ``timeout_s`` [s]; return the new 'since'."""
        alive = getattr(executor, "alive_workers", None)
        if alive is None or timeout_s is None:
            return None
        if alive() > 0:
            return None
        now = time.monotonic()
        if since is None:
            return now
        if now - since >= float(timeout_s):
            raise StudyFailed(
                f"no Dask worker for {float(timeout_s):g} s (all died or were stopped); "
                f"{self._kept(n_done, parts_dir)}"
            )
        return since
