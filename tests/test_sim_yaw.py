"""Soft float about the peg's own axis (inside a YawProbe step): the swing-twist split, a pure
yaw error of the peg in the grip removed by the probe, and SoftFloatOn refusing any axis but the
hole frame's x, y, z (the back-ends hold the orientation there, so the simulator must too)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from arie_cli import ir
from arie_cli.cspace.testing import polygon_pair
from arie_cli.sim.executor import Executor, InitialError
from arie_cli.sim.settings import SimSettings
from arie_cli.sim.wrist import rot_wpr, rot_z, twist_about_z
from arie_cli.synthesis import strategy_for


@pytest.mark.parametrize("swing_axis", [(1.0, 0.0), (0.6, -0.8)])
@pytest.mark.parametrize("twist_deg", [-30.0, 1.0, 72.0])
def test_twist_of_a_swing_times_a_twist_is_the_twist(twist_deg, swing_axis):
    """rot = swing @ Rz(t), swing about a horizontal axis: the split gives t back exactly."""
    ux, uy = swing_axis
    a = math.radians(17.0)                       # Rodrigues about (ux, uy, 0)
    k = np.array([[0, 0, uy], [0, 0, -ux], [-uy, ux, 0]])
    swing = np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k
    assert np.allclose(swing @ swing.T, np.eye(3), atol=1e-12)
    got = math.degrees(twist_about_z(swing @ rot_z(math.radians(twist_deg))))
    assert got == pytest.approx(twist_deg, abs=1e-9)
    # and the other order (a twist first, then the swing) has the same twist
    assert math.degrees(twist_about_z(rot_z(math.radians(twist_deg)) @ swing)) == pytest.approx(twist_deg, abs=1e-9)
    # a rotation about z alone is all twist; one about a horizontal axis alone has none
    assert math.degrees(twist_about_z(rot_z(math.radians(twist_deg)))) == pytest.approx(twist_deg, abs=1e-9)
    assert twist_about_z(rot_wpr(math.degrees(0.4), 0.0, 0.0)) == 0.0
    assert twist_about_z(rot_wpr(0.0, math.degrees(-0.7), 0.0)) == 0.0


def _without_probe(strategy: ir.Strategy) -> ir.Strategy:
    """The same program with its yaw probe (and the move back above the push) left out."""
    steps, skip = [], False
    for s in strategy.steps:
        if isinstance(s, ir.YawProbe):
            skip = True
            continue
        if skip and isinstance(s, ir.SlowDown):
            skip = False
            continue
        steps.append(s)
    return dataclasses.replace(strategy, steps=tuple(steps))


def _trial(strategy, error):
    ex = Executor(strategy, SimSettings(), error)
    r = ex.run()
    return r, ex.probe_turns_deg, ex.kept_twist_deg


def test_the_yaw_probe_removes_a_pure_yaw_error():
    """A square peg (not the library's: circumradius 6.0 in 6.07, so it fits the bore up to
    asin(6.07 / 6.0 sin 45 deg) - 45 deg = 0.67 deg of yaw) with only a 1.0 deg yaw error in
    the grip: without the probe the grip spring (1e4 N mm/rad) keeps the error and the peg comes
    upright on the mouth; the probe's mean turn is minus the error (within 0.25 deg) and the
    trial inserts."""
    strat = strategy_for(polygon_pair(4, 6.0, 6.07, depth=15.0))
    assert strat.steps_of(ir.YawProbe)
    r0, _, _ = _trial(_without_probe(strat), InitialError(dr_deg=1.0))
    assert r0.verdict == "slipped_off", r0.message
    r, turns, kept = _trial(strat, InitialError(dr_deg=1.0))
    assert len(turns) == 2 and kept == pytest.approx(sum(turns) / 2, abs=1e-12)
    assert kept + 1.0 == pytest.approx(0.0, abs=0.25), turns
    assert r.verdict == "inserted", r.message


def test_the_mirrored_probes_cancel_the_cross_tilt():
    """With a cross-tilt error (dp 1.2 deg) as well, each probe's turn is off the yaw error by
    the cross-tilt term (about dp / tan(theta) less the grip's give: over a degree), with
    opposite signs; their mean is the yaw error within 0.35 deg and the trial inserts."""
    strat = strategy_for(polygon_pair(4, 6.0, 6.07, depth=15.0))
    err = InitialError(dp_deg=1.2, dr_deg=0.8)
    r, turns, kept = _trial(strat, err)
    a, b = (t + err.dr_deg for t in turns)
    assert a * b < 0 and min(abs(a), abs(b)) > 1.0, turns
    assert kept + err.dr_deg == pytest.approx(0.0, abs=0.35), turns
    assert r.verdict == "inserted", r.message


def test_a_cross_reads_the_larger_turn(parts_dir):
    """The library cross, tilted about a diagonal, with a cross-tilt (dw -1.49 deg) and a yaw
    error (dr 0.98 deg) in the grip: the probe that starts on its V's steep side turns toward the
    yaw, the other, on the side the cross-tilt leaves creeping, hardly turns in the hold; the
    analysis reads the larger turn, so the program keeps half the yaw error or more where the mean
    would keep a fifth of it, and the trial inserts. (With the probes' solver converged the steep
    side is slower than at 50 iterations: -0.34 / -0.49 / -0.80 deg after 1 / 2 / 4 s; at 50 it
    was -0.97 after 1 s.)"""
    from arie_cli.pipeline import load_pair

    pair = load_pair(parts_dir / "cross" / "peg.step", parts_dir / "cross" / "hole.step")
    strat = strategy_for(pair)
    probe = strat.steps_of(ir.YawProbe)[0]
    assert probe.reading == "largest"
    err = InitialError(dx_mm=-0.07, dy_mm=-0.05, dw_deg=-1.49, dr_deg=0.98)
    r, turns, kept = _trial(strat, err)
    assert kept == max(turns, key=abs)
    mean = sum(turns) / len(turns)
    assert -kept >= 0.45 * err.dr_deg, turns                     # at least about half of the error, right sign
    assert abs(mean) < 0.25 * err.dr_deg, turns                  # the mean would keep less than a quarter
    assert r.verdict == "inserted", r.message


def test_soft_float_on_takes_hole_frame_axes_only():
    from arie_cli.errors import ProgramError

    assert ir.SoftFloatOn(("x", "y", "z"), 1).floating_axes == ("x", "y", "z")
    with pytest.raises(ProgramError, match="yaw_probe"):
        ir.SoftFloatOn(("x", "y", "rz"), 1)



@pytest.fixture(scope="module")
def small_triangle():
    """A 6.00 triangle in a 6.07 bore (sides), its corner on X_h: a mirror image of itself through
    the tilt plane (y -> -y), so its two probes are mirror images of each other -- in a 25 mm
    block turned 17 deg to it (as the unseen STEP pair whose probes showed this), which changes
    the hole's convex pieces away from the mouth but nothing the peg touches."""
    from arie_cli.cspace.testing import make_pair, polygon_section

    a = math.radians(-17.0)
    block = tuple((12.5 * (math.cos(a) * x - math.sin(a) * y), 12.5 * (math.sin(a) * x + math.cos(a) * y))
                  for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1)))
    pair = make_pair([polygon_section(3, 6.0 / math.sqrt(3.0))], [25.0], [polygon_section(3, 6.07 / math.sqrt(3.0))],
                     [15.0], through=False, top_outline=block)
    return ir.Strategy.from_json(strategy_for(pair).to_json())


def test_the_mirrored_probes_read_opposite_turns_under_a_cross_tilt(small_triangle):
    """The mirror through the tilt plane maps (theta, dw, dp, dr) to (-theta, -dw, dp, -dr): with a
    pure cross-tilt error dp the second probe is the mirror image of the first (the analysis' z*
    at the two probe poses agrees to 1e-4 mm), and must read the opposite turn. At the trial's 50
    solver iterations Bullet is short of converged in the probe's creep near the friction bound
    and read -0.001 / -1.375 deg (session 7); the probes run at SIM_PROBE_SOLVER_ITERATIONS."""
    probe = next(s for s in small_triangle.steps if isinstance(s, ir.YawProbe))
    assert probe.bias_deg[0] == -probe.bias_deg[1] != 0.0       # started on the steep sides, mirrored
    ex = Executor(small_triangle, SimSettings(friction=0.1), InitialError(dp_deg=1.3))
    ex.run()
    a, b = ex.probe_turns_deg
    assert abs(a + b) < 0.25, (a, b)                             # opposite, to a quarter of a degree


def test_a_chamfered_triangle_probes_read_no_turn_without_a_yaw_error():
    """A 0.3 mm mouth chamfer puts a triangle's V minimum a degree off its aligned yaw (session 7).
    The mirrored probe must be held at the mirror image of the main probe's yaw (cspace.yaw.
    probe_plan), not at the same yaw: held there it started 2 deg off its mirror image and, with no
    yaw error at all, the mean of the two turns read the V's offset (+1.00 deg on an unseen pair)."""
    import math as _m

    pair = polygon_pair(3, 9.0 / _m.sqrt(3.0), 9.09 / _m.sqrt(3.0), depth=15.0, chamfer=(0.3, 0.3))
    strat = ir.Strategy.from_json(strategy_for(pair).to_json())
    probe = strat.steps_of(ir.YawProbe)[0]
    yaw = strat.steps_of(ir.Approach)[0].target.r_deg
    assert abs(yaw) > 0.5                                          # the V's minimum is off 0
    r, turns, kept = _trial(strat, InitialError())
    assert len(turns) == 2 and kept == pytest.approx(0.0, abs=0.15), turns
    assert r.verdict == "inserted", r.message
