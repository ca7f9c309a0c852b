"""Where benchmark jobs run: a registry of backends by name (`local`, `dask`).

A backend runs one picklable module-level function over a list of jobs in worker
processes (one job at a time per process: one simulation per process) and yields
`(index, result)` pairs as jobs finish, in completion order; the caller sorts.
An exception raised by a job (or a worker that died) comes back as the result
value, so one bad job never stops the others. `cancel()` drops the jobs that have
not started; `results()` may be called again after an interrupt to collect the
jobs still running (the local backend keeps them; dask cancels them).

  local  concurrent.futures.ProcessPoolExecutor, `spawn` start method, workers in a
         process group of their own (a terminal Ctrl-C reaches only the parent,
         which then stops cleanly) -- the default
  dask   dask.distributed: a LocalCluster of `workers` processes with one thread
         each, or the scheduler at `scheduler` (tcp://host:8786) whose workers
         have this package installed; needs the optional extra `.[dask]`
"""

from __future__ import annotations

import os
import signal
import uuid
from collections.abc import Callable, Iterator, Sequence
from typing import Any, Protocol

from domains.errors import ConfigError

JobFn = Callable[[Any], Any]


class Backend(Protocol):
    """What the benchmark needs from a backend (used as a context manager)."""

    name: str

    def submit(self, fn: JobFn, jobs: Sequence[Any]) -> None:
        """Queue `fn(job)` for every job."""

    def results(self) -> Iterator[tuple[int, Any]]:
        """(job index, result or the exception it raised), as jobs finish."""

    def cancel(self) -> int:
        """Drop the jobs that have not finished or started; return how many were dropped."""

    def abort(self) -> None:
        """Stop everything now, running jobs included."""

    def __enter__(self) -> Backend: ...

    def __exit__(self, *exc: object) -> None: ...


def _detach_from_terminal() -> None:
    """Worker initialiser: own process group, so a terminal Ctrl-C reaches the parent only."""
    os.setpgrp()
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalBackend:
    """A process pool on this machine; `workers` processes, one job each at a time."""

    name = "local"

    def __init__(self, workers: int, scheduler: str | None = None) -> None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        if scheduler:
            raise ConfigError("--scheduler is for the dask backend; the local backend "
                              "runs on this machine")
        self.workers = max(1, workers)
        self._new_pool = lambda: ProcessPoolExecutor(
            max_workers=self.workers, mp_context=multiprocessing.get_context("spawn"),
            initializer=_detach_from_terminal)
        self._pool = self._new_pool()
        self._pending: dict[Any, int] = {}  # in flight: at most `workers` at a time
        self._queue: list[tuple[int, Any]] = []  # not handed to the pool yet
        self._jobs: dict[int, Any] = {}
        self._retried: set[int] = set()
        self._fn: JobFn | None = None

    def submit(self, fn: JobFn, jobs: Sequence[Any]) -> None:
        # Handed to the pool one per free worker, so that cancel() leaves exactly the
        # running jobs (the pool cannot cancel a job it has queued for a worker).
        self._fn = fn
        self._jobs.update(enumerate(jobs))
        self._queue.extend(enumerate(jobs))
        self._top_up()

    def _top_up(self) -> None:
        from concurrent.futures.process import BrokenProcessPool

        while self._queue and len(self._pending) < self.workers:
            index, job = self._queue[0]
            try:
                future = self._pool.submit(self._fn, job)
            except BrokenProcessPool:  # a worker died: carry on with a fresh pool
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = self._new_pool()
                continue
            self._queue.pop(0)
            self._pending[future] = index

    def results(self) -> Iterator[tuple[int, Any]]:
        from concurrent.futures import FIRST_COMPLETED, wait
        from concurrent.futures.process import BrokenProcessPool

        while self._pending:
            done, _ = wait(list(self._pending), return_when=FIRST_COMPLETED)
            finished = []
            for future in sorted(done, key=self._pending.__getitem__):
                index = self._pending.pop(future)
                exc = None if future.cancelled() else future.exception()
                if isinstance(exc, BrokenProcessPool) and index not in self._retried:
                    # A worker died under this job or a neighbour: run it once more; a job
                    # that kills its worker fails twice and comes back as the exception.
                    self._retried.add(index)
                    self._queue.insert(0, (index, self._jobs[index]))
                elif not future.cancelled():
                    finished.append((index, exc if exc is not None else future.result()))
            self._top_up()  # keep the workers busy while the caller handles the results
            yield from finished

    def cancel(self) -> int:
        dropped = len(self._queue) + sum(1 for f in list(self._pending) if f.cancel())
        self._queue.clear()
        return dropped

    def abort(self) -> None:
        self.cancel()
        # The pool offers no public way to stop a running job: end our own workers.
        for process in list(getattr(self._pool, "_processes", {}).values()):
            process.terminate()
        self._pending.clear()
        self._pool.shutdown(wait=False, cancel_futures=True)

    def __enter__(self) -> LocalBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskBackend:
    """dask.distributed: a LocalCluster (processes, one thread each) or a given scheduler."""

    name = "dask"

    def __init__(self, workers: int, scheduler: str | None = None) -> None:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError as exc:
            raise ConfigError("the dask backend needs dask.distributed: "
                              "pip install 'youbot-agent[dask]'") from exc
        self.workers = max(1, workers)
        self._cluster = None
        if scheduler:
            self._client = Client(scheduler)
        else:
            self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                         processes=True, dashboard_address=None)
            self._client = Client(self._cluster)
        self._pending: dict[Any, int] = {}
        self._token = uuid.uuid4().hex[:12]  # task keys unique to this sweep on a shared scheduler

    def submit(self, fn: JobFn, jobs: Sequence[Any]) -> None:
        for index, job in enumerate(jobs):
            future = self._client.submit(fn, job, key=f"episode-{index}-{self._token}",
                                         pure=False, retries=0)
            self._pending[future] = index

    def results(self) -> Iterator[tuple[int, Any]]:
        from dask.distributed import wait

        while self._pending:
            done, _ = wait(list(self._pending), return_when="FIRST_COMPLETED")
            for future in sorted(done, key=self._pending.__getitem__):
                index = self._pending.pop(future)
                if future.status == "cancelled":
                    continue
                if future.status == "error":
                    yield index, future.exception()
                else:
                    yield index, future.result()

    def cancel(self) -> int:
        dropped = list(self._pending)
        self._client.cancel(dropped)
        self._pending.clear()
        return len(dropped)

    def abort(self) -> None:
        self.cancel()

    def __enter__(self) -> DaskBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()


# name -> constructor(workers, scheduler)
BACKENDS: dict[str, Callable[[int, str | None], Backend]] = {
    "local": LocalBackend,
    "dask": DaskBackend,
}


def make_backend(name: str, workers: int, scheduler: str | None = None) -> Backend:
    """The backend called `name` with `workers` processes (ConfigError for an unknown name)."""
    try:
        factory = BACKENDS[name]
    except KeyError:
        raise ConfigError(f"unknown backend {name!r}; known: {', '.join(BACKENDS)}") from None
    return factory(workers, scheduler)
