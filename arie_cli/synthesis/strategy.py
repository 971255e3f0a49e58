"""Algorithm 1 turned into a Strategy: from the analysis' :class:`~arie_cli.cspace.plan.InsertionPlan`
to IR steps. Every pose, tilt, depth and check comes from the plan; this module only orders
the steps, applies the cell (speeds, force cap, safe distance) and the push hold.

Round:          approach - tilt - slow down - soft float on - push - rotate back - depth check -
                soft float off [- release, retract]
Convex polygon: ... push - yaw alignment - rotate back ...
Stepped shaft:  one push + rotate-back stage per peg layer, the tilt handed down stage by stage.
Chamfered hole: the stable point sits at the chamfer's lower edge; the capture radius grows
                to the chamfer's outer radius.

Commanded push and rotate-back poses lie ``PUSH_OVERTRAVEL_MM`` below the expected contact so
that the soft-floating arm keeps pushing ("push held"); expected poses are what the analysis
predicts. Lengths mm, angles deg, speeds mm/s, forces N.
"""

from __future__ import annotations

from arie_cli import ir, tolerances as tol
from arie_cli.cspace.plan import InsertionPlan
from arie_cli.errors import InfeasibleError
from arie_cli.features.model import PairFeatures
from arie_cli.naming import sanitize_name, short_text


def _down(p: ir.Pose, d: float) -> ir.Pose:
    return ir.Pose(p.x_mm, p.y_mm, p.z_mm - d, p.w_deg, p.p_deg, p.r_deg)


def synthesize(pair: PairFeatures, plan: InsertionPlan, cell: ir.Cell | None = None, name: str = "ARIE",
               comment: str = "", date: str = "") -> ir.Strategy:
    """The Strategy for ``pair`` following ``plan`` in ``cell`` (default cell when None)."""
    cell = cell or ir.Cell()
    if not plan.stages:
        raise InfeasibleError("the analysis returned no insertion stage", pair.peg.source or None)
    if cell.safe_distance_mm < tol.SAFE_DISTANCE_MIN_MM:
        raise InfeasibleError(f"cell: safe_distance_mm {cell.safe_distance_mm:g} is below "
                              f"{tol.SAFE_DISTANCE_MIN_MM:g} mm")
    tilt = plan.tilt_deg
    axis = plan.tilt_axis
    yaw = plan.yaw_deg
    # Aim where the analysis says every start within the position error descends to the stable
    # point (cspace.plan.approach_xy), not O_p at the stable point: over the stable point L_p
    # sits a fraction of a millimetre inside the rim and a position error puts it on the top face.
    x0, y0 = plan.approach_xy_mm
    eps_z = plan.first_contact_z_mm + cell.safe_distance_mm
    approach_z = max(cell.approach_height_mm, eps_z + cell.safe_distance_mm)
    push_v = min(cell.push_speed_mm_s, tol.MAX_CONTACT_SPEED_MM_S)
    force = min(cell.force_cap_n, tol.MAX_FORCE_CAP_N)
    hold = tol.PUSH_OVERTRAVEL_MM

    above = ir.Pose(x0, y0, approach_z, 0.0, 0.0, yaw)
    tilted = ir.Pose.from_tilt(x0, y0, approach_z, axis, tilt, yaw)
    eps = ir.Pose.from_tilt(x0, y0, eps_z, axis, tilt, yaw)
    steps: list = [
        ir.Approach(above, cell.approach_speed_mm_s, remark="approach above the hole"),
        ir.Tilt(axis, tilt, tilted, cell.rotate_speed_deg_s, remark=f"tilt {tilt:.1f} deg about {axis}"),
        ir.SlowDown(eps, cell.approach_speed_mm_s, min(cell.safe_speed_mm_s, tol.MAX_CONTACT_SPEED_MM_S),
                    cell.safe_distance_mm, remark=f"slow down {cell.safe_distance_mm:g} mm above"),
    ]
    if plan.yaw_probes:
        # the yaw error in the grip, measured on the mouth's corners (cspace.yaw); the last probe
        # ends at eps above this stage's own push
        safe_v = min(cell.safe_speed_mm_s, tol.MAX_CONTACT_SPEED_MM_S)
        # each probe at its own yaw (cspace.yaw.probe_plan: the mirrored one at the mirror image)
        over = tuple(ir.Pose.from_tilt(pr.approach_xy_mm[0], pr.approach_xy_mm[1], eps_z, axis, pr.tilt_deg,
                                       pr.yaw_deg) for pr in plan.yaw_probes)
        exp = tuple(ir.Pose.from_tilt(*pr.stable_mm, axis, pr.tilt_deg, pr.yaw_deg) for pr in plan.yaw_probes)
        steps.append(ir.YawProbe(over, tuple(_down(e, hold) for e in exp), exp,
                                 tuple(pr.bias_deg for pr in plan.yaw_probes), cell.softfloat_yaw_condition,
                                 push_v, safe_v, force, plan.yaw_probe_dwell_s, stage=1,
                                 remark=f"yaw probe at +-{tilt:.1f} deg", reading=plan.yaw_probe_reading))
        # the yaw the probes found, turned by the analysis' held yaw (cspace.analysis._held_yaw)
        held = plan.yaw_after_probes_deg
        if held != yaw:
            eps = ir.Pose.from_tilt(x0, y0, eps_z, axis, tilt, held)
        steps.append(ir.SlowDown(eps, safe_v, safe_v, cell.safe_distance_mm, stage=1,
                                 remark="back above the push, yaw kept" if held == yaw else
                                 f"back above the push, yaw kept and turned {held - yaw:+.2f} deg"))
    steps.append(ir.SoftFloatOn(("x", "y", "z"), cell.softfloat_condition, stage=1, remark="soft float on"))
    stages: list[ir.Stage] = []
    start = eps
    stop_mode = "contact" if cell.contact_di > 0 else "travel"
    for i, st in enumerate(plan.stages, start=1):
        s = st.stable
        target = _down(s, hold)
        travel = start.z_mm - target.z_mm
        if travel <= 0:
            raise InfeasibleError(f"stage {i}: the push would not move down (start {start.z_mm:.3f} mm, "
                                  f"target {target.z_mm:.3f} mm)")
        steps.append(ir.Push(start, target, (0.0, 0.0, -1.0), force, push_v, travel, stop_mode, s,
                             tol.STOP_TOLERANCE_MM, stage=i,
                             remark=f"stage {i}: push to {st.contact}"))
        if i == 1 and plan.yaw_sweep_deg > 0.0:
            sw = plan.yaw_sweep_deg
            z = target.z_mm
            poses = tuple(ir.Pose.from_tilt(s.x_mm, s.y_mm, z, axis, st.tilt_deg, yaw + a) for a in (sw, -sw, 0.0))
            steps.append(ir.YawAlign(sw, plan.yaw_step_deg, poses, cell.rotate_speed_deg_s, force,
                                     expected_drop_mm=0.0, stage=i, remark=f"yaw align +-{sw:.1f} deg"))
        expected = tuple(rs.expected for rs in st.schedule)
        last = len(expected) - 1
        final_stage = i == len(plan.stages)
        # push held below every expected pose; a stage's last pose is commanded without the hold
        # when the next stage pushes from it (or when nothing stops the peg at the end)
        commanded = tuple(_down(e, 0.0 if j == last and ((not final_stage) or not plan.seated) else hold)
                          for j, e in enumerate(expected))
        delta = (st.schedule[-1].tilt_deg - st.tilt_deg) / len(st.schedule)
        steps.append(ir.RotateBack(axis, len(expected), delta, commanded, expected, cell.rotate_speed_deg_s,
                                   force, hold, stage=i,
                                   remark=f"stage {i}: rotate back to {st.schedule[-1].tilt_deg:.1f}"))
        stages.append(ir.Stage(i, st.peg_layer, st.hole_layer, short_text(st.description, 60), st.clearance_mm,
                               st.tilt_deg, s, st.final))
        start = commanded[-1]
    final = plan.stages[-1].final
    steps.append(ir.DepthCheck(final, cell.depth_tolerance_mm, stage=len(plan.stages),
                               remark=f"depth check {plan.target_depth_mm:.1f} mm"))
    steps.append(ir.SoftFloatOff(True, stage=len(plan.stages), remark="soft float off"))
    if cell.release_program:
        steps.append(ir.Retract(ir.Pose(final.x_mm, final.y_mm, approach_z, 0.0, 0.0, yaw),
                                min(cell.retract_speed_mm_s, tol.MAX_CONTACT_SPEED_MM_S), remark="retract"))
    error = ir.ErrorBranch(True, cell.error_retract_mm, cell.retract_speed_mm_s,
                           "ARIE INSERT FAILED", retract=above)
    analysis = ir.AnalysisSummary(
        case=plan.case, convex=plan.convex, tilt_axis=axis, tilt_deg=tilt, friction=plan.friction,
        capture_radius_mm=plan.capture_radius_mm, stable_points=tuple(st.stable for st in plan.stages),
        subspace=plan.subspace,
        notes=plan.notes)
    return ir.Strategy(name=sanitize_name(name), steps=tuple(steps), stages=tuple(stages), error=error, cell=cell,
                       pair=pair, analysis=analysis, comment=short_text(comment or f"ARIE {plan.case}",
                                                                         tol.TP_COMMENT_MAX_CHARS),
                       date=date, options=plan.options)
