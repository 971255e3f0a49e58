"""Benchmark: `arie compile` on the crankshaft STEP pair, process start to files written.

Target: at most 2 s wall on the project machine (2 cores). Run on demand:

    python tests/benchmarks/bench_compile.py [--runs 5]

Prints each run's wall time, the median and the best, and exits 1 when the median is over the
target. Not part of the test suite (no timed assertions there).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TARGET_S = 2.0


def precompile_checkout() -> None:
    """Write the bytecode of the checkout's package (``arie_cli/**/__pycache__``, ignored by
    git), as ``pip install .`` does for an installed copy, before timing fresh processes of it.
    Python reads existing bytecode even when PYTHONDONTWRITEBYTECODE is set (this project's
    machines set it); it only never writes it, so without this step every timed run of the
    checkout recompiled its ~67 modules (~0.1 s), a cost the installed command does not pay.
    Stale files cannot be read: Python checks each against its source's mtime and size."""
    import compileall

    compileall.compile_dir(str(ROOT / "arie_cli"), quiet=1)


def phases() -> None:
    """One in-process compile, timed per phase (what the wall time is spent on)."""
    code = (
        "import time, tempfile; from pathlib import Path; t0 = time.perf_counter()\n"
        "from arie_cli.pipeline import load_pair; from arie_cli.cspace.plan import plan_insertion; from arie_cli.synthesis import synthesize\n"
        "from arie_cli.backends import emit_all; from arie_cli.outputs import write_files; t1 = time.perf_counter()\n"
        f"pair = load_pair(Path({str(ROOT / 'parts/crankshaft/peg.step')!r}), "
        f"Path({str(ROOT / 'parts/crankshaft/hole.step')!r})); t2 = time.perf_counter()\n"
        "plan = plan_insertion(pair); t3 = time.perf_counter()\n"
        "texts = emit_all(synthesize(pair, plan, None, name='CRANK')); t4 = time.perf_counter()\n"
        "d = Path(tempfile.mkdtemp()); write_files({d / ('CRANK.' + k): v for k, v in texts.items()}); "
        "t5 = time.perf_counter()\n"
        "print(f'phases: imports {t1-t0:.3f} s, ingest {t2-t1:.3f} s, analysis {t3-t2:.3f} s, '"
        "f'synthesis+render {t4-t3:.3f} s, write {t5-t4:.3f} s')\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(ROOT)))
    print(r.stdout.strip() or r.stderr.strip())


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    crank = ROOT / "parts" / "crankshaft"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    precompile_checkout()
    times = []
    for i in range(args.runs):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-m", "arie_cli", "compile", str(crank / "peg.step"),
                                str(crank / "hole.step"), "-o", out], capture_output=True, text=True, env=env)
            dt = time.perf_counter() - t0
            if r.returncode != 0:
                print(r.stderr, file=sys.stderr)
                return 2
            assert len(os.listdir(out)) == 3
        times.append(dt)
        print(f"run {i + 1}: {dt:.3f} s")
    phases()
    med = statistics.median(times)
    print(f"median {med:.3f} s, best {min(times):.3f} s (target <= {TARGET_S:.1f} s)")
    return 0 if med <= TARGET_S else 1


if __name__ == "__main__":
    sys.exit(main())
