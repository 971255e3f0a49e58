"""The configuration-space analysis alone (``cspace.plan.plan_insertion``, in-process, ingest and
imports excluded) of the library's pairs: wall and CPU time per pair, and with ``--profile``
the cProfile entries with the most own time (issue 12: profile first). Run on demand:

    python tests/benchmarks/bench_plan.py [PART ...] [--runs 3] [--profile [N]]

The whole-process figures and their targets are tests/benchmarks/run_all.py's; this splits out
the part of them the analysis takes (on this 2-core machine, wall times under load are waiting
times: the CPU time is printed beside them, with the load average before and after).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

LIBRARY = ("crankshaft", "square", "keyed_shaft")


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("parts", nargs="*", default=list(LIBRARY))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--profile", type=int, nargs="?", const=15, default=0,
                    help="print the N entries with the most own time (one profiled run each)")
    args = ap.parse_args()

    from arie_cli.cspace.plan import plan_insertion
    from arie_cli.errors import ArieError
    from arie_cli.pipeline import load_pair

    print(f"load average before: {_load()} ({os.cpu_count()} cores)")
    print("| pair | plan_insertion wall (s) | CPU (s) | verdict |")
    print("|---|---|---|---|")
    profiles = []
    for part in args.parts:
        d = ROOT / "parts" / part
        pair = load_pair(d / "peg.step", d / "hole.step")
        walls, cpus, verdict = [], [], ""
        for _ in range(args.runs):
            t0, c0 = time.perf_counter(), time.process_time()
            try:
                plan_insertion(pair)
                verdict = "plan"
            except ArieError as e:
                verdict = type(e).__name__
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
        print(f"| {part} | {statistics.median(walls):.2f} | {statistics.median(cpus):.2f} | {verdict} |")
        if args.profile:
            prof = cProfile.Profile()
            prof.enable()
            try:
                plan_insertion(pair)
            except ArieError:
                pass
            prof.disable()
            out = io.StringIO()
            pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(args.profile)
            profiles.append((part, out.getvalue()))
    for part, text in profiles:
        print(f"\n## {part}: top {args.profile} by own time\n")
        print(text[text.find("   ncalls"):].rstrip())
    print(f"\nload average after: {_load()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
