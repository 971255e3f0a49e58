"""Monte Carlo reliability: many trials of a strategy under random robot errors.

Trial ``i`` of a run with seed ``S`` draws its errors from ``numpy.random.SeedSequence([S, i])``,
uniformly within the uncertainty (as in the paper: |dtheta| < u_deg about X and Y, |dx|, |dy|,
|dz| < u_mm; polygon pegs also get a yaw error), so the numbers depend on (S, i) only -- not on
the number of worker processes nor on the order trials finish in.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass
from typing import Callable, Iterator

import numpy as np

from arie_cli import interrupts, ir
from arie_cli.pools import terminate_pool
from arie_cli.sim.executor import VERDICTS, InitialError, TrialResult, run_trial
from arie_cli.sim.settings import SimSettings

FAILURE_MODES = tuple(v for v in VERDICTS if v != "inserted")
WILSON_Z_95 = 1.959963984540054


def draw_error(seed: int, index: int, uncertainty_deg: float, uncertainty_mm: float,
               yaw: bool = False) -> InitialError:
    """The robot error of trial ``index``: uniform in [-u, u] per coordinate (mm, deg)."""
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    dx, dy, dz = rng.uniform(-uncertainty_mm, uncertainty_mm, 3)
    dw, dp, dr = rng.uniform(-uncertainty_deg, uncertainty_deg, 3)
    return InitialError(float(dx), float(dy), float(dz), float(dw), float(dp), float(dr) if yaw else 0.0)


def wilson_interval(successes: int, trials: int, z: float = WILSON_Z_95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (default 95 %); (0, 1) for no trials."""
    if trials <= 0:
        return 0.0, 1.0
    p = successes / trials
    den = 1.0 + z * z / trials
    centre = (p + z * z / (2 * trials)) / den
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


@dataclass(frozen=True)
class Summary:
    """Result of N trials of one strategy (forces N, times s)."""

    trials: int
    successes: int
    failures: dict[str, int]
    max_force_n: float
    median_time_s: float | None
    results: tuple[TrialResult, ...]
    stopped_at: dict[str, int] | None = None     # "<verdict> at <step kind> (stage n)" -> trials

    @property
    def ratio(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def wilson95(self) -> tuple[float, float]:
        return wilson_interval(self.successes, self.trials)

    def to_dict(self) -> dict:
        """The issue's JSON keys, exactly."""
        return {"trials": self.trials, "successes": self.successes, "failures": dict(self.failures),
                "stopped_at": dict(self.stopped_at or {}),
                "max_force_n": _r(self.max_force_n), "median_time_s": _r(self.median_time_s)}


def _r(v: float | None, digits: int = 4) -> float | None:
    return None if v is None else round(float(v), digits)


def summarize(results: list[TrialResult]) -> Summary:
    fails = {m: 0 for m in FAILURE_MODES}
    for r in results:
        if r.verdict != "inserted":
            fails[r.verdict] += 1
    times = [r.time_to_insert_s for r in results if r.verdict == "inserted" and r.time_to_insert_s is not None]
    where: dict[str, int] = {}
    for r in results:
        if r.verdict != "inserted":
            k = f"{r.verdict} at {r.stopped_at or 'the start'}"
            where[k] = where.get(k, 0) + 1
    return Summary(len(results), sum(r.verdict == "inserted" for r in results), fails,
                   max((r.max_force_n for r in results), default=0.0),
                   statistics.median(times) if times else None, tuple(results),
                   dict(sorted(where.items())))


# --- worker processes: the strategy goes to each worker once (pool initializer), each job is
# only (index, error, record) and jobs are generated lazily with a bounded number in flight,
# so memory does not grow with the number of trials (a strategy's JSON is ~70 KB).
_WORKER: dict = {}

IN_FLIGHT_PER_WORKER = 2


def _init_worker(strategy_json: str, settings: SimSettings) -> None:
    import signal

    # Ctrl-C goes to the whole process group: the parent handles it (one line, exit 130) and
    # terminates the pool; a worker must not print its own KeyboardInterrupt traceback
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)   # the parent's terminate() ends us at once
    _WORKER["strategy"] = ir.Strategy.from_json(strategy_json)
    _WORKER["settings"] = settings


def _worker_trial(job: tuple[int, InitialError, bool]) -> tuple[int, TrialResult]:
    index, error, record = job
    return index, run_trial(_WORKER["strategy"], _WORKER["settings"], error, record=record)


def _jobs(trials: int, seed: int, uncertainty_deg: float, uncertainty_mm: float, yaw: bool,
          record_first: bool) -> Iterator[tuple[int, InitialError, bool]]:
    for i in range(trials):
        yield i, draw_error(seed, i, uncertainty_deg, uncertainty_mm, yaw), record_first and i == 0


def run_trials(strategy: ir.Strategy, trials: int, seed: int, *, settings: SimSettings | None = None,
               uncertainty_deg: float, uncertainty_mm: float, workers: int = 1,
               record_first: bool = False,
               progress: Callable[[int], None] | None = None) -> Summary:
    """Run ``trials`` trials (in ``workers`` processes when > 1) and summarise them.

    ``progress(i)`` is called once per finished trial. Trial 0 keeps its time series when
    ``record_first``. Trial i depends on (seed, i) only, so the numbers do not depend on the
    number of workers nor on the order trials finish in.
    """
    settings = settings or SimSettings()
    yaw = strategy.pair.peg.kind != "round"
    strategy_json = strategy.to_json()
    jobs = _jobs(trials, seed, uncertainty_deg, uncertainty_mm, yaw, record_first)
    out: dict[int, TrialResult] = {}      # filled as trials finish (nothing allocated per trial ahead)
    if workers <= 1 or trials <= 1:
        # the same decoded program a worker runs (the JSON round trip is lossless)
        program = ir.Strategy.from_json(strategy_json)
        for i, error, record in jobs:
            interrupts.check()
            out[i] = run_trial(program, settings, error, record=record)
            if progress:
                progress(i)
    else:
        _run_in_pool(jobs, strategy_json, settings, min(workers, trials), out, progress)
    return summarize([out[i] for i in sorted(out)])


def _run_in_pool(jobs, strategy_json: str, settings: SimSettings, workers: int,
                 out: dict, progress: Callable[[int], None] | None) -> None:
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    ctx = mp.get_context("spawn")    # no forked PyBullet / progress-bar threads
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                               initargs=(strategy_json, settings))
    finished = False
    try:
        pending = set()

        def submit() -> bool:
            job = next(jobs, None)
            if job is None:
                return False
            pending.add(pool.submit(_worker_trial, job))
            return True

        for _ in range(IN_FLIGHT_PER_WORKER * workers):
            if not submit():
                break
        while pending:
            # a timeout, so that the main thread runs the signal handler soon even when the
            # signal was delivered to one of the executor's threads
            done, _ = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            interrupts.check()
            for fut in done:
                pending.discard(fut)
                i, res = fut.result()       # a worker's exception is raised here
                out[i] = res
                if progress:
                    progress(i)
                interrupts.check()
                submit()
        finished = True
    finally:
        if finished:
            pool.shutdown(wait=True)
        else:
            terminate_pool(pool)         # an error or a Ctrl-C: not waiting for running trials
