"""Adapt the configuration-space analysis (``arie_cli.cspace.analyze_region`` ->
``CSpaceResult``) to a :class:`~arie_cli.synthesis.plan.Plan`.

Taken from the analysis: whether an ARIE exists for every stage (else InfeasibleError naming
the stage, the region tried and why), the tilt axis and angle of each stage, the stable point
of each stage, the capture radius, the yaw, and the rotate-back schedule (tilts and the stable
point after each step) of the last stage. Taken from the closed forms: the insertion depth
(shoulders, bottom, exit) and the poses after the analysis reports the peg inserted.
"""

from __future__ import annotations

import math

from arie_cli import ir, tolerances as tol
from arie_cli.errors import InfeasibleError
from arie_cli.features.model import PairFeatures
from arie_cli.synthesis.plan import Plan, StagePlan, _effective_radii, target_depth


def _failure(pair: PairFeatures, result) -> InfeasibleError:
    entries = list(result.arie)
    ok_stages = {e.stage for e in entries if e.exists and tuple(e.subspace) == ("x", "y", "z")}
    failed = [e for e in entries if e.stage not in ok_stages]
    e = failed[-1] if failed else (entries[-1] if entries else None)
    if e is None:
        return InfeasibleError("no strategy: the analysis tried no region", pair.peg.source or None)
    space = "R3 (x, y, z)" if tuple(e.subspace) == ("x", "y", "z") else "(" + ", ".join(e.subspace) + ")"
    shape = ""
    if not pair.convex:
        from arie_cli.synthesis import _nonconvex_region

        shape = f" ({_nonconvex_region(pair)} is non-convex)"
    return InfeasibleError(f"no strategy: stage {e.stage + 1}, region {space} at tilt {e.tilt_deg:.2f} deg about "
                           f"{e.tilt_axis}{shape}: {e.reason}", pair.peg.source or None)


def plan_from_cspace(pair: PairFeatures, result, friction: float) -> Plan:
    """The Plan for ``pair`` from a CSpaceResult (see module doc)."""
    if not result.exists:
        raise _failure(pair, result)
    entries = result.stage_entries()
    if not entries:
        raise _failure(pair, result)
    depth, seated = target_depth(pair)
    axis = result.tilt_axis
    yaw_entry = next((e for e in result.arie if tuple(e.subspace) == ("theta_z", "z")), None)
    polygon = pair.peg.layers[0].section.kind != "round"
    yaw = float(yaw_entry.yaw_deg) if (yaw_entry is not None and yaw_entry.exists) else float(result.yaw_deg)
    notes = ["analysis: arie_cli.cspace.analyze_region", f"tilt: {result.tilt_reason}"]
    if polygon and yaw_entry is not None:
        notes.append(f"yaw: {yaw_entry.reason}")
    rb = result.rotate_back
    notes.append(f"rotate back: {rb.reason}")
    stages: list[StagePlan] = []
    for i, e in enumerate(entries):
        t_k = float(e.tilt_deg)
        x, y, z = (float(v) for v in e.stable_point_mm)
        stable = ir.Pose.from_tilt(x, y, z, axis, t_k, yaw)
        last = i == len(entries) - 1
        sched: list[tuple[float, ir.Pose]] = []
        if not last:
            # hand the tilt down to the next stage's, moving toward its stable point
            nxt = entries[i + 1]
            t_n = float(nxt.tilt_deg)
            nx, ny, nz = (float(v) for v in nxt.stable_point_mm)
            step = rb.step_deg if rb.step_deg > 0 else tol.ROTATE_BACK_STEP_DEG   # the analysis' step
            n = max(1, math.ceil(abs(t_k - t_n) / step - 1e-9))
            for j in range(1, n + 1):
                f = j / n
                t = t_k + (t_n - t_k) * f
                pose = ir.Pose.from_tilt(x + (nx - x) * f, y + (ny - y) * f, min(z, z + (nz - z) * f), axis, t, yaw)
                sched.append((t, pose))
        else:
            if rb.steps <= 0 or not rb.tilts_deg:
                raise InfeasibleError(f"no strategy: stage {e.stage + 1}, rotate back from {t_k:.2f} deg: "
                                      f"{rb.reason}", pair.peg.source or None)
            # the schedule runs from the first stage's tilt; this stage continues from its own
            keep = [j for j, t in enumerate(rb.tilts_deg) if t < t_k - 1e-9]
            tilts = [float(rb.tilts_deg[j]) for j in keep]
            pts = [tuple(e.stable_point_mm)] + [tuple(rb.stable_points_mm[j + 1]) for j in keep
                                                if j + 1 < len(rb.stable_points_mm)]
            if not tilts:
                tilts = [max(0.0, t_k - (rb.step_deg if rb.step_deg > 0 else tol.ROTATE_BACK_STEP_DEG))]
            z_prev = z
            known = [(float(t), pts[j + 1]) for j, t in enumerate(tilts) if j + 1 < len(pts)]
            lx, ly, lt = x, y, t_k
            for t, (px, py, pz) in known:
                z_prev = min(pz, z_prev)
                lx, ly, lt = px, py, t
                sched.append((t, ir.Pose.from_tilt(px, py, max(z_prev, -depth), axis, t, yaw)))
            # inserted (the analysis stops there): keep pushing while the tilt goes to zero in the
            # analysis' step, the axis drifting linearly from the last stable point to the centre
            step = rb.step_deg if rb.step_deg > 0 else tol.ROTATE_BACK_STEP_DEG
            t = lt
            while t > 1e-9:
                t = max(0.0, t - step)
                f = t / lt if lt > 0 else 0.0
                sched.append((t, ir.Pose.from_tilt(lx * f, ly * f, max(z_prev, -depth), axis, t, yaw)))
            sched[-1] = (0.0, ir.Pose.from_tilt(0.0, 0.0, -depth, axis, 0.0, yaw))
        lay = pair.peg.layers[e.stage]
        r_k, big_r_k = _effective_radii(lay.section, pair.hole.section)
        stages.append(StagePlan(peg_layer=e.stage, hole_layer=0, tilt_deg=t_k, stable=stable, schedule=tuple(sched),
                                final=sched[-1][1], clearance_mm=2 * (big_r_k - r_k), contact="stable point",
                                description=f"layer {e.stage + 1}: {2 * r_k:.2f} into {2 * big_r_k:.2f} mm, "
                                            f"stable contact"))
    first = entries[0]
    lo = first.lowest_offset_mm
    first_contact = (-float(lo[2]) if lo is not None else
                     pair.peg.layers[0].section.radius_mm * math.sin(math.radians(first.tilt_deg))) + 1e-3
    capture = float(first.capture_radius_mm) if first.capture_radius_mm is not None else pair.hole.section.radius_mm
    case = "stepped" if len(stages) > 1 or entries[-1].stage > 0 else ("convex_polygon" if polygon else "round")
    if not pair.convex:
        case = "nonconvex_subspace"
    return Plan(case=case, convex=pair.convex, tilt_axis=axis, tilt_deg=float(first.tilt_deg), friction=friction,
                capture_radius_mm=capture, yaw_deg=yaw,
                yaw_sweep_deg=float(result.uncertainty_deg) if polygon else 0.0,
                first_contact_z_mm=first_contact, target_depth_mm=depth, seated=seated, stages=tuple(stages),
                subspace="R3 (x, y, z), orientation fixed" + ("; yaw in (theta_z, z)" if polygon else ""),
                source="cspace", notes=tuple(notes),
                approach_xy_mm=approach_xy(first, getattr(result, "uncertainty_mm", tol.DEFAULT_UNCERTAINTY_MM)))


def approach_xy(entry, uncertainty_mm: float) -> tuple[float, float] | None:
    """Where to aim O_p (x, y), hole frame, before the first push of ``entry``'s region.

    The point of the basin (the starts that descend to the stable point) nearest the stable
    point whose whole disc of radius sqrt(2) ``uncertainty_mm`` (errors are drawn per coordinate,
    so the corners of the square reach that far; plus two grid cells) lies in the basin:
    every start the robot's position error allows then descends, and the descent is as short as
    the uncertainty allows (a long slide over a shallow slope is where friction stops the peg).
    Falls back to the centre of the capture disc (L_p over the hole axis) when no such point
    exists, and to None (over the stable point) without a basin grid.
    """
    import numpy as np
    from scipy.ndimage import distance_transform_edt

    grid = getattr(entry, "grid", None)
    sp, lo = entry.stable_point_mm, getattr(entry, "lowest_offset_mm", None)
    if grid is None or sp is None:
        return None if lo is None else (-float(lo[0]) + 0.0, -float(lo[1]) + 0.0)
    xs, ys = np.asarray(grid.xs), np.asarray(grid.ys)
    h = float(max(abs(xs[1] - xs[0]), abs(ys[1] - ys[0])))
    inside = distance_transform_edt(np.asarray(grid.basin, dtype=bool)) * h
    ok = inside >= math.sqrt(2.0) * uncertainty_mm + 2.0 * h
    if not ok.any():
        return None if lo is None else (-float(lo[0]) + 0.0, -float(lo[1]) + 0.0)
    gx, gy = np.meshgrid(xs, ys)
    d2 = np.where(ok, (gx - sp[0]) ** 2 + (gy - sp[1]) ** 2, np.inf)
    i, j = np.unravel_index(int(np.argmin(d2)), d2.shape)
    return (round(float(xs[j]), 6) + 0.0, round(float(ys[i]), 6) + 0.0)


__all__ = ["plan_from_cspace"]
