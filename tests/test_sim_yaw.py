"""Soft float about the peg's own axis (``"rz"`` among a SoftFloatOn's floating axes): the
swing-twist split, and a pure yaw error of the peg in the grip removed by the push."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from arie_cli import ir
from arie_cli.cspace.testing import polygon_pair
from arie_cli.sim.executor import InitialError, run_trial
from arie_cli.sim.settings import SimSettings
from arie_cli.sim.wrist import rot_z, twist_about_z
from arie_cli.synthesis import strategy_for


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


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
    assert twist_about_z(_rx(0.4) @ np.eye(3)) == 0.0 and twist_about_z(_ry(-0.7)) == 0.0


def _with_twist_free(strategy: ir.Strategy) -> ir.Strategy:
    return dataclasses.replace(strategy, steps=tuple(
        dataclasses.replace(s, floating_axes=tuple(s.floating_axes) + ("rz",)) if isinstance(s, ir.SoftFloatOn) else s
        for s in strategy.steps))


@pytest.mark.parametrize("dr_deg", [1.0, -1.5])
def test_a_pure_yaw_error_is_removed_only_with_the_twist_free(dr_deg):
    """A square peg (not the library's: circumradius 6.0 in 6.07, so it fits the bore up to
    asin(6.07 / 6.0 sin 45 deg) - 45 deg = 0.67 deg of yaw) with only a yaw error in the grip.
    Held stiffly (the grip spring, 1e4 N mm/rad) the trial slips off: the position sweep turns
    the robot, not the peg, back to the nominal yaw, and the peg comes upright on the mouth. With
    the twist free from the push on, the corner pushed into the mouth's corner turns the peg to
    the mouth's yaw (the (theta_z, z) V of the analysis has its minimum at 0 here; the turn is
    slow, the V's torque, 20 N x about 2 mm/rad, is little above the contacts' friction) and the
    trial inserts."""
    strat = strategy_for(polygon_pair(4, 6.0, 6.07, depth=15.0))
    assert run_trial(strat, SimSettings(), InitialError(dr_deg=dr_deg)).verdict == "slipped_off"
    r = run_trial(_with_twist_free(strat), SimSettings(), InitialError(dr_deg=dr_deg))
    assert r.verdict == "inserted", r.message
