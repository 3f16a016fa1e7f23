"""Where the tasks of a study run: in this process, or on a Dask cluster (``dask.distributed``).

* :class:`SerialEngine`: the tasks one after the other, in order, in this
  process (``--workers 1``, the default).
* :class:`DaskEngine`: the tasks on a Dask cluster, a :class:`distributed.LocalCluster`
  of ``--workers N`` processes with one thread each on this machine, or an
  existing cluster whose scheduler is given (``--scheduler tcp://HOST:PORT``;
  its workers need this package installed, each design's model is sent to
  them as URDF text; local workers expand the xacro model themselves).
* :class:`LocalEngine`: what :func:`open_engine` gives for ``--workers N``: the
  local cluster started when the first tasks come, with no more workers than
  tasks (a warning says so), or none at all when there is nothing to compute.

The Dask engine keeps a bounded number of tasks in flight (:data:`WINDOW_PER_WORKER`
per worker) and submits the next one as each result is taken, so results
never pile up.  A task whose worker dies is rerun by the scheduler
(``distributed.scheduler.allowed-failures`` deaths per task), and one that
raises is retried :data:`RETRIES` times (``Client.submit(retries=...)``).
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import os
import re
import warnings
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from .errors import OptionError, PkmError

RETRIES = 2  # reruns of a task that raised (Dask's own retries)
WINDOW_PER_WORKER = 3  # tasks in flight per worker thread: enough to keep it busy, few enough to bound memory
CONNECT_TIMEOUT = 20.0  # [s] to reach an existing scheduler
LOCAL_CONFIG = {"distributed.worker.profile.enabled": False}  # no sampling profiler beside the tasks
SCHEDULER_ADDRESS = re.compile(r"^(tcp|tls)://[^\s/:]+:\d{1,5}$")


class EngineError(PkmError):
    """The cluster could not run the study (unreachable scheduler, tasks that kill their workers)."""


class SerialEngine:
    """Runs the tasks in this process, in order."""

    workers = 1
    shares_files = True

    def imap_unordered(self, function: Callable[[Any], Any], jobs: Iterable[Any]) -> Iterator[Any]:
        """``function(job)`` for each job, in order."""
        for job in jobs:
            yield function(job)

    def close(self) -> None:
        """Nothing to stop."""


class DaskEngine:
    """Runs the tasks on a Dask cluster through ``client``; closes the cluster it was given on :meth:`close`."""

    def __init__(self, client, cluster=None, retries: int = RETRIES):
        self.client = client
        self.cluster = cluster
        self.retries = retries
        self.shares_files = cluster is not None  # a cluster started here runs on this machine
        self._quiet = _quiet_logs()

    @property
    def workers(self) -> int:
        """Worker threads of the cluster (at least 1)."""
        info = self.client.scheduler_info()
        return max(1, sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values()))

    def imap_unordered(self, function: Callable[[Any], Any], jobs: Iterable[Any]) -> Iterator[Any]:
        """The results of ``function(job)`` as tasks finish, with at most a window of tasks in flight.

        Jobs with a ``group`` (the tasks of one design) go preferably to the
        same worker, round robin over the workers, so that a worker loads a
        design once; any worker takes them if that one is gone or busy.
        """
        from concurrent.futures import CancelledError

        from distributed import KilledWorker, as_completed

        pending = iter(jobs)
        done = as_completed()
        for job in itertools.islice(pending, WINDOW_PER_WORKER * self.workers):
            done.add(self._submit(function, job))
        for future in done:
            try:
                result = future.result()
            except KilledWorker as exc:
                raise EngineError(f"a task killed the workers that ran it ({exc}); the study stops") from None
            except CancelledError as exc:  # the scheduler went away, or cancelled the task
                text = " ".join(str(exc).split())[:300]
                raise EngineError(f"the Dask cluster stopped running the study ({text})") from None
            future.release()
            for job in itertools.islice(pending, 1):
                done.add(self._submit(function, job))
            yield result

    def _submit(self, function: Callable[[Any], Any], job: Any):
        """Submit one task (retried on errors), placed by its group when it has one."""
        group = getattr(job, "group", None)
        if group is None:
            return self.client.submit(function, job, retries=self.retries, pure=False)
        workers = sorted(self.client.scheduler_info().get("workers", {}))
        where = [workers[int(group) % len(workers)]] if workers else None
        return self.client.submit(
            function, job, retries=self.retries, pure=False, workers=where, allow_other_workers=True
        )

    def worker_pids(self) -> dict[str, int]:
        """Process id of each worker, by address."""
        import os

        return self.client.run(os.getpid)

    def close(self) -> None:
        """Disconnect; stop the local cluster if this engine started it."""
        with contextlib.suppress(Exception):
            self.client.close()
        if self.cluster is not None:
            with contextlib.suppress(Exception):
                self.cluster.close()
        self._quiet()


def _quiet_logs() -> Callable[[], None]:
    """Keep Dask's client logs (a lost scheduler, retries) off stderr, where errors are one line; returns the undo."""
    loggers = [logging.getLogger(name) for name in ("distributed", "distributed.client", "distributed.core")]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL)

    def undo() -> None:
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)

    return undo


def cpu_cores() -> int:
    """The CPU cores this process may run on (its affinity mask, where the platform has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def warn_cores(workers: int) -> None:
    """Warn when more worker processes are started than this process has CPU cores (they share them)."""
    cores = cpu_cores()
    if workers > cores:
        warnings.warn(
            f"{workers} worker processes on {cores} CPU core{'s' * (cores != 1)} (those this process may use): "
            f"they share them, and run no faster than {cores} would",
            stacklevel=3,
        )


def capped_workers(workers: int, tasks: int, what: str | None = None) -> int:
    """``workers`` capped at the number of ``tasks`` (at least 1), with a warning when capped; ``what``: the tasks,
    as the warning names them (by default ``"3 tasks"``)."""
    n = max(1, min(int(workers), int(tasks)))
    if n < workers:
        what = what or f"{tasks} task{'s' * (tasks != 1)}"
        where = "running in this process" if n == 1 else f"starting {n} worker processes"
        warnings.warn(f"{workers} workers asked for {what}: {where}", stacklevel=3)
    return n


class LocalEngine:
    """A :class:`DaskEngine` on a local cluster of up to ``workers`` processes, started when the first tasks come.

    The cluster has as many workers as the first call to :meth:`imap_unordered` has tasks, up to ``workers``
    (a warning says when fewer); a single task runs in this process (:class:`SerialEngine`), and no tasks (a
    finished store resumed) start nothing.
    """

    shares_files = True

    def __init__(self, workers: int):
        self.requested = int(workers)
        self.engine: SerialEngine | DaskEngine | None = None

    @property
    def workers(self) -> int:
        """Tasks run at once (those asked for, until the cluster is started)."""
        return self.requested if self.engine is None else self.engine.workers

    def start(self, tasks: int) -> SerialEngine | DaskEngine:
        """Start the engine for ``tasks`` tasks (once)."""
        if self.engine is None:
            n = capped_workers(self.requested, tasks)
            self.engine = SerialEngine() if n == 1 else local_cluster(n)
        return self.engine

    def imap_unordered(self, function: Callable[[Any], Any], jobs: Iterable[Any]) -> Iterator[Any]:
        """The results of ``function(job)`` as tasks finish (see :meth:`DaskEngine.imap_unordered`)."""
        pending = iter(jobs)
        engine = self.engine
        if engine is None:
            head = list(itertools.islice(pending, self.requested))  # (fewer than asked: all the tasks there are)
            if not head:
                return
            engine = self.start(len(head))
            pending = itertools.chain(head, pending)
        yield from engine.imap_unordered(function, pending)

    def worker_pids(self) -> dict[str, int]:
        """Process id of each worker, by address (none before the cluster is started, or without one)."""
        return self.engine.worker_pids() if isinstance(self.engine, DaskEngine) else {}

    def close(self) -> None:
        """Stop the cluster, if one was started."""
        if self.engine is not None:
            self.engine.close()


def local_cluster(workers: int) -> DaskEngine:
    """A :class:`DaskEngine` on a new LocalCluster of ``workers`` processes of one thread, on 127.0.0.1.

    The worker processes ignore Ctrl-C (the terminal sends it to them too):
    this process stops them when it is interrupted.  More workers than CPU
    cores are warned of.
    """
    import signal

    import dask
    from distributed import Client, LocalCluster

    warn_cores(int(workers))

    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # inherited by the worker processes started now
    try:
        with dask.config.set(LOCAL_CONFIG):  # the workers inherit it
            cluster = LocalCluster(
                n_workers=int(workers),
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
                scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},  # its HTTP server on a free port, not 8787
                scheduler_port=0,
                silence_logs=logging.ERROR,
            )
    finally:
        signal.signal(signal.SIGINT, previous)
    try:
        client = Client(cluster)
        client.register_plugin(_ignore_interrupts(), name="pkm-dhj-ignore-sigint")  # and by those restarted later
    except BaseException:
        cluster.close()
        raise
    return DaskEngine(client, cluster)


def _ignore_interrupts():
    """A Dask worker plugin: the worker process ignores SIGINT (its parent stops it)."""
    from distributed import WorkerPlugin

    class IgnoreInterrupts(WorkerPlugin):
        def setup(self, worker) -> None:
            import signal
            import threading

            if threading.current_thread() is threading.main_thread():
                signal.signal(signal.SIGINT, signal.SIG_IGN)

    return IgnoreInterrupts()


def connect(address: str) -> DaskEngine:
    """A :class:`DaskEngine` on the existing cluster whose scheduler listens at ``address``.

    Raises:
        OptionError: an address that is not ``tcp://HOST:PORT`` (or ``tls://``).
        EngineError: the scheduler cannot be reached.
    """
    check_options(1, address)
    from distributed import Client

    try:
        client = Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as exc:
        text = " ".join(str(exc).split())[:300]
        raise EngineError(f"--scheduler {address}: cannot reach the Dask scheduler ({text})") from None
    return DaskEngine(client)


def check_options(workers: int, scheduler: str | None) -> None:
    """Refuse ``--workers`` with ``--scheduler``, and a scheduler address that is not ``tcp://HOST:PORT``.

    Raises:
        OptionError: naming the option.
    """
    if scheduler is not None and workers != 1:
        raise OptionError("give --workers (a cluster on this machine) or --scheduler (an existing one), not both")
    if scheduler is not None and not SCHEDULER_ADDRESS.match(scheduler):
        raise OptionError(f"--scheduler '{scheduler}' must look like tcp://HOST:PORT")


@contextlib.contextmanager
def open_engine(workers: int = 1, scheduler: str | None = None) -> Iterator[SerialEngine | DaskEngine | LocalEngine]:
    """The engine of ``--workers`` / ``--scheduler``, stopped on leaving (also on Ctrl-C).

    One worker and no scheduler: this process.  Otherwise a LocalCluster of
    up to ``workers`` processes, as many as there are tasks (:class:`LocalEngine`,
    started with the first tasks), or the cluster of ``scheduler``.
    """
    check_options(workers, scheduler)
    engine: SerialEngine | DaskEngine | LocalEngine
    if scheduler is not None:
        engine = connect(scheduler)
    elif workers > 1:
        engine = LocalEngine(workers)
    else:
        engine = SerialEngine()
    try:
        yield engine
    finally:
        engine.close()


__all__ = [
    "DaskEngine",
    "EngineError",
    "LocalEngine",
    "SerialEngine",
    "capped_workers",
    "check_options",
    "connect",
    "cpu_cores",
    "local_cluster",
    "open_engine",
    "warn_cores",
]
