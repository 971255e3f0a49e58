"""The speed table of issue 12, measured on this machine (run on demand, not part of the suite):

    python tests/benchmarks/run_all.py [--runs 3] [--table2]

Figures (medians of ``--runs`` runs, whole processes of the installed command where the issue
says "process start to files written"):

1. `arie compile` of the crankshaft STEP pair                          target <= 1.0 s
2. `arie analyze --json` on the 185,016-triangle STL pair (bench_analyze) target <= 2.0 s full,
                                                                          <= 0.6 s features only
3. `arie compile` of the library's square and keyed_shaft pairs         target <= 2 s each,
                                                                          whatever the verdict
4. one simulated crankshaft trial that inserts                           target <= 3.5 s wall
5. with --table2: Table II, 2 tasks x 2 strategies x 50 trials, 2 workers target <= 3 min

The checkout's bytecode is written first (``bench_compile.precompile_checkout``), as ``pip install
.`` writes an installed copy's: with PYTHONDONTWRITEBYTECODE set, each run would otherwise
recompile the package (~0.1 s) that no installed command recompiles.

Prints a markdown table (figure, wall time, CPU time, target, met) and the load average before
and after: wall times on a loaded 2-core machine are waiting times as much as work, so the CPU
time (user + system of the measured process; of the workers too for Table II) is printed beside
them. The targets are wall times on an idle machine.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def _children_cpu() -> float:
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _wall(args: list[str], runs: int, ok=(0,)) -> tuple[float, float]:
    """Median wall time of ``arie ARGS`` in fresh interpreters (exit codes in ``ok`` accepted);
    with the median CPU time of the same runs (a loaded machine stretches the wall
    time, not the CPU time): (wall, CPU)."""
    times, cpu = [], []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as out:
            full = [a.replace("{out}", out) for a in args]
            c0 = _children_cpu()
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-m", "arie_cli", *full], capture_output=True, text=True,
                               cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)))
            times.append(time.perf_counter() - t0)
            cpu.append(_children_cpu() - c0)
            if r.returncode not in ok:
                raise SystemExit(f"arie {' '.join(full)} failed ({r.returncode}): {r.stderr.strip()}")
    return statistics.median(times), statistics.median(cpu)


def _trial_wall(runs: int) -> tuple[float, float]:
    from arie_cli.pipeline import load_pair
    from arie_cli.sim.executor import run_trial
    from arie_cli.sim.montecarlo import draw_error
    from arie_cli.sim.settings import SimSettings
    from arie_cli.synthesis import strategy_for

    pair = load_pair(ROOT / "parts/crankshaft/peg.step", ROOT / "parts/crankshaft/hole.step")
    strategy = strategy_for(pair)
    walls, cpus = [], []
    index = 0
    while len(walls) < runs and index < 20:
        err = draw_error(2017, index, 1.5, 0.5)
        index += 1
        t0, c0 = time.perf_counter(), time.process_time()
        r = run_trial(strategy, SimSettings(friction=strategy.analysis.friction), err)
        if r.verdict == "inserted":                 # the figure: a trial that inserts
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
    if not walls:
        return float("nan"), float("nan")
    return statistics.median(walls), statistics.median(cpus)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--table2", action="store_true", help="also time Table II (several minutes)")
    args = ap.parse_args()
    from bench_compile import precompile_checkout

    precompile_checkout()               # the timed processes read bytecode, as installed ones do
    print(f"load average before: {_load()} ({os.cpu_count()} cores)")
    rows = []
    crank = ROOT / "parts" / "crankshaft"
    rows.append(("`arie compile` crankshaft STEP pair, process start to files written",
                 _wall(["compile", str(crank / "peg.step"), str(crank / "hole.step"), "-o", "{out}"], args.runs),
                 1.0))
    from bench_analyze import TARGET_TRIANGLES, build

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        _, _, n0 = build(folder, 1000)
        pp, hp, n = build(folder, int(1000 * TARGET_TRIANGLES / n0))
        rows.append((f"`arie analyze --json` {n}-triangle STL pair, full analysis",
                     _wall(["analyze", str(pp), str(hp), "--json"], args.runs), 2.0))
        rows.append((f"`arie analyze --json --features-only` {n}-triangle STL pair",
                     _wall(["analyze", str(pp), str(hp), "--json", "--features-only"], args.runs), 0.6))
    for part in ("square", "keyed_shaft"):
        d = ROOT / "parts" / part
        rows.append((f"`arie compile` library `{part}` (exit 0 or 3: whatever the verdict)",
                     _wall(["compile", str(d / "peg.step"), str(d / "hole.step"), "-o", "{out}"], args.runs,
                           ok=(0, 3)), 2.0))
    rows.append(("one simulated crankshaft trial that inserts (wall)", _trial_wall(args.runs), 3.5))
    if args.table2:
        t0, c0 = time.perf_counter(), _children_cpu()
        subprocess.run([sys.executable, str(HERE / "table2.py"), "--trials", "50", "--workers", "2"], check=True,
                       cwd=ROOT)
        rows.append(("Table II, 2 tasks x 2 strategies x 50 trials, --workers 2",
                     (time.perf_counter() - t0, _children_cpu() - c0), 180.0))
    print()
    print("| figure | now, wall (s) | CPU (s) | target, wall (s) | met |")
    print("|---|---|---|---|---|")
    for what, (now, cpu), target in rows:
        print(f"| {what} | {now:.2f} | {cpu:.2f} | <= {target:g} | {'yes' if now <= target else 'no'} |")
    print(f"\nload average after: {_load()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
