"""Where a campaign's tasks run: in this process, in a local process pool, or on Dask.

All three map a task function over argument tuples and yield the results as they complete,
with at most ``2 x workers`` tasks in flight (memory stays bounded, and a stop request --
``stop()`` turning true -- only waits for those, ``drain_timeout`` s at most). Work is split
over processes, not threads: every run is one call of the compiled, single-threaded
simulation loop, and the per-run Python around it (set-up, gust record, metrics) then runs
in parallel too.

- :class:`SerialEngine`: one task after another in this process.
- :class:`ProcessEngine`: ``concurrent.futures.ProcessPoolExecutor``. On Linux its workers are
  forked from the coordinator once it has warmed up (the campaign's set-up built and its Numba
  kernels loaded), so that a worker starts in milliseconds instead of the ~2 s a fresh
  interpreter needs to import freewing and load the kernels; the pool is started before the
  progress bar's thread exists. Elsewhere (or ``start_method="spawn"``) workers are clean
  interpreters that import freewing and load the kernels from the on-disk cache. Workers
  ignore SIGINT and take SIGTERM's default action, so that Ctrl-C reaches only the
  coordinator, which drains them. A worker that dies breaks the pool: a new pool is started
  and the tasks in flight are submitted again (``retries`` times at most).
- :class:`DaskEngine`: ``distributed``: a ``LocalCluster`` on 127.0.0.1 (``workers`` worker
  processes with one thread each, dashboard off, started with SIGINT ignored so that Ctrl-C
  reaches only the coordinator) or an existing scheduler (``address``,
  e.g. ``tcp://host:8786``). Tasks are submitted with ``retries``; a task whose worker dies is
  rescheduled by the scheduler, and one that still fails (e.g. ``KilledWorker``) is submitted
  again by the engine, ``retries`` times at most. Dask is imported only here, lazily: the
  optional extra ``freewing[dask]``.

Workers of both pools die with the coordinator (:mod:`freewing.campaigns.lifetime`): a campaign
killed with SIGKILL leaves no worker behind. The LocalCluster serves no dashboard and no HTTP
routes, on a random loopback port (not 8787).
"""

from __future__ import annotations

import logging
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator

from ..errors import FreewingError


def available_cores() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


class SerialEngine:
    """Tasks one after another in this process."""

    name = "serial"
    workers = 1

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return None

    def imap(self, fn: Callable, tasks: Iterable[tuple], stop: Callable[[], bool]) -> Iterator:
        for args in tasks:
            if stop():
                return
            yield fn(*args)


class _Windowed:
    """Bounded submission shared by the pool engines: ``_submit(fn, args)`` -> future,
    ``_wait(futures)`` -> the completed ones, ``_outcome(future)`` -> (True, result) or
    (False, exception) if its worker died (an exception of the task itself is raised),
    ``_resubmit`` -> the new futures of a task lost with its worker."""

    retries = 3
    #: Longest wait (s) for the tasks in flight once a stop is requested; then they are left.
    drain_timeout = 120.0

    def imap(self, fn: Callable, tasks: Iterable[tuple], stop: Callable[[], bool]) -> Iterator:
        tasks = iter(tasks)
        pending = {}  # future -> (args, tries)
        stopped_at = None

        def fill():
            while len(pending) < 2 * self.workers and not stop():
                args = next(tasks, None)
                if args is None:
                    return
                pending[self._submit(fn, args)] = (args, 0)

        fill()
        while pending:
            if stopped_at is None and stop():
                stopped_at = time.monotonic()
            if stopped_at is not None and time.monotonic() - stopped_at > self.drain_timeout:
                return
            for fut in self._wait(list(pending)):
                if fut not in pending:  # already resubmitted with a broken pool
                    continue
                args, tries = pending.pop(fut)
                ok, value = self._outcome(fut)
                if ok:
                    yield value
                    continue
                if tries >= self.retries:
                    raise FreewingError(f"a task lost its worker {tries + 1} times on the "
                                        f"{self.name} engine: {type(value).__name__}: {value}"
                                        )  # fmt: skip
                pending.update(self._resubmit(fn, args, tries + 1, pending))
            fill()


class ProcessEngine(_Windowed):
    """A local pool of ``workers`` processes (default: the available cores)."""

    name = "processes"

    def __init__(self, workers: int | None = None, start_method: str | None = None):
        self.workers = int(workers or available_cores())
        if self.workers < 1:
            raise FreewingError(f"workers = {workers} must be >= 1")
        if start_method is None:
            start_method = "fork" if sys.platform.startswith("linux") else "spawn"
        if start_method not in ("fork", "spawn"):
            raise FreewingError(f"start_method {start_method!r} is unknown: expected fork or "
                                "spawn")  # fmt: skip
        self.start_method = start_method
        self._pool = None

    def _start(self):
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, wait

        from .lifetime import pool_worker_init  # workers die with this process

        self._pool = ProcessPoolExecutor(self.workers, initializer=pool_worker_init,
                                         initargs=(os.getpid(),),
                                         mp_context=multiprocessing.get_context(
                                             self.start_method))  # fmt: skip
        # every worker now, while this process has no other thread than the pool's own
        wait([self._pool.submit(os.getpid) for _ in range(self.workers)])

    def __enter__(self):
        self._start()
        return self

    def __exit__(self, *exc):
        self._pool.shutdown(wait=exc[0] is not KeyboardInterrupt, cancel_futures=True)

    def _submit(self, fn, args):
        return self._pool.submit(fn, *args)

    def _wait(self, futures):
        from concurrent.futures import FIRST_COMPLETED, wait

        return wait(futures, timeout=0.5, return_when=FIRST_COMPLETED)[0]

    def _outcome(self, fut):
        from concurrent.futures.process import BrokenProcessPool

        try:
            return True, fut.result()
        except BrokenProcessPool as exc:  # a worker died: retried on a fresh pool
            return False, exc

    def _resubmit(self, fn, args, tries, pending):
        """A broken pool fails every task in flight: restart it and submit them all again."""
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._start()
        again = {self._submit(fn, args): (args, tries)}
        for fut, (a, t) in list(pending.items()):
            pending.pop(fut)
            again[self._submit(fn, a)] = (a, t + 1)
        return again


class DaskEngine(_Windowed):
    """Dask distributed: an existing scheduler at ``address``, or a LocalCluster of ``workers``
    single-threaded processes (default: the available cores) on 127.0.0.1."""

    name = "dask"

    def __init__(self, address: str | None = None, workers: int | None = None,
                 retries: int = 3):  # fmt: skip
        self.address = address
        self.workers = int(workers or available_cores())
        self.retries = int(retries)
        self.client = self.cluster = None

    def __enter__(self):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise FreewingError("the Dask engine needs Dask: pip install 'freewing[dask]' (or "
                                "run with --serial)") from None  # fmt: skip
        if self.address is None:
            # worker processes inherit SIGINT ignored: Ctrl-C reaches only the coordinator
            main = threading.current_thread() is threading.main_thread()
            old = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
            import dask

            try:  # no dashboard, no HTTP routes, no fixed port (only loopback, port 0)
                with dask.config.set({"distributed.scheduler.http.routes": []}):
                    self.cluster = LocalCluster(
                        n_workers=self.workers, threads_per_worker=1, processes=True,
                        host="127.0.0.1", dashboard_address=None, silence_logs=logging.ERROR,
                        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})
            finally:
                if main:
                    signal.signal(signal.SIGINT, old)
            self.client = Client(self.cluster)
            from .dask_plugin import DieWithParent  # workers die with this process

            self.client.register_plugin(DieWithParent())
        else:
            try:
                self.client = Client(self.address, timeout="20s")
            except OSError as exc:
                raise FreewingError(f"cannot reach the Dask scheduler {self.address}: {exc}"
                                    ) from None  # fmt: skip
            self.workers = max(1, len(self.client.scheduler_info()["workers"]))
        return self

    def __exit__(self, *exc):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def _submit(self, fn, args):
        return self.client.submit(fn, *args, retries=self.retries, pure=False)

    def _wait(self, futures):
        from distributed import wait

        try:
            return wait(futures, timeout=0.5, return_when="FIRST_COMPLETED").done
        except TimeoutError:
            return []

    def _outcome(self, fut):
        from distributed import KilledWorker

        if fut.status == "finished":
            return True, fut.result()
        if fut.status != "error":  # e.g. cancelled when its worker left
            return False, RuntimeError(f"task {fut.status}")
        exc = fut.exception()
        if isinstance(exc, KilledWorker | OSError):  # OSError: distributed's CommClosedError
            return False, exc
        raise exc

    def _resubmit(self, fn, args, tries, pending):
        return {self._submit(fn, args): (args, tries)}


#: CPU time of one closed-loop RK4 step (s): four evaluations of the ~1 us right-hand side and
#: the loop around them (docs/performance.md), for the work estimate of "auto".
RK4_STEP_COST_S = 5e-6
#: Estimated work (CPU seconds) below which "auto" runs a campaign in this process: a pool's
#: start, its task traffic and its shutdown then cost more than the second core saves.
SERIAL_WORK_S = 1.0


def make_engine(engine="auto", workers: int | None = None, scheduler: str | None = None,
                work_s: float | None = None):
    """An engine from a name: "serial", "processes", "dask" (LocalCluster, or ``scheduler``),
    "auto"; an engine object is returned as is.

    "auto" sizes the engine to the work: Dask if a ``scheduler`` is given; else this process
    ("serial") when the estimated work ``work_s`` (CPU seconds, None = unknown) is below
    :data:`SERIAL_WORK_S` or one worker is asked for; else the local process pool, whose forked
    workers start in milliseconds (a Dask LocalCluster costs seconds to start and stop and
    buys nothing on one machine: ask for it with engine "dask")."""
    if not isinstance(engine, str):
        return engine
    if scheduler is not None and engine not in ("auto", "dask"):
        raise FreewingError(f"a scheduler address needs the Dask engine, not {engine!r}")
    if engine == "auto":
        if scheduler is not None:
            engine = "dask"
        elif (work_s is not None and work_s < SERIAL_WORK_S) or (workers or
                                                                 available_cores()) == 1:
            engine = "serial"
        else:
            engine = "processes"
    if engine == "serial":
        return SerialEngine()
    if engine == "processes":
        return ProcessEngine(workers)
    if engine == "dask":
        return DaskEngine(scheduler, workers)
    raise FreewingError(f"engine {engine!r} is unknown: expected auto, serial, processes, dask")
