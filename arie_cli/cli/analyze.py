"""`arie analyze PEG [HOLE]`: recognise the peg and the hole and print their features.

Logic lives in :mod:`arie_cli.pipeline`; this module parses options, builds the report
(:func:`build_report`, which later stages extend by merging their own dict) and prints it as a
rich table or, with ``--json``, as deterministic JSON on stdout.
"""

from __future__ import annotations

import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Optional

import typer

from arie_cli.cli import app
from arie_cli.cli.options import (
    Force, Friction, PegEnd, Tilt, TiltAxis, UncertaintyDeg, UncertaintyMm, Units,
)
from arie_cli.tolerances import DEFAULT_FRICTION, DEFAULT_UNCERTAINTY_DEG, DEFAULT_UNCERTAINTY_MM


def merge_into(doc: dict, extra: dict) -> dict:
    """Recursively merge ``extra`` into ``doc`` (dicts merge, anything else replaces); returns doc."""
    for k, v in extra.items():
        if isinstance(v, dict) and isinstance(doc.get(k), dict):
            merge_into(doc[k], v)
        else:
            doc[k] = v
    return doc


def build_report(pair, extra: dict | None = None) -> dict:
    """The analysis document: :func:`arie_cli.pipeline.features_json` plus ``extra`` merged in."""
    from arie_cli.pipeline import features_json

    doc = features_json(pair)
    if extra:
        merge_into(doc, extra)
    return doc


def dumps(doc: dict) -> str:
    """Deterministic JSON text (sorted keys, 2-space indent, trailing newline): the text of
    ``json.dumps(doc, indent=2, sort_keys=True, allow_nan=False)``, written faster
    (:mod:`arie_cli.jsontext`)."""
    from arie_cli.jsontext import dumps as json_text

    return json_text(doc) + "\n"


def _fmt(v, nd: int = 4) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{nd}f}"
    return str(v)


def _size(layer: dict) -> str:
    if layer["kind"] == "round":
        return f"d {layer['diameter_mm']:.4f}"
    return f"{layer['vertices']} corners, R {layer['circumradius_mm']:.4f}, r {layer['inradius_mm']:.4f}"


def render_table(doc: dict, console=None) -> None:
    """Print the report as rich tables (peg layers, hole, pair)."""
    from rich.console import Console
    from rich.table import Table

    con = console or Console(highlight=False)
    peg, hole, pair = doc["peg"], doc["hole"], doc["pair"]
    t = Table(title=f"peg: {peg['source']}  ({peg['kind']}, length {peg['length_mm']:.4f} mm)",
              title_justify="left")
    for col in ("layer", "kind", "size (mm)", "z from (mm)", "z to (mm)", "length (mm)"):
        t.add_column(col)
    for i, l in enumerate(peg["layers"], start=1):
        t.add_row(str(i), l["kind"], _size(l), _fmt(l["z_start_mm"]), _fmt(l["z_end_mm"]),
                  _fmt(l["length_mm"]))
    con.print(t)
    con.print(f"  axis {peg['axis']}, insertion end at {peg['insertion_end_mm']} mm (input coordinates)")
    h = Table(title=f"hole: {hole['source']}  ({hole['kind']}, "
                    f"{'through' if hole['through'] else 'blind'}, depth {hole['depth_mm']:.4f} mm)",
              title_justify="left")
    for col in ("step", "kind", "size (mm)", "z from (mm)", "z to (mm)", "length (mm)"):
        h.add_column(col)
    for i, l in enumerate(hole["layers"], start=1):
        h.add_row(str(i), l["kind"], _size(l), _fmt(l["z_start_mm"]), _fmt(l["z_end_mm"]),
                  _fmt(l["length_mm"]))
    con.print(h)
    ch = (f"chamfer {hole['chamfer_mm']:.4f} mm wide x {hole['chamfer_depth_mm']:.4f} mm deep"
          if hole["chamfer_mm"] else "no chamfer")
    con.print(f"  {ch}; axis {hole['axis']}, mouth centre at {hole['mouth_center_mm']} mm "
              "(input coordinates)")
    p = Table(title="pair", title_justify="left")
    p.add_column("convex")
    p.add_column("clearance (mm)")
    p.add_column("best yaw (deg)")
    p.add_row(_fmt(pair["convex"]), _fmt(pair["clearance_mm"], 6), _fmt(pair.get("best_yaw_deg"), 3))
    con.print(p)
    for note in pair.get("notes", []):
        con.print(f"  note: {note}")


def render_region_table(doc: dict, console=None) -> None:
    """Print the configuration-space part of the report: tilt, regions tried, rotate-back."""
    from rich.console import Console
    from rich.table import Table

    con = console or Console(highlight=False)
    con.print(f"tilt {doc['tilt_deg']:.3f} deg (minimum for a three-point contact "
              f"{doc['min_tilt_deg']:.3f} deg): {doc['tilt_reason']}; friction mu = {doc['friction']:g}")
    t = Table(title="regions tried (Algorithm 1)", title_justify="left")
    for col in ("stage", "subspace", "tilt (deg)", "yaw (deg)", "ARIE", "stable point O_p (mm)",
                "L_p depth (mm)", "capture r (mm)"):
        t.add_column(col, overflow="fold")
    for i, e in enumerate(doc["arie"], start=1):
        sp = e["stable_point_mm"]
        t.add_row(f"{i}: {e['stage']}", ",".join(e["subspace"]), _fmt(e["fixed"]["tilt_deg"], 3),
                  _fmt(e["fixed"]["yaw_deg"], 3), _fmt(e["exists"]),
                  "-" if sp is None else "[" + ", ".join(f"{v:.4f}" for v in sp) + "]",
                  _fmt(e["lowest_point_depth_mm"]), _fmt(e["capture_radius_mm"]))
    con.print(t)
    for i, e in enumerate(doc["arie"], start=1):
        con.print(f"  {i}: {e['reason']}")
    rb = doc["rotate_back"]
    if rb["steps"]:
        con.print(f"rotate back: {rb['steps']} steps of {rb['step_deg']:.3f} deg"
                  + (f", inserted at {rb['inserted_at_deg']:.3f} deg" if rb.get("inserted_at_deg") is not None
                     else "") + f" ({rb['reason']})")
    else:
        con.print(f"rotate back: none ({rb['reason']})")
    held = doc.get("held_yaw")
    if held is not None:
        con.print(f"held yaw (with yaw probes): {held['aim_deg']:+.3f} deg ({held['reason']})")


@app.command("analyze")
def analyze(
    peg: Annotated[Path, typer.Argument(help="Peg file (.stl, .step, .stp), or one file holding "
                                        "both the peg and the hole.")],
    hole: Annotated[Optional[Path], typer.Argument(help="Hole part file (omit when PEG holds "
                                                   "both bodies).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the analysis as JSON on stdout.")] = False,
    units: Units = None,
    peg_end: PegEnd = None,
    tilt: Tilt = None,
    tilt_axis: TiltAxis = "x",
    friction: Friction = DEFAULT_FRICTION,
    uncertainty_deg: UncertaintyDeg = DEFAULT_UNCERTAINTY_DEG,
    uncertainty_mm: UncertaintyMm = DEFAULT_UNCERTAINTY_MM,
    plot: Annotated[Optional[Path], typer.Option("--plot", help="Write a PNG of the constrained "
                                                 "region z*(x, y) with the stable point and basin "
                                                 "(and the depth-yaw curve for polygons).")] = None,
    features_only: Annotated[bool, typer.Option("--features-only", help="Stop after feature "
                                                "recognition (no configuration-space analysis).")] = False,
    force: Force = False,
) -> None:
    """Recognise the peg and the hole, then find the ARIE: tilt, stable points, capture radius."""
    from arie_cli.errors import OutputError
    from arie_cli.options import DesignOptions
    from arie_cli.pipeline import load_pair

    opts = DesignOptions(tilt_deg=tilt, tilt_axis=tilt_axis, friction=friction, uncertainty_deg=uncertainty_deg,
                         uncertainty_mm=uncertainty_mm, units=units, peg_end=peg_end)

    if plot is not None and plot.exists() and not force:
        raise OutputError("exists; use --force to overwrite", plot)
    with _progress() as say:
        pair = load_pair(peg, hole, units=opts.units, peg_end=opts.peg_end, progress=say)
        extra = None
        result = None
        if not features_only:
            from arie_cli.cspace import analyze_region

            result = analyze_region(pair, tilt_deg=opts.tilt_deg, tilt_axis=opts.tilt_axis,
                                    friction=opts.friction, uncertainty_deg=opts.uncertainty_deg,
                                    uncertainty_mm=opts.uncertainty_mm, progress=say)
            extra = result.to_json()
        if plot is not None:
            if result is None:
                raise OutputError("--plot needs the configuration-space analysis (drop --features-only)", plot)
            from arie_cli.cspace import plot as plot_region

            say(f"plotting to {plot}")
            plot_region(result, plot, force=force)
    doc = build_report(pair, extra)
    if as_json:
        sys.stdout.write(dumps(doc))
    else:
        render_table(doc)
        if extra is not None:
            render_region_table(doc)


@contextmanager
def _progress():
    """A rich status line on stderr while the analysis runs (only on a terminal)."""
    if not sys.stderr.isatty():
        yield lambda _msg: None
        return
    from rich.console import Console

    con = Console(stderr=True)
    with con.status("analysing ...") as status:
        yield lambda msg: status.update(str(msg))
