"""The region over the robot's orientation uncertainty (cspace.uncertainty): the error set,
the error rotation against the simulator's, and the stable points against the closed form."""

import math

import numpy as np
import pytest

from arie_cli.cspace import analyze_region
from arie_cli.cspace.heightmap import Orientation
from arie_cli.cspace.testing import polygon_pair, round_pair, three_point_closed_form
from arie_cli.cspace.uncertainty import error_set


def test_error_set_is_the_box_corners_then_the_axis_extremes():
    e2 = error_set(1.5, yaw=False)
    assert len(e2) == 8 and len(set(e2)) == 8 and all(e[2] == 0.0 for e in e2)
    assert set(e2[:4]) == {(a, b, 0.0) for a in (-1.5, 1.5) for b in (-1.5, 1.5)}
    e3 = error_set(1.5, yaw=True)
    assert len(e3) == 14 and len(set(e3)) == 14
    assert set(e3[:8]) == {(a, b, c) for a in (-1.5, 1.5) for b in (-1.5, 1.5) for c in (-1.5, 1.5)}
    assert all(sum(v != 0.0 for v in e) == 1 for e in e3[8:])
    assert error_set(0.0, yaw=True) == ()
    assert error_set(1.5, yaw=True) == e3          # deterministic order


def test_error_rotation_is_the_simulators():
    from arie_cli.sim.wrist import rot_wpr

    for axis in ("x", "y"):
        for err in [(1.0, -0.5, 1.5), (-1.5, 1.5, 0.0), (0.0, 0.0, -1.2)]:
            o = Orientation(axis, 19.2, 30.0, err)
            want = Orientation(axis, 19.2, 30.0).matrix() @ rot_wpr(*err)
            assert np.abs(o.matrix() - want).max() < 1e-14
    assert Orientation("x", 19.2, 0.0, (1.5, 0.0, 0.0)).axis_tilt_deg == pytest.approx(20.7, abs=1e-9)


def test_round_peg_error_stable_points_are_the_closed_form_at_the_turned_tilt():
    """A round peg tilted about X_h with an error dw about its own X is tilted theta + dw: its
    stable point is the three-point contact's closed form at that tilt (frictionless)."""
    r, big_r, t = 9.75 / 2, 9.80 / 2, 10.0
    res = analyze_region(round_pair(9.75, 9.80), friction=0.0, tilt_deg=t)
    e = res.arie[0]
    assert e.errors_checked == 8 and res.to_json()["arie"][0]["worst_case"]["orientations"] == 8
    points = dict(e.error_points)
    for dw in (-1.5, 1.5):
        z0, y0 = three_point_closed_form(r, big_r, t + dw)
        x, y, z = points[(dw, 0.0, 0.0)]
        assert abs(x) < 1e-3 and abs(abs(y) - abs(y0)) < 2e-3 and abs(z - z0) < 2e-3
    far = max(np.linalg.norm(np.subtract(p, e.stable_point_mm)) for p in points.values())
    assert e.stable_point_spread_mm == pytest.approx(far, abs=1e-9)
    z_lo, y_lo = three_point_closed_form(r, big_r, t - 1.5)
    z_0, y_0 = three_point_closed_form(r, big_r, t)
    assert e.stable_point_spread_mm >= math.hypot(abs(y_lo) - abs(y_0), z_lo - z_0) - 2e-3


def test_polygon_worst_case_includes_the_yaw_error():
    res = analyze_region(polygon_pair(4, 4.2, 4.3), friction=0.1)
    e = res.arie[0]
    assert e.errors_checked == 14
    assert {err[2] for err, _ in e.error_points} >= {-1.5, 1.5}
    assert e.stable_point_spread_mm > 0.0 and e.worst_error_deg is not None
    assert "orientation error" in e.reason
