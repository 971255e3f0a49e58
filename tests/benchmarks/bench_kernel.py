"""Benchmark of the z* kernel inside whole analyses (run on demand, not part of the suite):

    python tests/benchmarks/bench_kernel.py [--repeat N] [--pairs a,b] [--profile NAME]
        [--save FILE] [--compare FILE]

Loads each pair once (ingest is not timed), then times ``analyze_region`` in-process (best of
``--repeat``, wall and CPU) for: the 185,016-triangle STL pair of bench_analyze (built in a
temporary folder unless /tmp/b185 holds it), the crankshaft, square and keyed_shaft STEP pairs
of parts/. The keyed shaft ends infeasible (a GeometryError or an infeasible result); its time
is that of the analysis all the same. ``--save`` pickles every analysis' stable points, capture
radii and rotate-back poses, ``--compare`` prints the largest difference against such a file
(the kernel's speed work must not move them beyond the solver's tolerances).
"""

from __future__ import annotations

import argparse
import os
import pickle
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from arie_cli.cspace import analyze_region  # noqa: E402
from arie_cli.errors import ArieError  # noqa: E402
from arie_cli.pipeline import load_pair  # noqa: E402

PAIRS = ("b185", "crankshaft", "square", "keyed_shaft")


def _paths(name: str, tmp: Path) -> tuple[Path, Path]:
    if name != "b185":
        return ROOT / "parts" / name / "peg.step", ROOT / "parts" / name / "hole.step"
    here = Path("/tmp/b185")
    if (here / "peg.stl").exists() and (here / "hole.stl").exists():
        return here / "peg.stl", here / "hole.stl"
    sys.path.insert(0, str(ROOT / "tests" / "benchmarks"))
    from bench_analyze import build

    _, _, n0 = build(tmp, 1000)
    pp, hp, _ = build(tmp, int(1000 * 185_000 / n0))
    return pp, hp


def _numbers(res) -> dict:
    """The numbers of an analysis the kernel decides (stable points, radii, rotate-back)."""
    if isinstance(res, ArieError):
        return {"error": str(res)}
    out = {"exists": res.exists, "tilt": res.tilt_deg, "arie": []}
    for e in res.arie:
        out["arie"].append((e.exists, e.reason, e.stable_point_mm, e.capture_radius_mm,
                            e.lowest_point_depth_mm))
    rb = res.rotate_back
    if rb is not None:
        out["rb"] = (rb.steps, rb.tilts_deg, rb.stable_points_mm, rb.inserted_at_deg, rb.reason)
    return out


def _run(pair):
    try:
        return analyze_region(pair)
    except ArieError as e:
        return e


def _diff(a, b, path="") -> list[tuple[float, str]]:
    """(absolute difference, where) of every number that differs; strings must be equal."""
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        d = abs(a - b) if a != b else 0.0
        return [(d, path)] if d else []
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            out += _diff(a.get(k), b.get(k), f"{path}.{k}")
        return out
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)) and len(a) == len(b):
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += _diff(x, y, f"{path}[{i}]")
        return out
    return [] if a == b else [(float("inf"), f"{path}: {a!r} != {b!r}")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--pairs", default=",".join(PAIRS))
    ap.add_argument("--profile", default=None, help="cProfile one run of this pair to NAME.prof")
    ap.add_argument("--save", default=None)
    ap.add_argument("--compare", default=None)
    a = ap.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    saved = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.pairs.split(","):
            pair = load_pair(*_paths(name, Path(tmp)))
            best_w = best_c = float("inf")
            res = None
            for _ in range(a.repeat):
                t, c = time.perf_counter(), time.process_time()
                res = _run(pair)
                best_w = min(best_w, time.perf_counter() - t)
                best_c = min(best_c, time.process_time() - c)
            verdict = ("error: " + str(res)[:60]) if isinstance(res, ArieError) else \
                ("ARIE" if res.exists else "no ARIE")
            print(f"{name:12s} analyze_region wall {best_w:6.3f} s  CPU {best_c:6.3f} s  ({verdict})")
            saved[name] = _numbers(res)
            if a.profile == name:
                import cProfile

                cProfile.runctx("_run(pair)", globals(), {"pair": pair, "_run": _run},
                                f"{name}.prof")
    if a.save:
        Path(a.save).write_bytes(pickle.dumps(saved))
    if a.compare:
        ref = pickle.loads(Path(a.compare).read_bytes())
        for name in saved:
            d = _diff(ref.get(name), saved[name], name)
            worst = max(d, default=(0.0, ""))
            print(f"{name:12s} {len(d)} numbers differ; largest {worst[0]:.3g} at {worst[1]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
