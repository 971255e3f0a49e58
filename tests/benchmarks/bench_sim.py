"""Benchmark of `arie simulate` (run on demand: ``python tests/benchmarks/bench_sim.py``).

1. One trial of the crankshaft task (parts/crankshaft STEP pair, ARIE program, default
   settings, seed 2017 as in run_all.py) -- wall and CPU time of the first trials that insert
   (issue 12's target: <= 3.5 s wall), with the load average (a loaded 2-core machine's wall
   time is waiting as much as work; the CPU time is the fairer figure).
2. The issue's acceptance run: a round pair with 0.06 mm clearance that the project has never
   seen (11.94 mm peg, 12.00 mm through bore 15 mm deep, no chamfer), 20 trials per strategy at
   the default uncertainty, ``--workers 2`` (targets: ARIE >= 19/20, intuitive at least 4 fewer,
   both strategies within 10 minutes).

``--profile``: instead, cProfile one crankshaft trial and print its top entries.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:          # run from a checkout without installing
    sys.path.insert(0, str(ROOT))


TRIAL_TARGET_S = 3.5


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def one_crankshaft_trial(runs: int = 2) -> None:
    from arie_cli.pipeline import load_pair
    from arie_cli.sim.executor import run_trial
    from arie_cli.sim.montecarlo import draw_error
    from arie_cli.sim.settings import SimSettings
    from arie_cli.synthesis import strategy_for

    pair = load_pair(ROOT / "parts/crankshaft/peg.step", ROOT / "parts/crankshaft/hole.step")
    strategy = strategy_for(pair)
    print(f"load average before: {_load()} ({os.cpu_count()} cores)", flush=True)
    inserted = 0
    for index in range(20):
        if inserted >= runs:
            break
        err = draw_error(2017, index, 1.5, 0.5)
        t0, c0 = time.perf_counter(), time.process_time()
        r = run_trial(strategy, SimSettings(friction=strategy.analysis.friction), err)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        inserted += r.verdict == "inserted"
        print(f"crankshaft trial {index}: {r.verdict:<11} simulated {r.time_s:5.2f} s, wall {wall:5.2f} s, "
              f"CPU {cpu:5.2f} s ({wall / r.time_s:.2f} s per simulated s; target <= {TRIAL_TARGET_S} s wall "
              f"for a trial that inserts)", flush=True)
    print(f"load average after: {_load()}", flush=True)


def profile_crankshaft_trial(index: int = 0, top: int = 15) -> None:
    """cProfile of one crankshaft ARIE trial (seed 2017, trial ``index``): the entries with the
    most own time, and how much of the trial's CPU went into pybullet.stepSimulation (issue 12:
    "profile first"; in its measurements collision detection and the solver inside the step
    were about 75 % of a trial, the carry along contacts' projections about 18 %)."""
    import cProfile
    import pstats

    from arie_cli.pipeline import load_pair
    from arie_cli.sim.executor import _cached_hole_pieces, run_trial
    from arie_cli.sim.montecarlo import draw_error
    from arie_cli.sim.settings import SimSettings
    from arie_cli.synthesis import strategy_for

    pair = load_pair(ROOT / "parts/crankshaft/peg.step", ROOT / "parts/crankshaft/hole.step")
    strategy = strategy_for(pair)
    settings = SimSettings(friction=strategy.analysis.friction)
    _cached_hole_pieces(pair.hole, pair.clearance_mm, settings.segments)   # once per process, not per trial
    prof = cProfile.Profile()
    c0 = time.process_time()
    prof.enable()
    r = run_trial(strategy, settings, draw_error(2017, index, 1.5, 0.5))
    prof.disable()
    cpu = time.process_time() - c0
    stats = pstats.Stats(prof)
    step = sum(v[2] for k, v in stats.stats.items() if k[2] == "<built-in method pybullet.stepSimulation>")
    print(f"crankshaft trial {index}: {r.verdict}, simulated {r.time_s:.2f} s, CPU {cpu:.2f} s under the "
          f"profiler, of it stepSimulation {step:.2f} s", flush=True)
    stats.sort_stats("tottime").print_stats(top)


def acceptance(trials: int, workers: int) -> None:
    from arie_cli.cspace.testing import round_pair
    from arie_cli.sim.baseline import intuitive_strategy
    from arie_cli.sim.montecarlo import run_trials
    from arie_cli.sim.settings import SimSettings
    from arie_cli.synthesis import strategy_for

    pair = round_pair(11.94, 12.00, depth=15.0, peg_length=30.0)
    arie = strategy_for(pair)
    t_all = time.perf_counter()
    for name, strat in (("arie", arie), ("intuitive", intuitive_strategy(arie))):
        t0 = time.perf_counter()
        s = run_trials(strat, trials, 2017, settings=SimSettings(friction=arie.analysis.friction),
                       uncertainty_deg=1.5, uncertainty_mm=0.5, workers=workers)
        lo, hi = s.wilson95
        fails = ", ".join(f"{k} {v}" for k, v in s.failures.items() if v) or "none"
        print(f"{name:<10} {s.successes}/{s.trials}  Wilson 95 % [{lo:.2f}, {hi:.2f}]  "
              f"max force {s.max_force_n:.1f} N  median time {s.median_time_s}  failures: {fails}  "
              f"wall {time.perf_counter() - t0:.0f} s", flush=True)
    print(f"total wall {time.perf_counter() - t_all:.0f} s for 2 x {trials} trials, {workers} workers")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-acceptance", action="store_true")
    ap.add_argument("--profile", action="store_true", help="only profile one crankshaft trial")
    a = ap.parse_args()
    if a.profile:
        profile_crankshaft_trial()
        return
    one_crankshaft_trial()
    if not a.skip_acceptance:
        acceptance(a.trials, a.workers)


if __name__ == "__main__":
    main()
