"""The yaw held after the yaw probes (arie_cli.cspace.analysis._held_yaw, issue 10).

The probes leave a residual yaw; the rotate-back is tested from residuals of both signs and the
program holds the middle of the band it inserts from. A triangle whose corner meets the mouth's
corner askew (the proportions of an unseen 8.00-in-8.09 pair) inserts from one sign only; a
square tilted about an edge normal is its own mirror image through the plane of the lean, so
its band is symmetric and nothing is tested. Dimensions not used by the part library."""

from __future__ import annotations

import math

import numpy as np
import pytest

from arie_cli.cspace import analyze_region
from arie_cli.cspace import analysis as A
from arie_cli.cspace.exact import HoleModel, PegModel
from arie_cli.cspace.heightmap import Orientation, Scene
from arie_cli.cspace.plan import plan_from_result
from arie_cli.cspace.testing import polygon_pair
from arie_cli.ir import Pose, Push, RotateBack, SlowDown, YawProbe
from arie_cli.options import DesignOptions
from arie_cli.synthesis.strategy import synthesize

R_PEG, R_HOLE = 4.6188, 4.6708          # circumradii: sides 8.000 and 8.090 mm


@pytest.fixture(scope="module")
def tri():
    pair = polygon_pair(3, R_PEG, R_HOLE)
    return pair, analyze_region(pair)


def test_the_upright_fit_turn_of_a_triangle_is_the_closed_form(tri):
    # a regular n-gon turned by d reaches R cos(pi/n - d) along each edge normal of the same
    # n-gon: it fits while that is at most the bore's inradius
    _, res = tri
    r_hole = R_HOLE * math.cos(math.pi / 3)
    want = 60.0 - math.degrees(math.acos(r_hole / R_PEG))
    lo, hi = res.held_yaw.fit_deg
    assert lo == pytest.approx(-want, abs=1e-6) and hi == pytest.approx(want, abs=1e-6)


def test_the_triangle_holds_the_middle_of_a_one_sided_band(tri):
    _, res = tri
    h = res.held_yaw
    step = h.fit_deg[1] / 4.0
    assert h.band_deg[0] < 0.0 <= h.band_deg[1]
    assert h.band_deg[0] <= -2.0 * step - 1e-9                      # inserts from at least -T/2
    assert h.aim_deg == pytest.approx(0.5 * (h.band_deg[0] + h.band_deg[1]), abs=1e-6)
    assert h.aim_deg < 0.0
    # samples: outward from 0 at T/4, each side stops at its first failure or at 3 T/4
    for sign in (-1, +1):
        side = [(y, ok) for y, ok in h.samples if y * sign > 0]
        ys = [abs(y) for y, _ in side]
        assert ys == pytest.approx([step * k for k in range(1, len(ys) + 1)], abs=1e-9)
        assert all(ok for _, ok in side[:-1])
        assert len(side) == 3 or not side[-1][1]
        end = max((y * sign for y, ok in side if ok), default=0.0)
        assert h.band_deg[(sign + 1) // 2] == pytest.approx(sign * end, abs=1e-12)
    # the failing residual beside the band really does not insert, and the aim does (the
    # rotate-back again, from the full region test, with the plan's step count)
    assert h.rotate_back is not None and h.rotate_back.steps == res.rotate_back.steps
    assert h.rotate_back.inserted_at_deg is not None
    assert h.entry.yaw_deg == pytest.approx(h.aim_deg, abs=1e-12)


def test_the_plan_and_program_hold_the_aim_after_the_probes_only(tri):
    pair, res = tri
    plan = plan_from_result(pair, res, DesignOptions())
    aim = res.held_yaw.aim_deg
    assert plan.yaw_probes and plan.yaw_deg == 0.0
    assert plan.held_yaw_deg == pytest.approx(aim, abs=1e-12)
    s = plan.stages[0].stable
    want = Pose.from_tilt(s.x_mm, s.y_mm, s.z_mm, plan.tilt_axis, plan.tilt_deg, aim)
    assert (s.w_deg, s.p_deg, s.r_deg) == pytest.approx((want.w_deg, want.p_deg, want.r_deg), abs=1e-9)
    # the stable point is the aim's own, not the nominal one
    assert (s.x_mm, s.y_mm) == pytest.approx(res.held_yaw.entry.stable_point_mm[:2], abs=1e-12)
    assert any(n.startswith("held yaw: ") for n in plan.notes)
    prog = synthesize(pair, plan)
    probe = next(st for st in prog.steps if isinstance(st, YawProbe))
    for pose, bias in zip(probe.expected, probe.bias_deg):    # the probes: yaw 0 plus their start turn
        ref = Pose.from_tilt(pose.x_mm, pose.y_mm, pose.z_mm, plan.tilt_axis, -plan.tilt_deg if bias > 0
                             else plan.tilt_deg, bias)
        assert pose.r_deg == pytest.approx(ref.r_deg, abs=1e-9)
    after = prog.steps[prog.steps.index(probe) + 1]
    push = next(st for st in prog.steps if isinstance(st, Push))
    rb = next(st for st in prog.steps if isinstance(st, RotateBack))
    assert isinstance(after, SlowDown) and after.target.r_deg == pytest.approx(want.r_deg, abs=1e-9)
    assert push.start == after.target and push.target.r_deg == pytest.approx(want.r_deg, abs=1e-9)
    assert rb.expected[0].r_deg != 0.0


def _rotate_back_at(pair, axis, tilt, yaw, steps):
    hole, peg = HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg)
    o = Orientation(axis, tilt, yaw)
    t = A._region_test({}, Scene(hole, peg, o), 0.1, 0, coarse=True)
    e = A._entry(t, o, 0)
    return A._rotate_back(A._Clock(600.0, None), hole, peg, e, e, 0.1, pair, 0, counts=(steps,))


def test_a_pair_mirrored_through_the_lean_holds_zero_untested_and_is_symmetric():
    pair = polygon_pair(4, 5.0 * math.sqrt(2.0), 5.05 * math.sqrt(2.0))   # 10.00 in 10.10, edges on the axes
    res = analyze_region(pair)
    h = res.held_yaw
    assert h is not None and h.aim_deg == 0.0 and h.band_deg is None and h.samples == ()
    assert "mirror image through the vertical plane of the lean" in h.reason
    # the claim behind the shortcut: the rotate-back from +d is the mirror image (x -> -x, the
    # lean's plane for a tilt about X_h) of the one from -d
    n = res.rotate_back.steps
    plus = _rotate_back_at(pair, res.tilt_axis, res.tilt_deg, +0.2, n)
    minus = _rotate_back_at(pair, res.tilt_axis, res.tilt_deg, -0.2, n)
    assert plus.steps == minus.steps and plus.inserted_at_deg == minus.inserted_at_deg
    assert plus.reason == minus.reason        # (both stick, rigid: at the same tilt, the same slope)
    a = np.array(plus.stable_points_mm)
    b = np.array(minus.stable_points_mm) * np.array([-1.0, 1.0, 1.0])
    assert a.shape == b.shape and np.abs(a - b).max() < 2e-6


def test_a_chamfered_mouth_moves_the_v_but_the_program_returns_to_the_stage_yaw():
    """A 0.3 mm chamfer puts the minimum of a triangle's depth against yaw a degree off its
    aligned yaw (the tilted corner sinks deeper turned); the probes find that minimum and keep
    the turn that removes the grip's error, and the push and the rotate-back go back to the
    first stage's own yaw -- where the analysis' rotate-back is and the peg fits upright (within
    0.33 deg here: 60 - acos(r_bore / R_peg)), not where the V is lowest. (Unseen STEP pairs of
    these proportions: 15/20 and 14/20 holding the V's minimum, 20/20 and 18/20 now.)"""
    from arie_cli.cspace.tilt import fits

    pair = polygon_pair(3, 9.0 / math.sqrt(3.0), 9.09 / math.sqrt(3.0), chamfer=(0.3, 0.3))
    res = analyze_region(pair)
    plan = plan_from_result(pair, res, DesignOptions())
    v = next(e for e in res.arie if e.subspace == ("theta_z", "z"))
    first = res.stage_entries()[0]
    assert first.yaw_deg == 0.0 and abs(v.yaw_deg) >= 0.5         # the V's minimum is off the stage's yaw
    assert plan.yaw_probes and plan.yaw_deg == v.yaw_deg           # the probes turn to the V's minimum
    held = plan.yaw_after_probes_deg
    assert held == pytest.approx(first.yaw_deg + res.held_yaw.aim_deg, abs=1e-12)
    peg, bore = pair.peg.layers[0].section, pair.hole.layers[0].section
    assert fits(peg, bore, 0.0, plan.tilt_axis, math.radians(held))
    assert not fits(peg, bore, 0.0, plan.tilt_axis, math.radians(plan.yaw_deg))
    prog = synthesize(pair, plan)
    probe = next(st for st in prog.steps if isinstance(st, YawProbe))
    push = next(st for st in prog.steps if isinstance(st, Push))
    s = plan.stages[0].stable
    want = Pose.from_tilt(s.x_mm, s.y_mm, s.z_mm, plan.tilt_axis, plan.tilt_deg, held)
    assert push.target.r_deg == pytest.approx(want.r_deg, abs=1e-9)
    ref = Pose.from_tilt(0.0, 0.0, 0.0, plan.tilt_axis, plan.tilt_deg, plan.yaw_deg + probe.bias_deg[-1])
    assert probe.expected[-1].r_deg == pytest.approx(ref.r_deg, abs=1e-9)
