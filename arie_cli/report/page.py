"""The review page: one self-contained HTML file from a :class:`~arie_cli.report.build.ReportData`.

Everything is inline -- the CSS, the viewer script (``view3d.js``, hand-written, no library), the
figures as ``data:image/png`` URIs and the scene as JSON -- so the page makes no request when it
is opened. Web addresses (the manifest's sources) are shown without their scheme: the page holds
no ``http://`` or ``https://`` reference at all; the JSON program and ``docs/controller-options.md``
keep them whole. Same inputs, same bytes: no clock, fixed number formats, sorted keys.
"""

from __future__ import annotations

import base64
import json
import math
import re
from functools import lru_cache
from pathlib import Path

from arie_cli import ir
from arie_cli.errors import OutputError
from arie_cli.report.build import ReportData, path_frames, scene

_HERE = Path(__file__).resolve().parent
_SCHEME = re.compile(r"\bhttps?://", re.IGNORECASE)
MAX_BYTES = 5_000_000          # the page must stay below this (assets inline)


def noscheme(text: str) -> str:
    """``text`` with every ``http://`` / ``https://`` removed (the address stays readable)."""
    return _SCHEME.sub("", str(text))


@lru_cache(maxsize=1)
def _environment():
    import jinja2

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(_HERE)), autoescape=True,
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True)
    env.filters["noscheme"] = noscheme
    env.filters["mm"] = lambda v, d=3: "-" if v is None else f"{float(v) + 0.0:.{d}f}"
    return env


def _png(data: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


def _pose(p: ir.Pose) -> str:
    return (f"({p.x_mm + 0.0:.3f}, {p.y_mm + 0.0:.3f}, {p.z_mm + 0.0:.3f}) mm, "
            f"W {p.w_deg + 0.0:.2f} P {p.p_deg + 0.0:.2f} R {p.r_deg + 0.0:.2f} deg")


def _step_rows(strategy: ir.Strategy) -> list[dict]:
    """One row a step: what it does, where it sends O_p and where O_p is expected to be."""
    frames = path_frames(strategy)
    first_frame: dict[int, int] = {}
    for k, (tag, _, _) in enumerate(frames):
        first_frame.setdefault(int(tag.split()[0]), k)
    rows = []
    for i, s in enumerate(strategy.steps, 1):
        cmd = exp = ""
        speed = force = "-"
        if isinstance(s, (ir.Approach, ir.SlowDown, ir.Retract)):
            cmd, exp, speed = _pose(s.target), _pose(s.target), f"{s.speed_mm_s:g} mm/s"
        elif isinstance(s, ir.Tilt):
            cmd, exp, speed = _pose(s.target), _pose(s.target), f"{s.speed_deg_s:g} deg/s"
        elif isinstance(s, ir.SoftFloatOn):
            cmd = f"float {', '.join(s.floating_axes)} (condition {s.condition_number})"
        elif isinstance(s, ir.SoftFloatOff):
            cmd = "soft float off" + (" after follow-up" if s.follow_up else "")
        elif isinstance(s, ir.Push):
            cmd = f"to {_pose(s.target)} ({s.stop_condition}, travel {s.travel_mm:.3f} mm)"
            exp = f"{_pose(s.expected_stop)} +- {s.stop_tolerance_mm:g} mm"
            speed, force = f"{s.speed_mm_s:g} mm/s", f"{s.force_cap_n:g} N"
        elif isinstance(s, ir.YawAlign):
            cmd = f"+-{s.sweep_deg:g} deg about the peg axis in {len(s.poses)} poses"
            exp = f"{_pose(s.poses[-1])}, drop about {s.expected_drop_mm:.3f} mm"
            speed, force = f"{s.speed_deg_s:g} deg/s", f"{s.force_cap_n:g} N"
        elif isinstance(s, ir.YawProbe):
            cmd = (f"{len(s.targets)} mirrored corner pushes with the turn about the peg axis free "
                   f"(condition {s.condition_number}), {s.dwell_s:g} s each, start turns "
                   + ", ".join(f"{b:+.2f}" for b in s.bias_deg) + " deg; the mean turn is kept")
            exp = "; ".join(_pose(p) for p in s.expected)
            speed, force = f"{s.speed_mm_s:g} mm/s", f"{s.force_cap_n:g} N"
        elif isinstance(s, ir.RotateBack):
            cmd = f"{s.steps} steps of {s.delta_deg:g} deg about {s.axis}, held {s.hold_mm:g} mm below"
            exp = "; ".join(_pose(p) for p in s.expected)
            speed, force = f"{s.speed_deg_s:g} deg/s", f"{s.force_cap_n:g} N"
        elif isinstance(s, ir.DepthCheck):
            cmd = f"within {s.tolerance_mm:g} mm along Z_h"
            exp = _pose(s.expected)
        rows.append({"n": i, "stage": s.stage, "kind": s.kind.replace("_", " "), "remark": s.remark,
                     "command": cmd, "expected": exp, "speed": speed, "force": force,
                     "frame": first_frame.get(i)})
    return rows


def _capture(data: ReportData) -> dict:
    """The capture radius against the robot's stated accuracy (the design uncertainty)."""
    opts = data.request.options
    r = float(data.plan.capture_radius_mm)
    u = float(opts.uncertainty_mm)
    worst = u * math.sqrt(2.0)          # dx, dy each within +-u: the corner of the square
    return {"radius": r, "u": u, "worst": worst, "covers": r >= worst, "margin": r - worst,
            "tilt": float(data.plan.tilt_deg), "u_deg": float(opts.uncertainty_deg),
            "chamfer": float(data.pair.hole.chamfer_mm)}


def _json_script(obj) -> str:
    """JSON safe inside a <script> element."""
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def render_page(data: ReportData) -> str:
    """The HTML text of the review page."""
    from arie_cli.backends import TARGET_SUFFIX

    s = data.strategy
    files = [(f"{s.name}{TARGET_SUFFIX[t]}", t, data.texts[t]) for t in ("tp", "karel", "urscript", "json")
             if t in data.texts]
    sim = data.simulation
    html = _environment().get_template("page.html.j2").render(
        d=data, s=s, f=data.features, plan=data.plan, opts=data.request.options, cell=s.cell,
        rows=_step_rows(s), capture=_capture(data), sim=sim,
        sim_png=_png(sim.trace_png) if sim else "", funnel_png=_png(data.funnel_png),
        files=files, requires=s.requires, scene=_json_script(scene(data)),
        script=(_HERE / "view3d.js").read_text(encoding="utf-8"), style=(_HERE / "page.css").read_text(encoding="utf-8"),
        sources=[str(p) for p in (data.request.peg, data.request.hole) if p is not None])
    html = noscheme(html)               # any address in a note or a listing, too
    size = len(html.encode("utf-8"))
    if size > MAX_BYTES:                # pragma: no cover - the figures are ~100 kB each
        raise OutputError(f"the report would be {size} bytes, over the {MAX_BYTES} limit")
    return html


__all__ = ["render_page", "noscheme", "MAX_BYTES"]
