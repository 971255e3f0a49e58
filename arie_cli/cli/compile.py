"""`arie compile PEG [HOLE]`: analyse a pair and write the FANUC TP, KAREL and JSON programs.

Only option parsing and printing live here; see :func:`compile_programs` for the library call.
Defaults: DIR is the current directory; NAME is the peg file's stem (its folder's name when the
stem is a generic ``peg``/``pair``/``part``), upper-cased and cut to a valid 8-character program
name. Files: DIR/NAME.ls, DIR/NAME.kl, DIR/NAME.json, written atomically (all or none), never
over existing files without --force.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Callable, Optional

import typer

from arie_cli.cli import app
from arie_cli.errors import InputError

_GENERIC_STEMS = {"peg", "pair", "part", "parts", "model", "assembly", "hole"}


def default_name(peg: Path) -> str:
    """The default program name for a peg file (sanitised, <= 8 chars)."""
    from arie_cli.backends.lower import sanitize_name

    p = Path(peg)
    stem = p.stem
    if stem.lower() in _GENERIC_STEMS and p.resolve().parent.name:
        stem = p.resolve().parent.name
    return sanitize_name(stem)


def parse_targets(text: str) -> tuple[str, ...]:
    from arie_cli.backends import TARGET_SUFFIX

    out: list[str] = []
    for t in (x.strip().lower() for x in text.split(",")):
        if not t:
            continue
        if t not in TARGET_SUFFIX:
            raise InputError(f"unknown target {t!r} in --targets (expected tp, karel, json)")
        if t not in out:
            out.append(t)
    if not out:
        raise InputError("--targets names no target (expected tp, karel, json)")
    return tuple(out)


def compile_programs(peg: Path, hole: Path | None = None, *, out_dir: Path = Path("."), name: str | None = None,
                     targets: tuple[str, ...] = ("tp", "karel", "json"), cell_path: Path | None = None,
                     tilt_deg: float | None = None, friction: float | None = None, units: str | None = None,
                     peg_end: str | None = None, force: bool = False, date: str | None = None,
                     progress: Callable[[str], None] | None = None) -> list[Path]:
    """Compile ``peg`` (+ ``hole``) into programs in ``out_dir``; returns the written paths.

    Everything is computed before anything is written; any ArieError leaves no file behind.
    """
    from arie_cli import tolerances as tol
    from arie_cli.backends import TARGET_SUFFIX, emit_all
    from arie_cli.backends.lower import resolve_date, sanitize_name
    from arie_cli.cell import load_cell
    from arie_cli.outputs import write_files
    from arie_cli.pipeline import load_pair
    from arie_cli.synthesis import make_plan, synthesize

    say = progress or (lambda _m: None)
    cell = load_cell(cell_path)
    if friction is not None and not (0.0 <= friction < 2.0):
        raise InputError(f"--friction {friction:g} is outside 0..2")
    if tilt_deg is not None and not (0.0 < tilt_deg < 45.0):
        raise InputError(f"--tilt {tilt_deg:g} deg is outside (0, 45)")
    resolve_date(date)                                   # validate early
    prog_name = sanitize_name(name) if name else default_name(peg)
    pair = load_pair(peg, hole, units=units, peg_end=peg_end, progress=say)
    say("analysing the constrained region")
    plan = make_plan(pair, tilt_deg=tilt_deg, friction=tol.DEFAULT_FRICTION if friction is None else friction)
    say(f"synthesising the {plan.case} strategy (tilt {plan.tilt_deg:.2f} deg)")
    strategy = synthesize(pair, plan, cell, name=prog_name, date=date or "")
    texts = emit_all(strategy, targets, date=date)
    files = {Path(out_dir) / f"{strategy.name}{TARGET_SUFFIX[t]}": text for t, text in texts.items()}
    say(f"writing {len(files)} file(s) to {out_dir}")
    return write_files(files, force=force)


@app.command("compile")
def compile_cmd(
    peg: Annotated[Path, typer.Argument(help="Peg part file (STEP or STL), or one file holding peg and hole.")],
    hole: Annotated[Optional[Path], typer.Argument(help="Hole part file (omit when PEG holds both bodies).")] = None,
    out_dir: Annotated[Path, typer.Option("-o", "--output", help="Output folder (default: the current folder).")] = Path("."),
    name: Annotated[Optional[str], typer.Option("--name", help="Program name (A-Z0-9_, <= 8 chars; default: from "
                                                               "the peg file name).")] = None,
    targets: Annotated[str, typer.Option("--targets", help="Comma-separated: tp, karel, json.")] = "tp,karel,json",
    cell: Annotated[Optional[Path], typer.Option("--cell", help="Cell parameters (TOML; see README).")] = None,
    tilt: Annotated[Optional[float], typer.Option("--tilt", help="Tilt angle in deg (default: chosen by the "
                                                                 "analysis from the contact, friction and "
                                                                 "uncertainty bounds; 19.2 deg for the "
                                                                 "crankshaft at mu 0.1).")] = None,
    friction: Annotated[Optional[float], typer.Option("--friction", help="Coulomb friction coefficient mu "
                                                                         "(default 0.1).")] = None,
    units: Annotated[Optional[str], typer.Option("--units", help="Units of STL coordinates: mm (default), "
                                                                 "inch or m.")] = None,
    peg_end: Annotated[Optional[str], typer.Option("--peg-end", help="Insertion end of the peg (see arie analyze).")] = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite existing programs.")] = False,
    date: Annotated[Optional[str], typer.Option("--date", help="Header date 'YYYY-MM-DD[ hh:mm:ss]' (default: "
                                                               "SOURCE_DATE_EPOCH, else 1970-01-01).")] = None,
) -> None:
    """Compile a peg-hole pair into FANUC TP (.ls), KAREL (.kl) and JSON programs."""
    import sys

    from rich.console import Console

    err = Console(stderr=True, highlight=False)
    show = sys.stderr.isatty()
    written = compile_programs(peg, hole, out_dir=out_dir, name=name, targets=parse_targets(targets),
                               cell_path=cell, tilt_deg=tilt, friction=friction, units=units, peg_end=peg_end,
                               force=force, date=date,
                               progress=(lambda m: err.print(f"[dim]{m}[/dim]")) if show else None)
    for p in written:
        print(p)
