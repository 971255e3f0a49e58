"""Shared ``Annotated`` option aliases: every command that takes an option takes it from here, with
the same flag, help, default and range (the ranges are :data:`arie_cli.options.RANGES`).

A value out of range or not a number is a usage error (click's usage message, exit 2), raised
while the command line is parsed, before any file is read.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Callable, Optional

import typer

from arie_cli import tolerances as tol
from arie_cli.options import RANGES, TILT_AXES, peg_end_choices, unit_choices


def _number(key: str) -> Callable[[str], float]:
    rng = RANGES[key]

    def parse(text: str):
        if isinstance(text, (int, float)) and not isinstance(text, bool):
            value = text
        else:
            try:
                value = int(text, 10) if rng.integer else float(text)
            except (TypeError, ValueError):
                kind = "a whole number" if rng.integer else "a number"
                raise typer.BadParameter(f"{text!r} is not {kind}") from None
        why = rng.problem(value)
        if why is not None:
            raise typer.BadParameter(why)
        return value

    parse.__name__ = f"parse_{key}"
    return parse


def _choice(what: str, choices: Callable[[], tuple[str, ...]]) -> Callable[[str], str]:
    def parse(text: str) -> str:
        if text not in choices():
            raise typer.BadParameter(f"{text!r} is not one of {', '.join(choices())}")
        return text

    parse.__name__ = f"parse_{what}"
    return parse


def _help(key: str, text: str) -> str:
    return f"{text} Range {RANGES[key].text()}."


# --- design options (analyze, compile, simulate) ---------------------------------------------
# Optional so that a command can tell "not given" from the default (simulate of a JSON program
# takes the program's recorded options then); each command states its default.
Tilt = Annotated[Optional[float], typer.Option(
    "--tilt", metavar="DEG", parser=_number("tilt_deg"),
    help=_help("tilt_deg", "Force the tilt theta_r (default: chosen by the analysis from the "
                           "contact, friction and uncertainty bounds; 19.2 deg for the crankshaft "
                           "at mu 0.1)."))]
TiltAxis = Annotated[Optional[str], typer.Option(
    "--tilt-axis", metavar="x|y", parser=_choice("tilt_axis", lambda: TILT_AXES),
    help="Tilt about X_h (x) or Y_h (y).")]
Friction = Annotated[Optional[float], typer.Option(
    "--friction", metavar="MU", parser=_number("friction"),
    help=_help("friction", "Coulomb friction coefficient between peg and hole (simulate of a JSON "
                           "program: the program's by default; 0 = the paper's frictionless "
                           "geometry)."))]
UncertaintyDeg = Annotated[Optional[float], typer.Option(
    "--uncertainty-deg", metavar="DEG", parser=_number("uncertainty_deg"),
    help=_help("uncertainty_deg", f"Orientation uncertainty of the robot about X and Y."))]
UncertaintyMm = Annotated[Optional[float], typer.Option(
    "--uncertainty-mm", metavar="MM", parser=_number("uncertainty_mm"),
    help=_help("uncertainty_mm", f"Position uncertainty of the robot in x, y, z."))]
Units = Annotated[Optional[str], typer.Option(
    "--units", metavar="UNIT", parser=_choice("units", unit_choices),
    help="Units of STL coordinates: mm (default), inch or m. STEP carries its own.")]
PegEnd = Annotated[Optional[str], typer.Option(
    "--peg-end", metavar="END", parser=_choice("peg_end", peg_end_choices),
    help="Insertion end of the peg: -z, +z, -x, +x, -y, +y (the end pointing that way in input "
         "coordinates), small or large. Default: the smaller end layer, else the end facing the "
         "hole (one file), else -z.")]
CellFile = Annotated[Optional[Path], typer.Option(
    "--cell", metavar="FILE", help="Cell parameters (TOML; see README).")]

# --- simulation ------------------------------------------------------------------------------
Trials = Annotated[int, typer.Option(
    "--trials", metavar="N", parser=_number("trials"), help=_help("trials", "Trials per strategy."))]
Seed = Annotated[int, typer.Option(
    "--seed", metavar="S", parser=_number("seed"), help=_help("seed", "Seed of the random robot errors."))]
Workers = Annotated[int, typer.Option(
    "--workers", metavar="K", parser=_number("workers"), help=_help("workers", "Parallel worker processes."))]
DesignUncertaintyDeg = Annotated[Optional[float], typer.Option(
    "--design-uncertainty-deg", metavar="DEG", parser=_number("uncertainty_deg"),
    help=_help("uncertainty_deg", "Design the program of a pair for this orientation uncertainty "
                                  "(default: the simulated --uncertainty-deg)."))]
DesignUncertaintyMm = Annotated[Optional[float], typer.Option(
    "--design-uncertainty-mm", metavar="MM", parser=_number("uncertainty_mm"),
    help=_help("uncertainty_mm", "Design the program of a pair for this position uncertainty "
                                 "(default: the simulated --uncertainty-mm)."))]
Iterations = Annotated[Optional[int], typer.Option(
    "--iterations", metavar="N", parser=_number("iterations"),
    help=_help("iterations", f"Solver iterations (default {tol.SIM_SOLVER_ITERATIONS}; 200 for final "
                             "figures)."))]

# --- outputs ---------------------------------------------------------------------------------
Force = Annotated[bool, typer.Option("--force", help="Overwrite existing output files.")]
HeaderDate = Annotated[Optional[str], typer.Option("--date", help="Header date 'YYYY-MM-DD[ hh:mm:ss]' (default: "
                                                                  "SOURCE_DATE_EPOCH, else 1970-01-01).")]

__all__ = ["Tilt", "TiltAxis", "Friction", "UncertaintyDeg", "UncertaintyMm", "Units", "PegEnd",
           "CellFile", "Trials", "Seed", "Workers", "DesignUncertaintyDeg", "DesignUncertaintyMm", "Iterations",
           "Force", "HeaderDate"]
