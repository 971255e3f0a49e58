"""Table II of Li & Qiao (2017), reproduced in our simulator (run on demand).

    python tests/benchmarks/table2.py [--trials 50] [--workers 2] [--seed 2017]

The paper's two RV-reducer tasks from the part library (parts/crankshaft: 9.75 mm into a
9.80 mm bearing; parts/input_shaft: 29.50/26.50/22.50 mm into the 30.00 mm flange), the ARIE
program synthesised by arie and the intuitive straight-down push, initial errors uniform within
+-1.5 deg and +-0.5 mm as in the paper. Prints our table beside the paper's.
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
PAPER = {"crankshaft": ("31/50 = 62 %", "50/50 = 100 %"), "input_shaft": ("40/50 = 80 %", "49/50 = 98 %")}
TASKS = (("crankshaft", "crankshaft 9.75 into bearing 9.80"),
         ("input_shaft", "input shaft 29.50/26.50/22.50 into 30.00"))


def main() -> None:
    ap = argparse.ArgumentParser(description="Table II of Li & Qiao 2017 in arie's simulator")
    ap.add_argument("--trials", type=int, default=50)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seed", type=int, default=2017)
    ap.add_argument("--tasks", default="crankshaft,input_shaft")
    a = ap.parse_args()

    from arie_cli.pipeline import load_pair
    from arie_cli.sim.baseline import intuitive_strategy
    from arie_cli.sim.montecarlo import run_trials
    from arie_cli.sim.settings import SimSettings
    from arie_cli.synthesis import strategy_for

    def load() -> str:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())

    print(f"load average before: {load()} ({os.cpu_count()} cores)", flush=True)
    t_all = time.perf_counter()
    rows = []
    for key, label in TASKS:
        if key not in a.tasks.split(","):
            continue
        pair = load_pair(ROOT / f"parts/{key}/peg.step", ROOT / f"parts/{key}/hole.step")
        arie = strategy_for(pair)
        cells = {}
        for name, strat in (("intuitive", intuitive_strategy(arie)), ("arie", arie)):
            t0 = time.perf_counter()
            s = run_trials(strat, a.trials, a.seed, settings=SimSettings(friction=arie.analysis.friction),
                           uncertainty_deg=1.5, uncertainty_mm=0.5, workers=a.workers)
            lo, hi = s.wilson95
            fails = ", ".join(f"{k} {v}" for k, v in s.failures.items() if v) or "-"
            cells[name] = (f"{s.successes}/{s.trials} = {100 * s.ratio:.0f} % "
                           f"[{100 * lo:.0f}, {100 * hi:.0f}]", fails, s.max_force_n, s.median_time_s)
            print(f"{label}: {name} {cells[name]} ({time.perf_counter() - t0:.0f} s wall)", flush=True)
        bore = pair.hole.section.diameter_mm
        gaps = " / ".join(f"{bore - l.section.diameter_mm:.2f}" for l in reversed(pair.peg.layers)
                          if l.section.kind == "round" and l.section.diameter_mm < bore)
        rows.append((label, f"{gaps} mm", cells))
    print()
    print("| experiment | clearance | paper: intuitive | paper: ARIE | ours: intuitive | ours: ARIE |"
          " our failures (intuitive; ARIE) |")
    print("|---|---|---|---|---|---|---|")
    for label, clearance, cells in rows:
        key = "crankshaft" if label.startswith("crank") else "input_shaft"
        pi, pa = PAPER[key]
        print(f"| {label} | {clearance} | {pi} | {pa} | {cells['intuitive'][0]} | {cells['arie'][0]} |"
              f" {cells['intuitive'][1]}; {cells['arie'][1]} |")
    print(f"\n{a.trials} trials per strategy, seed {a.seed}; ours: Wilson 95 % interval in brackets.")
    print(f"wall {time.perf_counter() - t_all:.0f} s with {a.workers} workers (issue 12's target for 50 trials, "
          f"2 workers: <= 180 s); load average after: {load()}")


if __name__ == "__main__":
    main()
