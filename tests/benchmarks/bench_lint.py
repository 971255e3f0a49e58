"""Benchmark: `arie lint` on a large generated TP (.ls) program and a large KAREL (.kl) program.

Target (issue 9): at least 5 MB/s and under 10 bytes of peak memory per input byte on a 50 MB
.ls file. Run on demand (not part of the test suite, no timed assertions there):

    python tests/benchmarks/bench_lint.py [--mb 50] [--karel-mb 20] [--profile]

Three inputs are written to a temporary directory:

* ``BENCHREP.ls``: the motion block of an `arie compile` program (soft float on, contact
  motions, follow up, depth check, soft float off) repeated until the file has ``--mb`` MB,
  every line renumbered -- many identical line bodies, as in a long generated program;
* ``BENCHUNQ.ls``: the same size, but every motion goes to its own P[n] with its own /POS
  entry, so no two motion lines are alike and most of the bytes are /POS data;
* ``benchkl.kl``: a KAREL program whose main body repeats a block of statements (MOVE,
  IF/ELSE, FOR, SELECT, WHILE, REPEAT, one-line blocks) until it has ``--karel-mb`` MB.

Apart from the line-count error (more than 9999 lines) the files are valid. Each is linted by
``python -m arie_cli lint`` in a child process; the script prints the wall and CPU time and
MB/s, the child's peak RSS and RSS per input byte, the number of findings and the first few.
It exits 1 when a .ls input misses the target; the speed is judged on CPU time, which on a
quiet machine is the wall time and on a shared one is not inflated by other processes.
``--profile`` also runs cProfile on each file in-process and prints the top functions.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TARGET_MB_S = 5.0
TARGET_BYTES_PER_BYTE = 10.0

if str(ROOT / "tests") not in sys.path:
    sys.path.insert(0, str(ROOT / "tests"))
from test_lint_support import HEADER  # noqa: E402 - the lint tests' TP header, one copy


_POS = """P[{n}]{{
   GP1:
\tUF : 1, UT : 1,\t\tCONFIG : 'N U T, 0, 0, 0',
\tX =      .000  mm,\tY =   {y:7.3f}  mm,\tZ =   {z:7.3f}  mm,
\tW =   {w:7.3f} deg,\tP =      .000 deg,\tR =      .000 deg
}};
"""


def _block(p: list[int]) -> list[str]:
    """One insertion of the crankshaft program (`arie compile` output), positions ``p``."""
    return [
        "!approach above the hole",
        f"L P[{p[0]}] 100mm/sec FINE",
        "!tilt 19.2 deg about x",
        f"L P[{p[1]}] 10mm/sec FINE",
        "!slow down 5 mm above",
        f"L P[{p[2]}] 100mm/sec FINE",
        "!soft float on",
        "SOFTFLOAT[1]",
        "!stage 1: push to stable point",
        f"L P[{p[3]}] 2mm/sec FINE",
        "!stage 1: rotate back to 0.0",
        *(f"L P[{n}] 2mm/sec FINE" for n in p[4:]),
        "!depth check 12.0 mm",
        "FOLLOW UP",
        "PR[90]=LPOS",
        "R[151]=PR[90,3]+12.000",
        "R[151]=(ABS[R[151]])",
        "IF R[151]>0.500,JMP LBL[90]",
        "!soft float off",
        "SOFTFLOAT END",
    ]


_TAIL = ["R[150]=1", "END", "LBL[90:ARIE FAILED]", "FOLLOW UP", "SOFTFLOAT END", "PR[90]=LPOS",
         "PR[90,3]=PR[90,3]+30.000", "L PR[90] 10mm/sec FINE", "L P[1] 20mm/sec FINE",
         "R[150]=2", "MESSAGE[ARIE INSERT FAILED]", "ABORT"]


def _mn(k: int, body: str) -> str:
    if body[:2] in ("J ", "L ", "C "):
        return f"{k:4d}:{body} ;\n"
    return f"{k:4d}:  {body} ;\n"


def make_tp(path: Path, size: int, unique: bool) -> None:
    """Write a TP program of about ``size`` bytes (see the module docstring)."""
    per_pos = len(_POS.format(n=100000, y=0.0, z=0.0, w=0.0))
    bodies = ["!ARIE lint benchmark", "UFRAME_NUM=1", "UTOOL_NUM=1", "R[150]=0"]
    n_pos = 0 if unique else 14
    est = 0
    while est < size:
        if unique:
            block = _block(list(range(n_pos + 1, n_pos + 15)))
            n_pos += 14
            est += 14 * per_pos
        else:
            block = _block(list(range(1, 15)))
        bodies += block
        est += sum(len(b) + 10 for b in block)
    bodies += _TAIL
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write(HEADER.format(name=path.stem.upper(), comment="lint benchmark", count=len(bodies)))
        for k, b in enumerate(bodies, 1):
            f.write(_mn(k, b))
        f.write("/POS\n")
        for n in range(1, n_pos + 1):
            f.write(_POS.format(n=n, y=0.5 - n % 7 * 0.05, z=50.0 - n % 13, w=n % 20 * 0.96))
        f.write("/END\n")


_KL_HEAD = """PROGRAM benchkl
%COMMENT = 'lint bench'
%NOLOCKGROUP
CONST
  N_PTS = 14
VAR
  pts : ARRAY[N_PTS] OF XYZWPR
  cur : XYZWPR
  i, j, stat : INTEGER
  dev : REAL
  msg : STRING[24]
  done : BOOLEAN
ROUTINE fail_out FROM benchkl
BEGIN
"""

_KL_BLOCK = """  -- block {k}: approach, contact, depth check
  $GROUP[1].$SPEED = 100.0
  MOVE TO pts[1]
  FOR i = 1 TO N_PTS DO
    $GROUP[1].$SPEED = 2.0 * i
    MOVE TO pts[i]
  ENDFOR
  cur = CURPOS(0, 0)
  dev = ABS((cur.z + 12.000) * (cur.y - 0.5) / 2)
  IF dev > 0.500 THEN
    fail_out
  ELSE
    SET_INT_REG(150, 1, stat)
  ENDIF
  SELECT stat OF
    CASE(1):
      msg = 'one; two'
    CASE(2, 3):
      msg = 'more -- not a comment'
    ELSE:
      msg = 'many'
  ENDSELECT
  j = 0
  WHILE j < 3 DO
    j = j + 1
  ENDWHILE
  REPEAT
    j = j - 1
  UNTIL j <= 0
  IF j = 0 THEN done = TRUE; ENDIF
  FOR i = 1 TO 3 DO j = j + i; ENDFOR
  WRITE TPERROR('block done; ', j, CR)  -- trailing comment; with a semicolon
"""

_KL_TAIL = """END benchkl
ROUTINE fail_out
BEGIN
  WRITE TPERROR('ARIE INSERT FAILED', CR)
  ABORT
END fail_out
"""


def make_karel(path: Path, size: int) -> None:
    """Write a KAREL program of about ``size`` bytes (see the module docstring)."""
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write(_KL_HEAD)
        n = len(_KL_HEAD)
        k = 0
        while n < size:
            k += 1
            block = _KL_BLOCK.format(k=k)
            f.write(block)
            n += len(block)
        f.write(_KL_TAIL)


def run_lint(path: Path) -> dict:
    """``python -m arie_cli lint path`` in a child: wall and CPU time, peak RSS, output."""
    import resource

    env = dict(os.environ, PYTHONPATH=str(ROOT))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "arie_cli", "lint", str(path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    out, err = proc.communicate()
    dt = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    # ru_maxrss of the children is the largest child's so far (Linux: kilobytes)
    return {"seconds": dt, "cpu": cpu, "rss": after.ru_maxrss * 1024, "rc": proc.returncode,
            "stdout": out.decode("latin-1"), "stderr": err.decode("latin-1")}


def baseline_rss() -> int:
    """Peak RSS of ``arie lint`` on a tiny file: the interpreter and imports."""
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "tiny.kl"
        p.write_text("PROGRAM tiny\nBEGIN\nEND tiny\n")
        return run_lint(p)["rss"]


def profile(path: Path, top: int) -> None:
    from arie_cli.lint import lint_file

    pr = cProfile.Profile()
    pr.enable()
    lint_file(path)
    pr.disable()
    pstats.Stats(pr).sort_stats("tottime").print_stats(top)


def report(path: Path, r: dict, base_rss: int) -> bool:
    size = path.stat().st_size
    mb = size / 1e6
    lines = r["stdout"].splitlines()
    mb_s = mb / r["seconds"]
    per_byte = r["rss"] / size
    ok = r["rc"] in (0, 1) and "Traceback" not in r["stderr"]
    print(f"{path.name}: {mb:.1f} MB in {r['seconds']:.2f} s wall = {mb_s:.2f} MB/s "
          f"({r['cpu']:.2f} s CPU = {mb / r['cpu']:.2f} MB/s), peak RSS {r['rss'] / 1e6:.0f} MB "
          f"= {per_byte:.2f} bytes per input byte (interpreter and imports alone: "
          f"{base_rss / 1e6:.0f} MB); exit {r['rc']}, {len(lines)} findings")
    for line in lines[:5]:
        print("   ", line[:160])
    if not ok:
        print(r["stderr"][-2000:], file=sys.stderr)
    if path.suffix == ".kl":
        return ok                       # the targets are for TP files
    return ok and mb / r["cpu"] >= TARGET_MB_S and per_byte < TARGET_BYTES_PER_BYTE


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--mb", type=float, default=50.0, help="size of each .ls file (MB)")
    ap.add_argument("--karel-mb", type=float, default=20.0, help="size of the .kl file (MB)")
    ap.add_argument("--only", choices=("rep", "unq", "kl"), action="append",
                    help="lint only these inputs (repeatable)")
    ap.add_argument("--profile", action="store_true", help="also cProfile each input")
    ap.add_argument("--top", type=int, default=25, help="functions shown by --profile")
    ap.add_argument("--keep", metavar="DIR", help="write the inputs here and keep them")
    args = ap.parse_args()
    only = set(args.only or ("rep", "unq", "kl"))
    tmp = None
    if args.keep:
        d = Path(args.keep)
        d.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory()
        d = Path(tmp.name)
    inputs = []
    if "rep" in only:
        inputs.append(d / "BENCHREP.ls")
        make_tp(inputs[-1], int(args.mb * 1e6), unique=False)
    if "unq" in only:
        inputs.append(d / "BENCHUNQ.ls")
        make_tp(inputs[-1], int(args.mb * 1e6), unique=True)
    if "kl" in only:
        inputs.append(d / "benchkl.kl")
        make_karel(inputs[-1], int(args.karel_mb * 1e6))
    ok = True
    for p in inputs:
        # a small fresh interpreter per input: ru_maxrss of its children is the lint's own
        # (a child forked from this process would first count this process's pages)
        r = subprocess.run([sys.executable, __file__, "--_one", str(p)],
                           env=dict(os.environ, PYTHONPATH=str(ROOT)))
        ok = ok and r.returncode == 0
        if args.profile:
            profile(p, args.top)
    if tmp is not None:
        tmp.cleanup()
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--_one":      # internal: main() runs one input
        base = baseline_rss()            # first: ru_maxrss is the largest child so far
        path = Path(sys.argv[2])
        sys.exit(0 if report(path, run_lint(path), base) else 1)
    sys.exit(main())
