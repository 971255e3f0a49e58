"""`arie report PEG [HOLE] -o FILE.html [--trials N]`: the review page of a pair.

Only option parsing and printing live here; the library call is
:func:`arie_cli.report.write_report`. The design options, the cell file, ``--name`` and
``--date`` are those of `arie compile` (the page shows the programs it would write); ``--trials``
and ``--seed`` those of `arie simulate`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from arie_cli import tolerances as tol
from arie_cli.cli import app
from arie_cli.cli.options import (
    CellFile, Force, Friction, HeaderDate, PegEnd, Seed, Tilt, TiltAxis, Trials, UncertaintyDeg, UncertaintyMm,
    Units,
)


@app.command("report")
def report_cmd(
    peg: Annotated[Path, typer.Argument(help="Peg part file (STEP or STL), or one file holding peg and hole.")],
    hole: Annotated[Optional[Path], typer.Argument(help="Hole part file (omit when PEG holds both bodies).")] = None,
    out: Annotated[Path, typer.Option("-o", "--output", help="The HTML page to write (.html).")] = Path("report.html"),
    trials: Trials = None,             # None: no simulation on the page
    seed: Seed = 0,
    name: Annotated[Optional[str], typer.Option("--name", help="Program name (as arie compile).")] = None,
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
    """Write one self-contained HTML review page of a pair: features, funnel, strategy, 3-D view,
    simulation, controller needs and programs."""
    import sys

    from rich.console import Console

    from arie_cli.options import DesignOptions
    from arie_cli.report import ReportRequest, write_report

    opts = DesignOptions(tilt_deg=tilt, tilt_axis=tilt_axis, friction=friction, uncertainty_deg=uncertainty_deg,
                         uncertainty_mm=uncertainty_mm, units=units, peg_end=peg_end)
    err = Console(stderr=True, highlight=False)
    show = sys.stderr.isatty()
    req = ReportRequest(peg, hole, options=opts, cell_path=cell, name=name, date=date, trials=trials or 0, seed=seed)
    path = write_report(req, out, force=force, progress=(lambda m: err.print(f"[dim]{m}[/dim]")) if show else None)
    print(path)
