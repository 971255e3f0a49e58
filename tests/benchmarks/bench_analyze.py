"""Benchmark: `arie analyze` on a ~185,000-triangle STL pair (target: under 2 s wall).

Run on demand (not part of the suite)::

    python tests/benchmarks/bench_analyze.py            # prints triangles and wall times
    python tests/benchmarks/bench_analyze.py --profile  # plus a cProfile of one run

The pair is a three-layer stepped shaft (7.91 / 10.43 / 13.17 mm) in a chamfered 13.62 mm
bore of a round flange, tessellated finely enough to reach the triangle count. The timed call
is ``load_pair`` + ``features_json`` (all of ingest and features), in-process; the CLI run
adds the interpreter start and imports, and is reported separately.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import trimesh

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from arie_cli.cad import Chamfer, Cylinder, HolePart, Peg, Prism, Round, write_stl  # noqa: E402
from arie_cli.pipeline import features_json, load_pair  # noqa: E402

TARGET_TRIANGLES = 185_000
SHAFT = Peg((Prism(Round(7.91), 6.4), Prism(Round(10.43), 12.7), Prism(Round(13.17), 9.3)))
HOLE = HolePart(Cylinder(40.0, 16.0), (Prism(Round(13.62), 16.0),), through=True,
                mouth_chamfer=Chamfer(0.9, 0.9))


def build(folder: Path, segments: int) -> tuple[Path, Path, int]:
    pp, hp = folder / "peg.stl", folder / "hole.stl"
    write_stl(SHAFT, pp, segments=segments, force=True)
    write_stl(HOLE, hp, segments=segments, force=True)
    n = sum(len(trimesh.load(p).faces) for p in (pp, hp))
    return pp, hp, n


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        # calibrate the tessellation to the target triangle count
        _, _, n0 = build(folder, 1000)
        segments = int(1000 * TARGET_TRIANGLES / n0)
        pp, hp, n = build(folder, segments)
        print(f"pair: {n} triangles ({segments} segments a circle)")
        load_pair(pp, hp)  # warm caches (imports)
        times = []
        for _ in range(args.runs):
            t = time.perf_counter()
            doc = features_json(load_pair(pp, hp))
            times.append(time.perf_counter() - t)
        layers = [l["diameter_mm"] for l in doc["peg"]["layers"]]
        print(f"load_pair + features_json: best {min(times):.3f} s, median "
              f"{sorted(times)[len(times) // 2]:.3f} s over {args.runs} runs; layers {layers}, "
              f"bore {doc['hole']['diameter_mm']}, chamfer {doc['hole']['chamfer_mm']}")
        import resource

        from bench_compile import precompile_checkout

        precompile_checkout()           # the CLI runs read bytecode, as an installed copy does
        # issue 2's target is the recognition stage (--features-only); the whole analysis
        # (configuration space too) is reported beside it
        for extra, what in ((["--features-only"], "features only"), ([], "with the ARIE analysis")):
            walls, cpus = [], []
            for _ in range(3):
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                t = time.perf_counter()
                r = subprocess.run([sys.executable, "-m", "arie_cli", "analyze", str(pp), str(hp),
                                    "--json", *extra], capture_output=True, cwd=ROOT)
                walls.append(time.perf_counter() - t)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
                if r.returncode != 0:
                    print(r.stderr.decode())
                    return 1
            print(f"CLI `arie analyze --json {' '.join(extra)}` ({what}; fresh interpreter, imports "
                  f"included): best wall {min(walls):.3f} s, best CPU (user+sys) {min(cpus):.3f} s "
                  "over 3 runs")
        print(f"load average now: {' '.join(f'{x:.2f}' for x in __import__('os').getloadavg())}"
              " (2 cores; wall time above the CPU time is waiting for a core)")
        if args.profile:
            import cProfile
            import pstats

            pr = cProfile.Profile()
            pr.enable()
            load_pair(pp, hp)
            pr.disable()
            pstats.Stats(pr).sort_stats("cumulative").print_stats(25)
        return 0 if min(times) < 2.0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
