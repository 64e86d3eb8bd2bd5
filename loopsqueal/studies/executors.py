"""Where a study's chunks run: in process, on local worker processes, or on a Dask cluster.

Every executor is ``concurrent.futures``-style (``submit`` returning a ``Future``) and runs the same
task, :func:`run_chunk` -- one chunk of cases with exactly one BLAS thread in every BLAS library (the
reproducibility promise of :mod:`loopsqueal.studies.montecarlo`):

* :class:`SerialExecutor` -- in the calling process (``workers=1``);
* :func:`_process_pool` -- local worker processes, forked where that is safe (:func:`_start_method`)
  and spawned elsewhere, with one BLAS thread each, ignoring SIGINT (the parent stops them) and
  dying with their parent;
* :class:`DaskExecutor` / :func:`dask_executor` -- a Dask ``distributed`` cluster, local or joined by
  its scheduler's address (:func:`check_scheduler_address`).

:func:`~loopsqueal.studies.montecarlo.run_study` drives them; this module only starts, sizes and stops
them.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from concurrent.futures import Future, ProcessPoolExecutor

from loopsqueal.studies.evaluate import ChunkResult, chunk_task
from loopsqueal.studies.rundir import forget_inherited_locks
from loopsqueal.validation import InputError

__all__ = [
    "run_chunk",
    "one_blas_thread",
    "SerialExecutor",
    "DaskExecutor",
    "dask_executor",
    "check_scheduler_address",
    "DEFAULT_CONNECT_TIMEOUT_S",
]

#: Joining a Dask scheduler gives up after this long (InputError) [s].
DEFAULT_CONNECT_TIMEOUT_S = 10.0
#: The Dask settings of the LocalCluster of :func:`dask_executor` (why: there).
_LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.low-level-log-length": 50,
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
}


def one_blas_thread():
    """Context manager: exactly one thread in every BLAS library, whatever the environment says.

    SciPy's and NumPy's BLAS are loaded first, so a library loaded lazily later cannot escape the
    limit. A threaded BLAS rounds differently in the last place, and a study promises identical data
    whatever runs it; its parallelism is its worker processes.

    Returns
    -------
    threadpoolctl.threadpool_limits
        The limit, active until the ``with`` block it is used in ends (the previous limits are then
        restored).
    """
    import numpy.linalg  # noqa: F401 - loaded before the limit is set
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


def run_chunk(*args, **kwargs) -> ChunkResult:
    """The task every executor runs: :func:`~loopsqueal.studies.evaluate.chunk_task` with one BLAS thread.

    Parameters
    ----------
    *args
        Positional arguments of :func:`~loopsqueal.studies.evaluate.chunk_task` (``path``, ``digest``,
        ``indices``, ``seed``, ``wheel_override``, ``criteria``).
    **kwargs
        Keyword arguments of :func:`~loopsqueal.studies.evaluate.chunk_task`.

    Returns
    -------
    ChunkResult
        The evaluated chunk (:class:`~loopsqueal.studies.evaluate.ChunkResult`).
    """
    with one_blas_thread():
        return chunk_task(*args, **kwargs)


class SerialExecutor:
    """A ``concurrent.futures``-style executor that runs each task at once, in this process."""

    def submit(self, fn, *args, **kwargs) -> Future:
        fut: Future = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        return fut

    def shutdown(self, wait: bool = True) -> None:
        return None


_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _watch_parent(parent_pid: int) -> None:
    while True:
        time.sleep(1.0)
        if os.getppid() != parent_pid:
            os._exit(1)


def _worker_init(parent_pid: int) -> None:
    """Start of each local worker: ignore SIGINT (the parent stops the workers itself), take the
    default action on SIGTERM and SIGHUP (a forked worker inherits the command's handlers, which
    raise in Python), let go of the run locks a fork inherited, and die with the parent:
    ``PR_SET_PDEATHSIG`` on Linux, and a thread that watches the parent PID everywhere."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for sig in (signal.SIGTERM, getattr(signal, "SIGHUP", None)):
        if sig is not None:
            signal.signal(sig, signal.SIG_DFL)
    forget_inherited_locks()  # forked: the parent's flock descriptors (a spawned worker has none)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(Exception):
            import ctypes

            pr_set_pdeathsig = 1
            ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent_pid:  # the parent died before the death signal was armed
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True, name="watch-parent").start()


def _start_method() -> str:
    """How the local workers start: ``"fork"`` on Linux when this process runs no Python thread but
    its main one, else ``"spawn"``.

    A forked worker starts at once with the parent's imports and its loaded wheel and rail (a spawned
    one re-imports NumPy, SciPy and loopsqueal, ~1 s a worker here), and it leaves through
    ``os._exit``, without the interpreter's ~0.3 s finalisation: together ~1 s of a 450-case study on
    two workers. Forking is safe only where no other thread can hold a lock at that instant: the C
    threads of OpenBLAS's pools are (it stops them around ``fork`` with ``pthread_atfork``), a
    Python thread (a notebook kernel's, a progress bar's monitor) is not, and macOS's system
    libraries are not fork-safe at all; those cases spawn.
    """
    if sys.platform.startswith("linux") and threading.active_count() == 1:
        return "fork"
    return "spawn"


def _process_pool(workers: int) -> ProcessPoolExecutor:
    """Local worker processes (forked or spawned, :func:`_start_method`) with one BLAS thread each:
    the workers are the parallelism. The thread variables say one while they start, and every chunk
    runs inside :func:`one_blas_thread`, so a BLAS pool inherited through ``fork`` cannot
    oversubscribe the cores."""
    import multiprocessing
    import warnings

    saved = {v: os.environ.get(v) for v in _THREAD_VARS}
    for v in _THREAD_VARS:
        os.environ[v] = "1"
    try:
        pool = ProcessPoolExecutor(
            workers,
            mp_context=multiprocessing.get_context(_start_method()),
            initializer=_worker_init,
            initargs=(os.getpid(),),
        )
        # start the workers now, while the environment says one thread. Python >= 3.12 warns on a
        # fork while any OS thread runs; _start_method forks only when the others are BLAS's C threads
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", r".*multi-threaded, use of fork\(\)", DeprecationWarning)
            for f in [pool.submit(int, 0) for _ in range(workers)]:
                f.result()
    finally:
        for v, val in saved.items():
            if val is None:
                os.environ.pop(v, None)
            else:
                os.environ[v] = val
    return pool


class DaskExecutor:
    """A ``concurrent.futures``-style executor on a Dask ``distributed`` client, with what
    :func:`run_study` asks of a cluster: how many workers are alive, and cancelling futures.

    Parameters
    ----------
    client : distributed.Client
        A connected Dask client; not closed here (:func:`dask_executor` owns it).
    """

    def __init__(self, client):
        self.client = client
        self._executor = client.get_executor(pure=False)

    def submit(self, fn, *args, **kwargs) -> Future:
        return self._executor.submit(fn, *args, **kwargs)

    def alive_workers(self) -> int:
        """Return the number of workers the scheduler knows now.

        Returns
        -------
        int
            Workers the scheduler reports; 0 when the scheduler itself does not answer in 5 s.
        """
        try:
            return len(self.client.nthreads(callback_timeout=5))
        except Exception:  # noqa: BLE001 - an unreachable scheduler has no workers for us
            return 0

    def window(self) -> int:
        return max(2, 2 * self.alive_workers())

    def shutdown(self, wait: bool = True) -> None:
        return None


def check_scheduler_address(address) -> str:
    """Return ``address`` if it reads as a Dask scheduler address (``tcp://HOST:PORT``), else InputError.

    Parameters
    ----------
    address : str
        Scheduler address, ``PROTOCOL://HOST:PORT`` (tcp, tls, ws, wss or ucx) or ``HOST:PORT``
        (read as tcp).

    Returns
    -------
    str
        ``address`` unchanged.

    Raises
    ------
    InputError
        Not a string, empty, no host, a port outside 1-65535, an unknown protocol, or the
        ``distributed`` package is not installed.
    """
    if not isinstance(address, str) or not address.strip():
        raise InputError(f"--scheduler = {address!r}: expected a scheduler address tcp://HOST:PORT")
    try:
        from distributed.comm.addressing import parse_address, parse_host_port
    except ImportError:  # pragma: no cover - depends on the installation
        raise InputError(
            "--scheduler: the 'distributed' package is not installed (pip install 'dask[distributed]')"
        ) from None
    try:
        protocol, location = parse_address(address if "://" in address else f"tcp://{address}", strict=True)
        if protocol not in ("tcp", "tls", "ws", "wss", "ucx"):
            raise ValueError(f"unknown protocol {protocol!r}")
        host, port = parse_host_port(location)
        if not host or not 0 < int(port) < 65536:
            raise ValueError("no host, or a port outside 1-65535")
    except (ValueError, TypeError) as exc:
        raise InputError(
            f"--scheduler = {address!r}: not a scheduler address ({exc}): expected tcp://HOST:PORT, "
            "e.g. tcp://127.0.0.1:8786"
        ) from None
    return address


@contextlib.contextmanager
def dask_executor(
    n_local: int | None = None,
    scheduler: str | None = None,
    *,
    connect_timeout_s: float = DEFAULT_CONNECT_TIMEOUT_S,
):
    """Yield a :class:`DaskExecutor` on a Dask ``distributed`` cluster.

    Parameters
    ----------
    n_local : int, optional
        Start a ``LocalCluster`` of this many single-threaded worker processes, on 127.0.0.1 only
        (scheduler and workers listen on the loopback interface, on ports the system picks).
    scheduler : str, optional
        Address of a running scheduler to join (``tcp://host:8786``).
    connect_timeout_s : float
        Give up joining ``scheduler`` after this long [s]: an :class:`InputError` naming the address.
    """
    try:
        import dask
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - depends on the installation
        raise InputError(
            "Dask: the 'distributed' package is not installed (pip install 'dask[distributed]')"
        ) from None
    if (n_local is None) == (scheduler is None):
        raise InputError("dask_executor: expected exactly one of n_local or scheduler")
    cluster = None
    if n_local is not None:
        if isinstance(n_local, bool) or not isinstance(n_local, int) or n_local < 1:
            raise InputError(f"--dask-local = {n_local!r}: expected a positive number of workers")
        # no statistical profiler in the workers: with no dashboard nobody reads its profiles, and it
        # keeps the last 1000 one-second cycles (~90 KB each here), so a worker grew by ~90 MB over its
        # first 17 minutes whatever it computed (issue 15: the "memory per worker" of a long study).
        # Shorter developer logs: every batched comm keeps its last `low-level-log-length` batches
        # (1000 by default; a chunk's task message with its run spec is ~2 KB), so scheduler and client
        # grew by ~0.1 MB per 1000 cases until each log was full, ~1000 chunks per worker later.
        # glibc's own trim threshold, not Dask's 64 KB: with that one the heap was handed back and
        # faulted in again ~3 100 times a Sprinter case (its numpy temporaries are ~0.5 MB), 37-50
        # against 26-27 ms a case; the workers' memory stays flat either way (bench_dask.py)
        with dask.config.set(_LOCAL_CLUSTER_CONFIG):
            cluster = LocalCluster(
                n_workers=n_local,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                scheduler_port=0,
                protocol="tcp",
                dashboard_address=None,
                silence_logs=40,
                env={v: "1" for v in _THREAD_VARS},
                preload=["loopsqueal.studies._dask_worker"],  # workers ignore SIGINT
            )
            client = Client(cluster, set_as_default=False)
    else:
        check_scheduler_address(scheduler)
        try:
            client = Client(scheduler, timeout=f"{float(connect_timeout_s)}s", set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(
                f"--scheduler = {scheduler!r}: no Dask scheduler answered within {connect_timeout_s:g} s "
                f"({type(exc).__name__}): expected a running scheduler at that address (dask scheduler "
                "--host HOST --port PORT)"
            ) from None
    try:
        yield DaskExecutor(client)
    finally:
        with contextlib.suppress(Exception):
            client.close(timeout=10)
        if cluster is not None:
            with contextlib.suppress(Exception):
                cluster.close(timeout=10)


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop a local pool now: queued chunks cancelled, running workers terminated (then killed)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.terminate()
    deadline = time.monotonic() + 5.0
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(max(0.0, deadline - time.monotonic()))
            if p.is_alive():
                p.kill()
                p.join(1.0)


def _window(executor) -> int:
    """Chunks kept in flight: one for the in-process executor, two per worker for a pool."""
    if isinstance(executor, SerialExecutor):
        return 1
    if hasattr(executor, "window"):
        return int(executor.window())
    workers = getattr(executor, "_max_workers", None)
    return 2 * int(workers) if workers else 64
