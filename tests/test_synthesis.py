"""Synthesis on production plans (``arie_cli.cspace.plan_insertion``, the only planner): the step
shapes of Algorithm 1 and the numbers, against the closed forms of arie.md (test oracles in
``arie_cli.cspace.testing``) and independent geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from arie_cli import ir, tolerances as tol
from arie_cli.tolerances import PUSH_OVERTRAVEL_MM
from arie_cli.cspace.plan import approach_xy, plan_insertion, target_depth
from arie_cli.cspace.testing import critical_tilt_deg, three_point_closed_form, whitney_wedge_depth_mm
from arie_cli.errors import GeometryError, InfeasibleError
from arie_cli.features.model import Chamfer, PairFeatures, Section
from arie_cli.options import DesignOptions
from arie_cli.synthesis import strategy_for, synthesize
from test_ir_fixtures import (
    crankshaft_pair, hole, input_shaft_pair, peg, production_plan, production_strategy, round_section,
    small_square_pair, stepped_shaft_pair,
)

FRICTIONLESS_10 = DesignOptions(tilt_deg=10.0, friction=0.0)


# --- the oracles themselves, against independent geometry ------------------------------------
def test_three_point_closed_form_matches_reference_values():
    # arie.md: 9.75 / 9.80 at 10 deg: z0 = -0.2771 mm, |y0| = 0.0991 mm, L_p 1.124 mm below the mouth
    z0, y0 = three_point_closed_form(9.75 / 2, 9.80 / 2, 10.0)
    assert z0 == pytest.approx(-0.2771, abs=5e-5)
    assert abs(y0) == pytest.approx(0.0991, abs=5e-5)
    lp = z0 - 9.75 / 2 * math.sin(math.radians(10.0))
    assert lp == pytest.approx(-1.124, abs=5e-4)


@pytest.mark.parametrize("r, big_r, tilt", [(4.875, 4.9, 10.0), (4.875, 4.9, 7.0), (14.75, 15.0, 12.0),
                                            (5.0, 5.3, 25.0)])
def test_three_point_closed_form_geometry(r, big_r, tilt):
    """Both chord ends of the end face on the rim circle, and the peg's side tangent to the rim
    at (0, -R, 0)."""
    z0, y0 = three_point_closed_form(r, big_r, tilt)
    th = math.radians(tilt)
    c, s = math.cos(th), math.sin(th)
    sin_phi = -z0 / (r * s)        # end-face circle point (r cos phi, y0 + r c sin phi, z0 + r s sin phi)
    assert 0.0 < sin_phi <= 1.0
    x = r * math.sqrt(1.0 - sin_phi ** 2)
    assert math.hypot(x, y0 + r * c * sin_phi) == pytest.approx(big_r, abs=1e-9)
    qy, qz = -big_r - y0, -z0      # rim point Q = (0, -R, 0) against the axis through O_p along (0, -s, c)
    assert abs(qy * c + qz * s) == pytest.approx(r, abs=1e-9)


def test_critical_tilt_and_wedge_oracles():
    assert critical_tilt_deg(4.875, 4.9) == pytest.approx(5.79, abs=0.01)
    assert critical_tilt_deg(14.75, 15.0) == pytest.approx(10.4, abs=0.1)   # arie.md: 10.4
    t = math.radians(3.0)
    assert whitney_wedge_depth_mm(29.5, 30.0, 3.0) == pytest.approx((30.0 - 29.5 * math.cos(t)) / math.tan(t))
    assert whitney_wedge_depth_mm(29.5, 30.0, 0.0) == math.inf


# --- production plans against the oracles -----------------------------------------------------
def test_frictionless_round_plan_is_the_three_point_contact():
    """At a forced 10 deg and mu 0 the analysis' stable point is arie.md's closed form (to 1e-5
    mm), the capture radius is the hole's radius and first contact is L_p on the mouth plane."""
    plan = plan_insertion(crankshaft_pair(), FRICTIONLESS_10)
    z0, y0 = three_point_closed_form(4.875, 4.9, 10.0)
    st = plan.stages[0].stable
    assert (st.x_mm, st.y_mm, st.z_mm) == pytest.approx((0.0, y0, z0), abs=1e-5)
    assert st.w_deg == pytest.approx(10.0, abs=1e-9)
    assert plan.tilt_deg == 10.0 and plan.tilt_reason == "forced by --tilt"
    assert plan.capture_radius_mm == pytest.approx(4.9, abs=1e-6)
    assert plan.first_contact_z_mm == pytest.approx(4.875 * math.sin(math.radians(10.0)) + 1e-3, abs=1e-6)


def test_chamfer_lowers_the_stable_point_and_widens_the_capture():
    """arie.md: with a chamfer the capture range grows from r_hole to the chamfer's outer radius;
    the three-point contact moves down to the chamfer's lower edge (the bore's circle)."""
    plain = crankshaft_pair()
    ch = PairFeatures(plain.peg, hole([(round_section(9.80), 12.0)], chamfer=Chamfer(0.5, 0.4)), True, 0.05)
    a, b = plan_insertion(plain, FRICTIONLESS_10), plan_insertion(ch, FRICTIONLESS_10)
    assert b.stages[0].stable.z_mm == pytest.approx(a.stages[0].stable.z_mm - 0.4, abs=1e-5)
    assert b.stages[0].stable.y_mm == pytest.approx(a.stages[0].stable.y_mm, abs=1e-5)
    assert a.capture_radius_mm == pytest.approx(4.9, abs=1e-6)
    assert b.capture_radius_mm == pytest.approx(5.4, abs=1e-6)


def test_a_forced_tilt_is_kept_or_the_pair_is_infeasible():
    """--tilt 10 at mu 0.1 sticks on the crankshaft: the analysis says so and stops; it does not
    raise the tilt behind the user's back."""
    with pytest.raises(InfeasibleError, match=r"at tilt 10\.00 deg about x: .*sticks"):
        plan_insertion(crankshaft_pair(), DesignOptions(tilt_deg=10.0))


def _kinds(s: ir.Strategy) -> list[str]:
    return [st.kind for st in s.steps]


def test_round_strategy_shape_and_numbers():
    plan = production_plan(crankshaft_pair)
    s = production_strategy(crankshaft_pair, ir.Cell(), name="crank")
    assert s.name == "CRANK"
    assert _kinds(s) == ["approach", "tilt", "slow_down", "soft_float_on", "push", "rotate_back", "depth_check",
                         "soft_float_off"]
    push = s.steps_of(ir.Push)[0]
    assert push.expected_stop == plan.stages[0].stable
    assert push.expected_stop.w_deg == pytest.approx(plan.tilt_deg)
    assert push.direction == (0.0, 0.0, -1.0)
    assert push.speed_mm_s <= tol.MAX_CONTACT_SPEED_MM_S
    assert push.target.z_mm == pytest.approx(plan.stages[0].stable.z_mm - tol.PUSH_OVERTRAVEL_MM)
    assert push.travel_mm == pytest.approx(push.start.z_mm - push.target.z_mm)
    # the approach aims where the analysis says, the slow-down point is epsilon above first contact
    approach = s.steps_of(ir.Approach)[0]
    assert (approach.target.x_mm, approach.target.y_mm) == plan.approach_xy_mm
    slow = s.steps_of(ir.SlowDown)[0]
    assert slow.target.z_mm == pytest.approx(plan.first_contact_z_mm + s.cell.safe_distance_mm, abs=1e-12)
    rb = s.steps_of(ir.RotateBack)[0]
    assert rb.steps == len(rb.poses) == len(rb.expected) == len(plan.stages[0].schedule)
    assert [p.w_deg for p in rb.expected] == pytest.approx([r.tilt_deg for r in plan.stages[0].schedule])
    assert rb.expected == tuple(r.expected for r in plan.stages[0].schedule)
    assert all(b.z_mm <= a.z_mm + 1e-12 for a, b in zip(rb.expected, rb.expected[1:]))   # goes in monotonically
    assert rb.expected[-1] == ir.Pose(0.0, 0.0, -12.0, 0.0, 0.0, 0.0)
    assert s.steps_of(ir.DepthCheck)[0].expected.z_mm == -12.0
    assert s.analysis.stable_points[0] == push.expected_stop
    assert s.analysis.case == "round" and s.analysis.tilt_deg == plan.tilt_deg
    assert s.options == DesignOptions()


def test_polygon_strategy_probes_the_yaw_on_two_mirrored_corners():
    """A square in a square bore (its own mirror image through the tilt plane): no position
    sweep (it turns the robot, not the peg); a yaw probe at +-theta before the stage's push,
    mirrored through the tilt plane, each pose turned by its bias about the peg's own axis, and
    the stage's push starts again from the slow-down pose above it."""
    s = production_strategy(small_square_pair, ir.Cell(), name="sq")
    plan = production_plan(small_square_pair)
    kinds = _kinds(s)
    assert "yaw_align" not in kinds and plan.yaw_sweep_deg == 0.0
    assert kinds.index("slow_down") < kinds.index("yaw_probe") < kinds.index("soft_float_on") < kinds.index("push")
    probe = s.steps_of(ir.YawProbe)[0]
    assert s.steps[kinds.index("yaw_probe") + 1] == ir.SlowDown(s.steps_of(ir.SlowDown)[0].target, *(
        getattr(s.steps[kinds.index("yaw_probe") + 1], f) for f in ("speed_mm_s", "safe_speed_mm_s",
                                                                     "safe_distance_mm", "stage", "remark")))
    assert len(probe.above) == len(probe.targets) == len(probe.expected) == len(probe.bias_deg) == 2
    assert probe.bias_deg[0] == -probe.bias_deg[1]
    assert probe.condition_number == ir.Cell().softfloat_yaw_condition != ir.Cell().softfloat_condition
    t = math.radians(s.stages[0].tilt_deg)
    for p, e, sign, b in zip(probe.targets, probe.expected, (-1.0, 1.0), probe.bias_deg):
        rx = np.array([[1, 0, 0], [0, math.cos(sign * t), -math.sin(sign * t)], [0, math.sin(sign * t), math.cos(sign * t)]])
        a = math.radians(plan.yaw_deg + b)
        rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
        assert np.allclose(np.array(p.rotation()), rx @ rz, atol=1e-12)      # about the peg's own axis
        assert p.z_mm == pytest.approx(e.z_mm - PUSH_OVERTRAVEL_MM, abs=1e-12)
    stable = s.analysis.stable_points[0]
    assert (probe.expected[1].x_mm, probe.expected[1].y_mm, probe.expected[1].z_mm) == pytest.approx(stable.position_mm)
    # the mirror through the tilt plane (tilt about x: y -> -y)
    assert (probe.expected[0].x_mm, -probe.expected[0].y_mm, probe.expected[0].z_mm) == pytest.approx(stable.position_mm)
    assert s.analysis.case == "convex_polygon"


def test_stepped_shaft_is_seated_by_its_collar():
    """The 14 mm collar cannot enter the 12 mm bore: O_p stops 16 mm down (the two layers below
    it), seated; one tilt for the whole stepped peg (the paper's plan)."""
    plan = production_plan(stepped_shaft_pair)
    assert (plan.target_depth_mm, plan.seated) == (16.0, True)
    assert plan.case == "stepped"
    s = production_strategy(stepped_shaft_pair, ir.Cell(), name="shaft")
    rbs = s.steps_of(ir.RotateBack)
    assert rbs[-1].expected[-1] == ir.Pose(0.0, 0.0, -16.0, 0.0, 0.0, 0.0)
    # the last commanded pose keeps pushing below the seat (the collar stops the peg)
    assert rbs[-1].poses[-1].z_mm == pytest.approx(-16.0 - tol.PUSH_OVERTRAVEL_MM)
    assert s.analysis.case == "stepped"


def test_target_depth():
    assert target_depth(crankshaft_pair()) == (12.0, False)          # through: to the exit
    assert target_depth(input_shaft_pair()) == (30.0, True)           # stepped bore stops the shoulders
    p = PairFeatures(peg([(round_section(9.0), 30.0)]), hole([(round_section(9.5), 12.0)], through=False),
                     True, 0.5)
    assert target_depth(p) == (12.0, True)                            # blind: seated on the bottom


def test_nonconvex_without_subspace_is_infeasible():
    sq = small_square_pair()
    nc = Section(kind="nonconvex", circumradius_mm=5.0, outline=((0, 0), (5, 0), (5, 5), (2, 2), (0, 5)))
    p = PairFeatures(peg([(nc, 20.0)], "cross.stl"), sq.hole, False, 0.1)
    with pytest.raises(InfeasibleError, match="peg layer 1 .* is non-convex"):
        plan_insertion(p)


def test_peg_wider_than_hole_is_an_error():
    p = PairFeatures(peg([(round_section(10.0), 20.0)]), hole([(round_section(9.8), 12.0)]), True, -0.2)
    with pytest.raises((GeometryError, InfeasibleError), match="does not fit"):
        plan_insertion(p)


def test_no_fallback_planner(monkeypatch):
    """When the analysis fails, planning fails with it: no other planner answers instead."""
    import arie_cli.cspace.plan as cp
    import arie_cli.synthesis as syn

    assert not hasattr(syn, "closed_form_plan") and not hasattr(syn, "make_plan")

    def broken(*_a, **_k):
        raise ValueError("analysis bug")

    monkeypatch.setattr(cp, "analyze_region", broken)
    with pytest.raises(ValueError, match="analysis bug"):
        strategy_for(crankshaft_pair())


def test_contact_di_selects_guarded_push_and_release_adds_retract():
    cell = ir.Cell(contact_di=3, release_program="GRIP_OPN")
    s = production_strategy(crankshaft_pair, cell)
    assert s.steps_of(ir.Push)[0].stop_condition == "contact"
    assert _kinds(s)[-1] == "retract"
    assert s.steps_of(ir.Retract)[0].target.z_mm == cell.approach_height_mm
    s2 = production_strategy(crankshaft_pair, ir.Cell())
    assert s2.steps_of(ir.Push)[0].stop_condition == "travel"


@pytest.mark.parametrize("pair_fn", [crankshaft_pair, stepped_shaft_pair, small_square_pair])
def test_strategy_round_trips_through_json(pair_fn):
    s = production_strategy(pair_fn, ir.Cell(contact_di=2))
    assert ir.Strategy.from_json(s.to_json()) == s


def test_the_program_records_its_design_options():
    opts = DesignOptions(friction=0.05, uncertainty_deg=1.0, uncertainty_mm=0.3)
    s = strategy_for(crankshaft_pair(), opts)
    assert s.options == opts
    back = ir.Strategy.from_json(s.to_json())
    assert back.options == opts
    assert s.analysis.friction == 0.05


def test_approach_aims_inside_the_basin_with_room_for_the_position_error():
    """The first push starts where every position error of the robot still descends to the
    stable point: the disc of radius sqrt(2) u (errors drawn per coordinate) lies in the basin,
    the lowest point is inside the mouth by that much, and the aim is nearer the stable point
    than the capture disc's centre (a shorter slide, which friction is less likely to stop)."""
    from arie_cli.cspace import analyze_region
    from arie_cli.cspace.testing import round_pair

    u = 0.4
    res = analyze_region(round_pair(11.94, 12.0), friction=0.1, uncertainty_mm=u)
    e = res.stage_entries()[0]
    ax, ay = approach_xy(e, u)
    lo = e.lowest_offset_mm
    assert math.hypot(ax + lo[0], ay + lo[1]) <= 6.0 - math.sqrt(2) * u
    g = e.grid
    xs, ys = np.asarray(g.xs), np.asarray(g.ys)
    for ang in np.linspace(0.0, 2 * math.pi, 24, endpoint=False):
        for rr in (0.0, 0.5 * u, math.sqrt(2) * u):
            j = int(np.argmin(abs(xs - (ax + rr * math.cos(ang)))))
            i = int(np.argmin(abs(ys - (ay + rr * math.sin(ang)))))
            assert g.basin[i, j], (ang, rr)
    sx, sy, _ = e.stable_point_mm
    assert math.hypot(ax - sx, ay - sy) < math.hypot(-lo[0] - sx, -lo[1] - sy)
    # without a basin grid the aim is L_p over the hole axis
    import dataclasses

    bare = dataclasses.replace(e, grid=None)
    assert approach_xy(bare, u) == pytest.approx((-lo[0], -lo[1]))
