"""Stopping a process pool now (an error, a Ctrl-C, a dead worker), for the Monte Carlo runner
and the sweep's local engine alike."""

from __future__ import annotations


def terminate_pool(pool) -> None:
    """Cancel what waits in ``pool`` (a :class:`concurrent.futures.ProcessPoolExecutor`),
    terminate its worker processes and reap them (5 s each at most), without waiting for the
    work still running. The executor has no public terminate before Python 3.14, and
    ``shutdown()`` forgets its processes, so they are taken first."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for proc in procs:
        try:
            proc.terminate()
        except Exception:  # noqa: BLE001 - already gone
            pass
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        try:
            proc.join(5)
        except Exception:  # noqa: BLE001 - already reaped
            pass
