"""`arie compile PEG [HOLE]`: analyse a pair and write the FANUC TP, KAREL and JSON programs.

Only option parsing and printing live here; the library call is
:func:`arie_cli.compiler.compile_programs`. Defaults: DIR is the current directory; NAME is the
peg file's stem (its folder's name when the stem is a generic ``peg``/``pair``/``part``),
upper-cased and cut to a valid 8-character program name. Files: DIR/NAME.ls, DIR/NAME.kl,
DIR/NAME.json, written atomically (all or none), never over existing files without --force.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from arie_cli import tolerances as tol
from arie_cli.cli import app
from arie_cli.cli.options import (
    CellFile, Force, Friction, HeaderDate, PegEnd, Tilt, TiltAxis, UncertaintyDeg, UncertaintyMm, Units,
)


@app.command("compile")
def compile_cmd(
    peg: Annotated[Path, typer.Argument(help="Peg part file (STEP or STL), or one file holding peg and hole.")],
    hole: Annotated[Optional[Path], typer.Argument(help="Hole part file (omit when PEG holds both bodies).")] = None,
    out_dir: Annotated[Path, typer.Option("-o", "--output", help="Output folder (default: the current folder).")] = Path("."),
    name: Annotated[Optional[str], typer.Option("--name", help="Program name (A-Z0-9_, starting with a letter, "
                                                               "<= 8 chars; default: from the peg file name).")] = None,
    targets: Annotated[str, typer.Option("--targets", help="Comma-separated: tp, karel, json, urscript (Universal Robots "
                                                          ".script; not in the default).")] = "tp,karel,json",
    cell: CellFile = None,
    tilt: Tilt = None,
    tilt_axis: TiltAxis = "x",
    friction: Friction = tol.DEFAULT_FRICTION,
    uncertainty_deg: UncertaintyDeg = tol.DEFAULT_UNCERTAINTY_DEG,
    uncertainty_mm: UncertaintyMm = tol.DEFAULT_UNCERTAINTY_MM,
    units: Units = None,
    peg_end: PegEnd = None,
    force: Force = False,
    date: HeaderDate = None,
) -> None:
    """Compile a peg-hole pair into FANUC TP (.ls), KAREL (.kl) and JSON programs."""
    import sys

    from arie_cli.compiler import compile_pair, parse_targets
    from arie_cli.manifest import manifest_lines
    from arie_cli.options import DesignOptions

    opts = DesignOptions(tilt_deg=tilt, tilt_axis=tilt_axis, friction=friction, uncertainty_deg=uncertainty_deg,
                         uncertainty_mm=uncertainty_mm, units=units, peg_end=peg_end)
    progress = None
    if sys.stderr.isatty():             # progress lines for a person; rich only then (its import costs)
        from rich.console import Console

        err = Console(stderr=True, highlight=False)
        progress = lambda m: err.print(f"[dim]{m}[/dim]")  # noqa: E731
    result = compile_pair(peg, hole, options=opts, out_dir=out_dir, name=name, targets=parse_targets(targets),
                          cell_path=cell, force=force, date=date, progress=progress)
    for p in result.paths:
        print(p)
    # the manifest follows the file list, on stderr: stdout stays one written path a line
    sys.stdout.flush()
    for line in manifest_lines(result.requires, [p.name for p in result.paths]):
        print(line, file=sys.stderr)
