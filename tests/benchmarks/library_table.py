"""Every pair of the part library (and any extra pairs) through compile and the simulator: the
table issue 10 asks for (run on demand).

    python tests/benchmarks/library_table.py [--trials 20] [--seed 2017] [--workers 2]
                                            [--only square,cross] [--extra DIR ...]

Each pair is designed with the default options (uncertainty +-1.5 deg, +-0.5 mm, mu 0.1) by the
same planner `arie compile` uses; a pair without a program gets the planner's one-line reason.
Both strategies (ARIE and the intuitive straight-down push) then run ``--trials`` trials with
errors drawn as `arie simulate` draws them (about all three axes for a non-round peg), and the
table gives successes, the Wilson 95 % interval and the failure modes. ``--extra DIR`` adds a
pair from DIR/peg.step and DIR/hole.step (e.g. pairs the project has never seen).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:          # run from a checkout without installing
    sys.path.insert(0, str(ROOT))


def _cell(s) -> str:
    lo, hi = s.wilson95
    return f"{s.successes}/{s.trials} [{100 * lo:.0f}, {100 * hi:.0f}] %"


def _fails(s) -> str:
    return ", ".join(f"{k} {v}" for k, v in s.failures.items() if v) or "-"


def main() -> int:
    ap = argparse.ArgumentParser(description="the part library through compile and simulate")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--seed", type=int, default=2017)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", default="", help="comma-separated library names")
    ap.add_argument("--extra", nargs="*", default=[], type=Path, help="dirs with peg.step + hole.step")
    a = ap.parse_args()

    from arie_cli.errors import ArieError
    from arie_cli.pipeline import load_pair
    from arie_cli.sim.baseline import intuitive_strategy
    from arie_cli.sim.montecarlo import run_trials
    from arie_cli.sim.settings import SimSettings
    from arie_cli.synthesis import strategy_for

    index = json.loads((ROOT / "parts" / "index.json").read_text())
    pairs = [(p["name"], ROOT / "parts" / p["name"] / "peg.step", ROOT / "parts" / p["name"] / "hole.step")
             for p in index["parts"] if not a.only or p["name"] in a.only.split(",")]
    pairs += [(d.name + " (extra)", d / "peg.step", d / "hole.step") for d in a.extra]
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
          f"({os.cpu_count()} cores); {a.trials} + {a.trials} trials per pair, seed {a.seed}", flush=True)
    rows = [("pair", "program", "ARIE", "ARIE failures", "intuitive", "intuitive failures", "wall s")]
    t_all = time.perf_counter()
    for name, peg, hole in pairs:
        t0 = time.perf_counter()
        try:
            pair = load_pair(peg, hole)
            arie = strategy_for(pair)
        except ArieError as e:
            rows.append((name, f"no: {e.problem}", "-", "-", "-", "-", f"{time.perf_counter() - t0:.0f}"))
            print(f"{name}: no program ({e.problem})", flush=True)
            continue
        settings = SimSettings(friction=arie.analysis.friction)
        got = {}
        for label, strat in (("arie", arie), ("intuitive", intuitive_strategy(arie))):
            got[label] = run_trials(strat, a.trials, a.seed, settings=settings, uncertainty_deg=1.5,
                                    uncertainty_mm=0.5, workers=a.workers)
        tilt = f"yes (tilt {arie.analysis.tilt_deg:.1f} deg)"
        rows.append((name, tilt, _cell(got["arie"]), _fails(got["arie"]), _cell(got["intuitive"]),
                     _fails(got["intuitive"]), f"{time.perf_counter() - t0:.0f}"))
        print(f"{name}: ARIE {_cell(got['arie'])} ({_fails(got['arie'])}), intuitive "
              f"{_cell(got['intuitive'])} ({_fails(got['intuitive'])})", flush=True)
    print()
    print("| " + " | ".join(rows[0]) + " |")
    print("|" + "---|" * len(rows[0]))
    for r in rows[1:]:
        print("| " + " | ".join(r) + " |")
    print(f"\nwall {time.perf_counter() - t_all:.0f} s; load average after: "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
