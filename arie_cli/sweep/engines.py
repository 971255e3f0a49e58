"""Where the tasks of a sweep run: this process, local worker processes, or a Dask cluster.

Every engine has ``slots`` (how many tasks run at once) and ``run(fn, tasks, done)``: it runs
``fn(task)`` for every task and calls ``done(k, result)`` in the calling thread as task ``k``
finishes, in whatever order they finish. The numbers never depend on the engine: a task's
result depends on the task alone (see :mod:`arie_cli.sweep.worker`).

* :class:`InProcess` (``--workers 1``): one task after the other, here.
* :class:`LocalPool` (``--workers K``): K spawned worker processes (no forked PyBullet or
  progress-bar threads), each ignoring SIGINT: the main process owns Ctrl-C. A worker that
  dies breaks the pool; the unfinished tasks are resubmitted to a new pool, up to
  :data:`MAX_POOL_RESTARTS` times.
* :class:`DaskCluster` (``--scheduler tcp://HOST:PORT``): a running ``distributed`` scheduler
  (``pip install ".[cluster]"``). The scheduler itself reschedules the tasks of a lost worker
  (``distributed.scheduler.allowed-failures``, 3 by default).

Ctrl-C (any ``KeyboardInterrupt``) while ``run`` waits cancels every unfinished task -- local
workers are terminated, Dask futures cancelled -- and is raised again.
"""

from __future__ import annotations

import signal
import uuid
from typing import Any, Callable

from arie_cli.errors import ArieError, InputError
from arie_cli.pools import terminate_pool

MAX_POOL_RESTARTS = 3
DASK_CONNECT_TIMEOUT_S = 20
DASK_WORKER_WAIT_S = 60


class EngineError(ArieError):
    """The engine failed (workers kept dying, the cluster went away)."""

    about_input = False
    exit_code = 1


Done = Callable[[int, Any], None]


class InProcess:
    slots = 1
    name = "1 process"

    def run(self, fn: Callable, tasks: list, done: Done) -> None:
        for k, task in enumerate(tasks):
            done(k, fn(task))

    def close(self) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalPool(InProcess):
    def __init__(self, workers: int):
        self.slots = int(workers)
        self.name = f"{workers} local worker processes"
        self._pool = None

    def _new_pool(self):
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        return ProcessPoolExecutor(max_workers=self.slots, mp_context=mp.get_context("spawn"),
                                   initializer=_ignore_sigint)

    def run(self, fn: Callable, tasks: list, done: Done) -> None:
        from concurrent.futures import FIRST_COMPLETED, wait
        from concurrent.futures.process import BrokenProcessPool

        left = set(range(len(tasks)))
        restarts = 0
        while left:
            if self._pool is None:
                self._pool = self._new_pool()
            futures = {self._pool.submit(fn, tasks[k]): k for k in sorted(left)}
            try:
                pending = set(futures)
                while pending:
                    finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for fut in sorted(finished, key=futures.__getitem__):
                        k = futures[fut]
                        result = fut.result()         # a task's own error propagates
                        left.discard(k)
                        done(k, result)
            except BrokenProcessPool:
                self._kill()
                restarts += 1
                if restarts > MAX_POOL_RESTARTS:
                    raise EngineError(f"worker processes died {restarts} times; giving up") from None
            except BaseException:
                self._kill()
                raise

    def _kill(self) -> None:
        """Stop the pool now: cancel what waits, terminate the workers (a Ctrl-C or a dead worker)."""
        pool, self._pool = self._pool, None
        if pool is None:
            return
        terminate_pool(pool)

    def close(self) -> None:
        pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)


def check_scheduler_address(address: str) -> str:
    """``tcp://HOST:PORT`` as given, or an InputError."""
    text = address.strip()
    if not text.startswith("tcp://"):
        raise InputError(f"--scheduler {address!r}: give the scheduler as tcp://HOST:PORT")
    host, sep, port = text[len("tcp://"):].rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise InputError(f"--scheduler {address!r}: give the scheduler as tcp://HOST:PORT")
    return text


class DaskCluster(InProcess):
    def __init__(self, address: str):
        address = check_scheduler_address(address)
        try:
            from distributed import Client
        except ImportError:
            raise InputError("--scheduler needs Dask: pip install \".[cluster]\" "
                             "(dask[distributed])") from None
        try:
            self.client = Client(address, timeout=DASK_CONNECT_TIMEOUT_S, set_as_default=False)
        except (OSError, TimeoutError) as e:
            raise InputError(f"--scheduler {address}: cannot reach the scheduler ({e})") from None
        try:
            self.client.wait_for_workers(1, timeout=DASK_WORKER_WAIT_S)
        except (TimeoutError, OSError):
            self.client.close()
            raise InputError(f"--scheduler {address}: no worker joined within "
                             f"{DASK_WORKER_WAIT_S} s") from None
        self.slots = max(1, sum(self.client.nthreads().values()))
        self.name = f"Dask at {address} ({self.slots} worker threads)"
        self._run_id = uuid.uuid4().hex[:12]
        self._phase = 0

    def run(self, fn: Callable, tasks: list, done: Done) -> None:
        from distributed import as_completed

        futures = {}
        self._phase += 1
        try:
            for k, task in enumerate(tasks):
                # one key per task and run: never a cached result of another run
                fut = self.client.submit(fn, task, key=f"arie-sweep-{self._run_id}-{self._phase}-{k}",
                                         pure=False)
                futures[fut] = k
            for fut in as_completed(list(futures), loop=self.client.loop):
                try:
                    result = fut.result()
                except Exception as e:
                    if type(e).__name__ == "KilledWorker":
                        raise EngineError(f"Dask: task {futures[fut]} killed its workers "
                                          f"repeatedly ({e})") from None
                    raise
                done(futures[fut], result)
                fut.release()
        except BaseException:
            self.client.cancel(list(futures), force=True)
            raise

    def close(self) -> None:
        try:
            self.client.close(timeout=10)
        except Exception:  # noqa: BLE001 - the cluster is gone already
            pass


def make_engine(workers: int = 1, scheduler: str | None = None):
    """The engine for ``--workers`` / ``--scheduler`` (the scheduler wins)."""
    if scheduler:
        return DaskCluster(scheduler)
    if workers <= 1:
        return InProcess()
    return LocalPool(workers)


__all__ = ["InProcess", "LocalPool", "DaskCluster", "EngineError", "make_engine",
           "check_scheduler_address", "MAX_POOL_RESTARTS"]
