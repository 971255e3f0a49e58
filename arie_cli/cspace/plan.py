"""The analysis' answer to synthesis: a typed, frozen :class:`InsertionPlan`.

:func:`plan_insertion(pair, options) -> InsertionPlan` runs Algorithm 1
(:func:`arie_cli.cspace.analysis.analyze_region`) with the design options and turns its result
into what a program needs, per stage: the tilt held, the stable pose the push ends in, the
rotate-back schedule with the pose expected after every step, the yaw alignment, the approach
point, the capture radius, the target depth and the reasons. Synthesis reads this and nothing
else; when the analysis finds no ARIE for a stage, :class:`InfeasibleError` names the stage,
the region tried and why. There is no other planner.

All poses: O_p in the hole frame, mm / deg (:class:`arie_cli.ir.Pose`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable

from arie_cli import ir
from arie_cli.cspace.analysis import CSpaceResult, RegionEntry, analyze_region
from arie_cli.cspace.tilt import fits
from arie_cli.cspace.yaw import probe_bias_deg, probe_plan, probe_reading
from arie_cli.errors import GeometryError, InfeasibleError, UnsupportedError
from arie_cli.features.model import PairFeatures, Section
from arie_cli.options import DesignOptions

R3 = ("x", "y", "z")


@dataclass(frozen=True)
class RotateStep:
    """One rotate-back step: the tilt after it and the pose the peg is expected to reach."""

    tilt_deg: float
    expected: ir.Pose


@dataclass(frozen=True)
class StagePlan:
    """One insertion stage (one ARIE): peg layer ``peg_layer`` entering the bore."""

    index: int                          # 1..n
    peg_layer: int
    hole_layer: int
    tilt_deg: float                     # tilt held during this stage's push
    stable: ir.Pose                     # where the push ends (the stable contact)
    schedule: tuple[RotateStep, ...]    # the rotate-back after the push, in order
    clearance_mm: float
    contact: str
    description: str
    reason: str                         # the analysis' verdict on this stage's region

    @property
    def final(self) -> ir.Pose:
        return self.schedule[-1].expected


@dataclass(frozen=True)
class InsertionPlan:
    case: str                           # "round" | "convex_polygon" | "stepped" | "nonconvex_subspace"
    convex: bool
    tilt_axis: str
    tilt_deg: float
    min_tilt_deg: float
    tilt_reason: str
    friction: float
    capture_radius_mm: float            # of the first stage's ARIE, about the hole axis (for L_p)
    yaw_deg: float                      # peg yaw about its axis held through the strategy
    yaw_sweep_deg: float                # +- yaw alignment turn after the first push; 0: none
    yaw_step_deg: float                 # the yaw alignment's step
    yaw_probes: tuple                   # cspace.yaw.Probe, the mirrored pair; (): no probe
    first_contact_z_mm: float           # O_p height at which the tilted peg can first touch
    approach_xy_mm: tuple[float, float]  # O_p (x, y) to aim at before the first push
    target_depth_mm: float              # O_p depth below the mouth when fully inserted (> 0)
    seated: bool                        # something stops the peg at the target depth
    stages: tuple[StagePlan, ...]
    subspace: str
    notes: tuple[str, ...]
    options: DesignOptions
    yaw_probe_reading: str = "mean"     # how the probes' turns are read (cspace.yaw.probe_reading)
    yaw_probe_dwell_s: float = 0.0      # each probe's hold; 0: no probe
    held_yaw_deg: float | None = None   # yaw held after the probes (stage poses); None: yaw_deg

    @property
    def yaw_after_probes_deg(self) -> float:
        return self.yaw_deg if self.held_yaw_deg is None else self.held_yaw_deg


# --------------------------------------------------------------------------------------------
def plan_insertion(pair: PairFeatures, options: DesignOptions | None = None, *,
                   progress: Callable[[str], None] | None = None) -> InsertionPlan:
    """Algorithm 1 on ``pair`` for ``options`` (defaults when None), as an InsertionPlan.

    Raises InfeasibleError (no ARIE for some stage, or no rotate-back), GeometryError or
    InputError."""
    opts = options or DesignOptions()
    try:
        result = analyze_region(pair, tilt_deg=opts.tilt_deg, tilt_axis=opts.tilt_axis,
                                friction=opts.friction, uncertainty_deg=opts.uncertainty_deg,
                                uncertainty_mm=opts.uncertainty_mm, progress=progress)
    except GeometryError as e:
        if pair.convex or isinstance(e, UnsupportedError):
            raise
        raise InfeasibleError(f"no strategy: {nonconvex_region(pair)} is non-convex and the analysis "
                              f"found no ARIE subspace for it ({e.problem})", e.path) from e
    return plan_from_result(pair, result, opts)


def plan_from_result(pair: PairFeatures, result: CSpaceResult, options: DesignOptions) -> InsertionPlan:
    """The InsertionPlan of an analysis ``result`` of ``pair`` (see :func:`plan_insertion`)."""
    src = pair.peg.source or None
    entries = result.stage_entries()
    if not result.exists or not entries:
        raise _failure(pair, result)
    rb = result.rotate_back
    if rb.steps <= 0 or not rb.tilts_deg:
        raise InfeasibleError(f"no strategy: stage {entries[-1].stage + 1}, rotate back from "
                              f"{entries[-1].tilt_deg:.2f} deg{_shape(pair)}: {rb.reason}", src)
    first = entries[0]
    if first.capture_radius_mm is None or first.stable_point_mm is None or first.lowest_offset_mm is None:
        raise InfeasibleError(f"no strategy: stage {first.stage + 1}: the analysis gave no capture region", src)
    axis = result.tilt_axis
    polygon = pair.peg.layers[0].section.kind != "round"
    yaw_entry = result.yaw_entry()
    yaw = float(yaw_entry.yaw_deg) if (yaw_entry is not None and yaw_entry.exists) else float(result.yaw_deg)
    # the depth at the stage's own yaw, where the push, the rotate-back and the upright fit are
    # (not the V's minimum: a chamfered triangle's is a degree off, where the peg does not fit the
    # bore upright, and the depth came out as the chamfer's, 0.2-0.4 mm "seated")
    depth, seated = target_depth(pair, axis, float(first.yaw_deg))
    notes = [f"tilt: {result.tilt_reason}"]
    if polygon and yaw_entry is not None:
        notes.append(f"yaw: {yaw_entry.reason}")
    aim = approach_xy(first, result.uncertainty_mm)
    probes, probe_why = (), ""
    if polygon and result.yaw_curve is not None and yaw_entry is not None and not yaw_entry.exists:
        # the probe turns the peg down the (theta_z, z) V only from the yaws that descend to its
        # minimum: Remark 5's 2-D ARIE must cover the yaw uncertainty (unseen cross_b, whose range
        # is +-1.25 deg: 11/20 with the probes, 15/20 without)
        probe_why = f"no yaw probe: {yaw_entry.reason}; the yaw error is not removed"
    elif polygon and result.yaw_curve is not None:
        # the pair must be its own mirror image through the tilt plane first, then the V must turn
        probes, probe_why = probe_plan(pair, first.stable_point_mm, float(first.tilt_deg), axis, aim, yaw_deg=yaw)
        if probes:
            sec = pair.peg.layers[first.stage].section
            bias, bias_why = probe_bias_deg(result.yaw_curve.yaw_deg, result.yaw_curve.z_mm, result.uncertainty_deg,
                                            float(first.tilt_deg), result.friction, float(sec.radius_mm))
            if bias is None:
                probes, probe_why = (), "no yaw probe: " + bias_why + "; the yaw error is not removed"
            elif bias == 0.0:
                probe_why += "; " + bias_why
            else:
                # the probe starts turned: its own region (stable point, basin, aim) at that turn
                start = _region_at(pair, axis, float(first.tilt_deg), yaw + bias, result.friction)
                if not start.exists:
                    probes, probe_why = (), (f"no yaw probe: {bias_why}; but at that start turn the R^3 region is "
                                             f"not an ARIE ({start.reason}); the yaw error is not removed")
                else:
                    probes, probe_why = probe_plan(pair, start.stable_point_mm, float(first.tilt_deg), axis,
                                                   approach_xy(start, result.uncertainty_mm), bias, yaw_deg=yaw)
                    probe_why += "; " + bias_why
    reading, hold = "mean", 0.0
    if probes:
        main = probes[-1]
        reading, hold, read_why = probe_reading(pair, axis, main.tilt_deg, yaw, main.stable_mm, result.uncertainty_deg,
                                                result.friction, float(pair.peg.layers[first.stage].section.radius_mm),
                                                main.bias_deg)
        probe_why += "; reading: " + read_why
    if probe_why:
        notes.append(probe_why)
    held = result.held_yaw if probes else None
    hold_yaw = yaw
    if held is not None:
        # The probes turn the peg to the V's minimum (``yaw``) and keep the turn that removes the
        # grip's yaw error; the push and the rotate-back then go back to the first stage's own
        # yaw (the one the analysis' rotate-back and the upright fit are at: a chamfered mouth
        # can put the V's minimum a degree off it), aimed into the middle of the rotate-back's
        # band of residual yaws (cspace.analysis._held_yaw).
        notes.append(f"held yaw: {held.reason}")
        hold_yaw = float(first.yaw_deg) + held.aim_deg
        if held.aim_deg != 0.0:
            rb = held.rotate_back
            result = replace(result, rotate_back=rb)
            entries = [held.entry] + entries[1:]
    notes.append(f"rotate back: {rb.reason}")
    notes.append(f"target depth {depth:.3f} mm" + (" (seated)" if seated else ""))

    stages: list[StagePlan] = []
    for i, e in enumerate(entries):
        nxt = entries[i + 1] if i + 1 < len(entries) else None
        sched = _schedule(e, nxt, result, depth, hold_yaw)
        lay = pair.peg.layers[e.stage]
        r_k, big_r_k = _radii(lay.section, pair.hole.section)
        x, y, z = (float(v) for v in e.stable_point_mm)
        stages.append(StagePlan(
            index=i + 1, peg_layer=e.stage, hole_layer=0, tilt_deg=float(e.tilt_deg),
            stable=ir.Pose.from_tilt(x, y, z, axis, float(e.tilt_deg), hold_yaw), schedule=sched,
            clearance_mm=2 * (big_r_k - r_k), contact="stable point",
            description=f"layer {e.stage + 1}: {2 * r_k:.2f} into {2 * big_r_k:.2f} mm, stable contact",
            reason=e.reason))

    lo = first.lowest_offset_mm
    case = "stepped" if len(stages) > 1 or entries[-1].stage > 0 else ("convex_polygon" if polygon else "round")
    if not pair.convex:
        case = "nonconvex_subspace"
    from arie_cli.tolerances import YAW_SWEEP_STEP_DEG

    return InsertionPlan(
        case=case, convex=pair.convex, tilt_axis=axis, tilt_deg=float(first.tilt_deg),
        min_tilt_deg=float(result.min_tilt_deg), tilt_reason=result.tilt_reason, friction=float(result.friction),
        capture_radius_mm=float(first.capture_radius_mm), yaw_deg=yaw,
        # the sweep turns the robot, not the peg (the grip holds the peg's yaw error): a pair with
        # a yaw probe gets none; one without keeps it as before (its note says the error stays)
        yaw_sweep_deg=float(result.uncertainty_deg) if polygon and not probes else 0.0,
        yaw_step_deg=YAW_SWEEP_STEP_DEG, yaw_probes=probes,
        first_contact_z_mm=-float(lo[2]) + 1e-3, approach_xy_mm=aim,
        target_depth_mm=depth, seated=seated, stages=tuple(stages),
        subspace="R3 (x, y, z), orientation fixed" + ("; yaw in (theta_z, z)" if polygon else ""),
        notes=tuple(notes), options=options, yaw_probe_reading=reading, yaw_probe_dwell_s=hold,
        held_yaw_deg=None if hold_yaw == yaw else hold_yaw)


def _region_at(pair: PairFeatures, axis: str, tilt_deg: float, yaw_deg: float, friction: float) -> RegionEntry:
    """The first stage's R^3 region at another yaw (the yaw probe's start turn)."""
    from arie_cli.cspace.exact import HoleModel, PegModel
    from arie_cli.cspace.heightmap import Orientation, Scene
    from arie_cli.cspace.region import test_region

    o = Orientation(axis, tilt_deg, yaw_deg)
    t = test_region(Scene(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg), o), friction=friction)
    return RegionEntry(R3, axis, tilt_deg, yaw_deg, 0, t.exists, t.reason, t.stable_point_mm, t.lowest_point_depth_mm,
                       t.capture_radius_mm, None, t.lowest_offset_mm, t.grid)


def _schedule(e: RegionEntry, nxt: RegionEntry | None, result: CSpaceResult, depth: float,
              yaw: float) -> tuple[RotateStep, ...]:
    """The rotate-back of stage ``e``: to the next stage's tilt (``nxt``), or to zero.

    Between stages the tilt is handed down in the analysis' step while O_p moves toward the next
    stage's stable point. In the last stage the expected poses are the analysis' stable point
    after every step until the lower end passes the rim; from there the peg is in the bore and
    the remaining steps take O_p's axis linearly to the hole axis at the depth reached, ending
    at the target depth, tilt 0."""
    axis, rb = result.tilt_axis, result.rotate_back
    t_k = float(e.tilt_deg)
    x, y, z = (float(v) for v in e.stable_point_mm)
    step = rb.step_deg
    out: list[RotateStep] = []
    if nxt is not None:
        t_n = float(nxt.tilt_deg)
        nx, ny, nz = (float(v) for v in nxt.stable_point_mm)
        n = max(1, math.ceil(abs(t_k - t_n) / step - 1e-9))
        for j in range(1, n + 1):
            f = j / n
            t = t_k + (t_n - t_k) * f
            out.append(RotateStep(t, ir.Pose.from_tilt(x + (nx - x) * f, y + (ny - y) * f,
                                                       min(z, z + (nz - z) * f), axis, t, yaw)))
        return tuple(out)
    # the schedule runs from the first stage's tilt; this stage continues from its own
    keep = [j for j, t in enumerate(rb.tilts_deg) if t < t_k - 1e-9]
    tilts = [float(rb.tilts_deg[j]) for j in keep]
    pts = [tuple(e.stable_point_mm)] + [tuple(rb.stable_points_mm[j + 1]) for j in keep
                                        if j + 1 < len(rb.stable_points_mm)]
    if not tilts:
        tilts = [max(0.0, t_k - step)]
    z_prev = z
    lx, ly, lt = x, y, t_k
    for j, t in enumerate(tilts):
        if j + 1 >= len(pts):
            break
        px, py, pz = pts[j + 1]
        z_prev = min(pz, z_prev)
        lx, ly, lt = px, py, t
        out.append(RotateStep(t, ir.Pose.from_tilt(px, py, max(z_prev, -depth), axis, t, yaw)))
    t = lt
    while t > 1e-9:
        t = max(0.0, t - step)
        f = t / lt if lt > 0 else 0.0
        out.append(RotateStep(t, ir.Pose.from_tilt(lx * f, ly * f, max(z_prev, -depth), axis, t, yaw)))
    out[-1] = RotateStep(0.0, ir.Pose.from_tilt(0.0, 0.0, -depth, axis, 0.0, yaw))
    return tuple(out)


# --------------------------------------------------------------------------------------------
def target_depth(pair: PairFeatures, tilt_axis: str = "x", yaw_deg: float = 0.0) -> tuple[float, bool]:
    """``(depth, seated)``: how deep O_p goes below the mouth when fully inserted (mm), and
    whether something stops it there (a peg shoulder that does not fit a bore layer, or a blind
    bottom). The fit test is the analysis' own (:func:`arie_cli.cspace.tilt.fits`, upright)."""
    hole, peg = pair.hole, pair.peg
    yaw = math.radians(yaw_deg)
    limit, seated = math.inf, False
    for layer in peg.layers:
        for hl in hole.layers:
            if not fits(layer.section, hl.section, 0.0, tilt_axis, yaw):
                # the layer may not go below this hole layer's top
                d = -hl.z_start_mm + layer.z_start_mm
                if d < limit:
                    limit, seated = d, True
                break
    if hole.through:
        if hole.depth_mm < limit and peg.length_mm >= hole.depth_mm:
            limit, seated = hole.depth_mm, False
        elif peg.length_mm < limit:
            limit, seated = peg.length_mm, False
    elif hole.depth_mm < limit:
        limit, seated = hole.depth_mm, True
    depth = float(limit if seated else min(limit, peg.length_mm))
    if not math.isfinite(depth):
        raise InfeasibleError("no finite insertion depth (peg and hole never stop each other)", peg.source or None)
    return depth, seated


def approach_xy(entry: RegionEntry, uncertainty_mm: float) -> tuple[float, float]:
    """Where to aim O_p (x, y), hole frame, before the first push of ``entry``'s region.

    The point of the basin (the starts that descend to the stable point) nearest the stable
    point whose whole disc of radius sqrt(2) ``uncertainty_mm`` (errors are drawn per coordinate,
    so the corners of the square reach that far; plus two grid cells) lies in the basin:
    every start the robot's position error allows then descends, and the descent is as short as
    the uncertainty allows (a long slide over a shallow slope is where friction stops the peg).
    Where no point of the basin has that room, the centre of the capture disc (L_p over the hole
    axis): the first stage's coverage test (``analysis._covers``) has already accepted it.
    """
    import numpy as np

    lo = entry.lowest_offset_mm
    centre = (-float(lo[0]) + 0.0, -float(lo[1]) + 0.0)
    grid = entry.grid
    if grid is None:
        return centre
    xs, ys = np.asarray(grid.xs), np.asarray(grid.ys)
    h = float(max(abs(xs[1] - xs[0]), abs(ys[1] - ys[0])))
    inside = distance_to_outside(np.asarray(grid.basin, dtype=bool)) * h
    ok = inside >= math.sqrt(2.0) * uncertainty_mm + 2.0 * h
    if not ok.any():
        return centre
    sp = entry.stable_point_mm
    gx, gy = np.meshgrid(xs, ys)
    d2 = np.where(ok, (gx - sp[0]) ** 2 + (gy - sp[1]) ** 2, np.inf)
    i, j = np.unravel_index(int(np.argmin(d2)), d2.shape)
    return (round(float(xs[j]), 6) + 0.0, round(float(ys[i]), 6) + 0.0)


def distance_to_outside(mask):
    """Euclidean distance (in cells) of every cell of the boolean array ``mask`` to the nearest
    False cell -- what ``scipy.ndimage.distance_transform_edt`` gives (the same values: the
    square root of the same integer squared distance), without importing scipy on the
    compile path; inf everywhere when no cell is False (the array's border is not outside).

    Exact and separable: the distance along its row to the nearest False cell of every row k,
    g[k, j], then d^2[i, j] = min_k (i - k)^2 + g[k, j]^2 -- taken over the row offsets
    |i - k| = 0, 1, 2, ... until (i - k)^2 reaches the largest d^2 so far (no farther row can
    lower any cell). Integers in floats: the same minimum, exactly, as over every k at once."""
    import numpy as np

    mask = np.asarray(mask, dtype=bool)
    ny, nx = mask.shape
    j = np.arange(nx, dtype=float)
    left = np.maximum.accumulate(np.where(mask, -np.inf, j[None, :]), axis=1)
    right = np.minimum.accumulate(np.where(mask, np.inf, j[None, :])[:, ::-1], axis=1)[:, ::-1]
    g = np.minimum(j[None, :] - left, right - j[None, :])           # (ny, nx); inf: none in the row
    g2 = g ** 2
    d2 = g2.copy()                                                  # k = i
    for off in range(1, ny):
        o2 = float(off * off)
        if o2 >= d2.max():
            break
        np.minimum(d2[:-off], g2[off:] + o2, out=d2[:-off])         # k = i + off
        np.minimum(d2[off:], g2[:-off] + o2, out=d2[off:])          # k = i - off
    return np.sqrt(d2)


# --------------------------------------------------------------------------------------------
def _radii(peg_sec: Section, hole_sec: Section) -> tuple[float, float]:
    """(r, R) describing a stage in words: round -> the radii; a polygon peg in a round hole ->
    its circumradius (the corners touch, Theorem 3); polygon in polygon -> both inradii."""
    if peg_sec.kind == "round" or hole_sec.kind == "round":
        return peg_sec.radius_mm, hole_sec.radius_mm
    r = peg_sec.inradius_mm if peg_sec.inradius_mm is not None else peg_sec.radius_mm
    big_r = hole_sec.inradius_mm if hole_sec.inradius_mm is not None else hole_sec.radius_mm
    return float(r), float(big_r)


def nonconvex_region(pair: PairFeatures) -> str:
    """The first non-convex layer of the pair, in words (for messages)."""
    for what, layers in (("peg", pair.peg.layers), ("hole", pair.hole.layers)):
        for i, l in enumerate(layers):
            if l.section.kind == "nonconvex":
                return f"{what} layer {i + 1} (z {l.z_start_mm + 0.0:.2f}..{l.z_end_mm + 0.0:.2f} mm)"
    return "the pair"


def _failure(pair: PairFeatures, result: CSpaceResult) -> InfeasibleError:
    entries = list(result.arie)
    ok_stages = {e.stage for e in entries if e.exists and e.subspace == R3}
    failed = [e for e in entries if e.stage not in ok_stages]
    e = failed[-1] if failed else (entries[-1] if entries else None)
    if e is None:
        return InfeasibleError("no strategy: the analysis tried no region", pair.peg.source or None)
    space = "R3 (x, y, z)" if e.subspace == R3 else "(" + ", ".join(e.subspace) + ")"
    if pair.convex:
        return InfeasibleError(f"no strategy: stage {e.stage + 1}, region {space} at tilt {e.tilt_deg:.2f} deg "
                               f"about {e.tilt_axis}: {e.reason}", pair.peg.source or None)
    # a non-convex pair: Algorithm 1 tried several subspaces; name each and what would help
    mine = [f for f in failed if f.stage == e.stage]
    listed = "; ".join(f"{i + 1}) {_space(f)} at {f.tilt_deg:.2f} deg about {f.tilt_axis}: {f.reason}"
                       for i, f in enumerate(mine))
    best = max((f for f in mine if f.covers_up_to_mm is not None), key=lambda f: f.covers_up_to_mm,
               default=None)
    if best is not None:
        helps = (f"an ARIE exists for a position error up to {best.covers_up_to_mm:.3f} mm (now "
                 f"{result.uncertainty_mm:g} mm): the region at {best.tilt_deg:.2f} deg about "
                 f"{best.tilt_axis}, a capture disc of {best.capture_radius_mm:.3f} mm")
    else:
        helps = ("no region tried has a strict stable point reached from a disc of starts, so a "
                 "smaller position error does not help")
    helps += "; a mouth chamfer is not analysed for a non-convex bore (not supported)"
    return InfeasibleError(f"no strategy: stage {e.stage + 1}{_shape(pair)}: none of the {len(mine)} "
                           f"regions Algorithm 1 tried is an ARIE -- {listed}. What would make one "
                           f"exist: {helps}", pair.peg.source or None)


def _space(e: RegionEntry) -> str:
    return "R3 (x, y, z)" if e.subspace == R3 else "(" + ", ".join(e.subspace) + ")"


def _shape(pair: PairFeatures) -> str:
    return "" if pair.convex else f" ({nonconvex_region(pair)} is non-convex)"


__all__ = ["InsertionPlan", "StagePlan", "RotateStep", "plan_insertion", "plan_from_result", "target_depth",
           "approach_xy", "distance_to_outside", "nonconvex_region"]
