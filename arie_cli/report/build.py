"""Everything the review page shows, computed once: the pair, the analysis and its plan, the
compiled programs with their manifest, the figures and (with trials) the simulation.

:func:`gather(request, progress) -> ReportData`; nothing is written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from arie_cli import ir
from arie_cli.errors import GeometryError, ProgramError
from arie_cli.options import RANGES, DesignOptions

# programs listed in the report, in this order (every back-end the strategy renders to)
REPORT_TARGETS = ("tp", "karel", "urscript", "json")


@dataclass(frozen=True)
class ReportRequest:
    """What to report on: a pair (PEG [HOLE]), the design options, the cell, the program name and
    header date (as `arie compile`), and ``trials`` simulated trials (0: no simulation) of
    ``seed``."""

    peg: Path
    hole: Path | None = None
    options: DesignOptions = field(default_factory=DesignOptions)
    cell_path: Path | None = None
    name: str | None = None
    date: str | None = None
    trials: int = 0
    seed: int = 0

    def __post_init__(self) -> None:
        if self.trials:
            RANGES["trials"].check(self.trials)
        RANGES["seed"].check(self.seed)


@dataclass(frozen=True)
class Simulation:
    trials: int
    successes: int
    wilson95: tuple[float, float]
    failures: dict
    max_force_n: float
    median_time_s: float | None
    uncertainty_deg: float
    uncertainty_mm: float
    seed: int
    trace_png: bytes


@dataclass(frozen=True)
class ReportData:
    request: ReportRequest
    pair: object                       # arie_cli.features.model.PairFeatures
    features: dict                     # arie_cli.pipeline.features_json(pair)
    result: object                     # arie_cli.cspace.analysis.CSpaceResult
    plan: object                       # arie_cli.cspace.plan.InsertionPlan
    strategy: ir.Strategy              # with its manifest (requires)
    texts: dict[str, str]              # target -> program text
    notes: tuple[str, ...]
    funnel_png: bytes
    simulation: Simulation | None
    date: str                          # "yy-mm-dd hh:mm:ss" (the programs' header date)


def _analyse(pair, opts: DesignOptions, say):
    """The analysis result (for the figures) and the plan it gives (the same plan as
    :func:`arie_cli.cspace.plan.plan_insertion`)."""
    from arie_cli.cspace import analyze_region
    from arie_cli.cspace.plan import plan_from_result, plan_insertion

    try:
        result = analyze_region(pair, tilt_deg=opts.tilt_deg, tilt_axis=opts.tilt_axis, friction=opts.friction,
                                uncertainty_deg=opts.uncertainty_deg, uncertainty_mm=opts.uncertainty_mm,
                                progress=say)
    except GeometryError:
        plan_insertion(pair, opts)      # raises the planner's own verdict for this pair
        raise
    return result, plan_from_result(pair, result, opts)


def _simulate(strategy: ir.Strategy, req: ReportRequest, say) -> Simulation:
    from arie_cli.sim.montecarlo import run_trials
    from arie_cli.sim.plot import render_png
    from arie_cli.sim.settings import SimSettings

    opts = req.options
    say(f"simulating {req.trials} trial(s), seed {req.seed}")
    summary = run_trials(strategy, req.trials, req.seed, settings=SimSettings(friction=strategy.analysis.friction),
                         uncertainty_deg=opts.uncertainty_deg, uncertainty_mm=opts.uncertainty_mm,
                         record_first=True)
    first = summary.results[0]
    title = (f"{strategy.name}: trial 0 ({first.verdict}), clearance {strategy.pair.clearance_mm:g} mm, "
             f"seed {req.seed}")
    png = render_png(first.series, title, {"arie": summary})
    return Simulation(summary.trials, summary.successes, summary.wilson95, dict(summary.failures),
                      summary.max_force_n, summary.median_time_s, opts.uncertainty_deg, opts.uncertainty_mm,
                      req.seed, png)


def gather(req: ReportRequest, progress: Callable[[str], None] | None = None) -> ReportData:
    """Analyse, plan, compile every back-end and (with trials) simulate the pair of ``req``."""
    from arie_cli.backends.lower import resolve_date
    from arie_cli.cell import load_cell
    from arie_cli.compiler import program_name, programs_for
    from arie_cli.cspace.plot import render as render_funnel
    from arie_cli.pipeline import features_json, load_pair

    say = progress or (lambda _m: None)
    opts = req.options
    cell = load_cell(req.cell_path)
    yy, hh = resolve_date(req.date)
    name = program_name(Path(req.peg), req.name)
    pair = load_pair(req.peg, req.hole, units=opts.units, peg_end=opts.peg_end, progress=say)
    say("analysing the constrained region")
    result, plan = _analyse(pair, opts, say)
    notes: list[str] = []
    try:
        compiled = programs_for(pair, plan, cell, name=name, targets=REPORT_TARGETS, date=req.date)
    except ProgramError as e:           # a back-end that cannot render this strategy (a cell key)
        compiled = programs_for(pair, plan, cell, name=name, targets=tuple(t for t in REPORT_TARGETS
                                                                          if t != "urscript"), date=req.date)
        notes.append(f"no URScript program: {e.problem}")
    say("drawing the funnel z*(x, y)")
    funnel = render_funnel(result)
    sim = _simulate(compiled.strategy, req, say) if req.trials else None
    return ReportData(req, pair, features_json(pair), result, plan, compiled.strategy, compiled.texts,
                      tuple(notes), funnel, sim, f"{yy} {hh}")


def path_frames(strategy: ir.Strategy) -> list[tuple[str, str, ir.Pose]]:
    """The poses O_p is expected to pass, in order: (step label, what, pose in the hole frame).
    A push is shown at the stable point the analysis expects (its commanded target lies below),
    a rotate-back step at the pose expected after it."""
    out: list[tuple[str, str, ir.Pose]] = []
    for i, s in enumerate(strategy.steps, 1):
        tag = f"{i} {s.kind.replace('_', ' ')}"
        if isinstance(s, (ir.Approach, ir.Tilt, ir.SlowDown, ir.Retract)):
            out.append((tag, s.remark, s.target))
        elif isinstance(s, ir.Push):
            out.append((tag, "expected stable point", s.expected_stop))
        elif isinstance(s, ir.YawAlign):
            out.extend((f"{tag} {k}/{len(s.poses)}", "yaw", p) for k, p in enumerate(s.poses, 1))
        elif isinstance(s, ir.YawProbe):
            out.extend((f"{tag} {k}/{len(s.expected)}", "yaw probe: expected corner contact", p)
                       for k, p in enumerate(s.expected, 1))
        elif isinstance(s, ir.RotateBack):
            out.extend((f"{tag} {k}/{len(s.expected)}", "expected after the step", p)
                       for k, p in enumerate(s.expected, 1))
        elif isinstance(s, ir.DepthCheck):
            out.append((tag, "expected inserted pose", s.expected))
    return out


def _outline(section, n: int = 48) -> list[list[float]]:
    if section.kind == "round" and section.diameter_mm:
        r = section.diameter_mm / 2.0
        return [[round(r * math.cos(2 * math.pi * k / n), 4), round(r * math.sin(2 * math.pi * k / n), 4)]
                for k in range(n)]
    return [[round(float(x), 4), round(float(y), 4)] for x, y in section.outline]


def scene(data: ReportData) -> dict:
    """The 3-D view's data: peg layers (peg frame), hole part (hole frame), frames of O_p (mm)."""
    pair = data.pair
    peg = [{"outline": _outline(layer.section), "z0": round(layer.z_start_mm, 4), "z1": round(layer.z_end_mm, 4)}
           for layer in pair.peg.layers]
    bore = _outline(pair.hole.section)
    top = [[round(float(x), 4), round(float(y), 4)] for x, y in pair.hole.top_outline] or \
        [[2 * x, 2 * y] for x, y in bore]
    frames = [{"label": f"{tag}: {what}", "m": [[round(v, 6) + 0.0 for v in row] for row in pose.matrix()]}
              for tag, what, pose in path_frames(data.strategy)]
    pts = [(f["m"][0][3], f["m"][1][3], f["m"][2][3]) for f in frames] + [(x, y, 0.0) for x, y in top]
    depth = float(pair.hole.depth_mm)
    zs = [p[2] for p in pts] + [-depth, max(p[2] for p in pts) + pair.peg.length_mm]
    span = max(max(abs(p[0]) for p in pts), max(abs(p[1]) for p in pts), (max(zs) - min(zs)) / 2.0, 1.0)
    return {"peg": peg, "hole": {"bore": bore, "top": top, "depth": round(depth, 4)}, "frames": frames,
            "scale": round(250.0 / span, 6), "center": [0.0, round((max(zs) + min(zs)) / 2.0, 4)]}


__all__ = ["ReportRequest", "ReportData", "Simulation", "gather", "path_frames", "scene", "REPORT_TARGETS"]
