"""The rotate-back's push model (cspace.region.pushed_aside / descend) and a polygon peg in a
round bore (Theorem 3) getting a whole plan at mu 0.1. Dimensions not used by the part library."""

import math

import numpy as np
import pytest

from arie_cli.cspace import analyze_region
from arie_cli.cspace.exact import HoleModel, PegModel
from arie_cli.cspace.heightmap import Orientation, Scene
from arie_cli.cspace.region import descend, fine_z, pushed_aside
from arie_cli.cspace.region import test_region as region_test
from arie_cli.cspace.testing import polygon_pair


@pytest.fixture(scope="module")
def square_in_round():
    # a 7.00 mm square (circumradius 4.95) in a 9.98 mm round bore
    return polygon_pair(4, 7.0 / math.sqrt(2.0), 4.99, hole_round=True)


def test_square_peg_in_round_bore_rotates_back_and_inserts_at_mu_01(square_in_round):
    res = analyze_region(square_in_round, friction=0.1)
    assert res.exists, [e.reason for e in res.arie]
    rb = res.rotate_back
    assert rb.steps > 0 and rb.inserted_at_deg is not None, rb.reason
    e = res.stage_entries()[0]
    assert e.capture_radius_mm >= math.sqrt(2.0) * 0.5          # covers the position error
    # every expected point of the schedule is a local minimum of z* at its tilt (to 1 um)
    hole, peg = HoleModel.from_features(square_in_round.hole), PegModel.from_features(square_in_round.peg)
    ring = np.array([[math.cos(a), math.sin(a)] for a in np.arange(16) * math.pi / 8])
    for t, p in zip(rb.tilts_deg, rb.stable_points_mm[1:]):
        sc = Scene(hole, peg, Orientation(res.tilt_axis, t, res.yaw_deg))
        z = fine_z(sc, np.array(p[:2]) + 1e-3 * ring)
        assert z.min() >= p[2] - 1e-6, (t, p)


def _scene_and_step(pair):
    res = analyze_region(pair, friction=0.1)
    e = res.stage_entries()[0]
    hole, peg = HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg)
    step = res.rotate_back.step_deg
    sc = Scene(hole, peg, Orientation(e.tilt_axis, e.tilt_deg - step, e.yaw_deg))
    return e, sc


def test_pushed_aside_is_the_nearest_point_of_the_region(square_in_round):
    """Brute force: no point of a fine grid about the old O_p is nearer in (x, y, z) to where the
    peg was than the point pushed_aside returns (to the grid's resolution)."""
    e, sc = _scene_and_step(square_in_round)
    q = np.array(e.stable_point_mm[:2])
    z = float(e.stable_point_mm[2])
    z_new = float(fine_z(sc, q)[0])
    assert z_new > z + 1e-6                      # the turn moved the peg into the material
    p = pushed_aside(sc, q, z)
    cost = lambda pts, zz: np.sum((pts - q) ** 2, axis=-1) + np.maximum(zz - z, 0.0) ** 2
    c = float(cost(p, fine_z(sc, p)[0]))
    assert c < (z_new - z) ** 2                  # better than being lifted straight up
    h = 2e-3
    g = np.arange(-0.3, 0.3 + h / 2, h)
    gx, gy = np.meshgrid(q[0] + g, q[1] + g)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    cb = cost(pts, fine_z(sc, pts))
    assert c <= cb.min() + 2.0 * h * math.sqrt(c) + h * h


def test_descend_reaches_the_stable_point_and_friction_holds_it(square_in_round):
    hole, peg = HoleModel.from_features(square_in_round.hole), PegModel.from_features(square_in_round.peg)
    res = analyze_region(square_in_round, friction=0.1)
    e = res.stage_entries()[0]
    sc = Scene(hole, peg, Orientation(e.tilt_axis, e.tilt_deg, e.yaw_deg))
    r = region_test(sc, friction=0.1)
    sp = np.array(r.stable_point_mm[:2])
    start = sp + np.array([0.05, -0.05])
    q, z, path, held = descend(sc, start, 0.0)
    assert not held and path > 0.05
    # to the walk's lateral tolerance (1e-4 mm) times the steepest wall about the point (< 10)
    assert z <= r.stable_point_mm[2] + 1e-3 and np.hypot(*(q - sp)) < 5e-3
    # a friction coefficient above every slope on the way: the peg does not move
    q2, z2, path2, held2 = descend(sc, start, 50.0)
    assert held2 and path2 == 0.0 and np.allclose(q2, start)


def test_yaw_period_is_the_outlines_rotational_symmetry():
    from arie_cli.cspace.analysis import yaw_period_deg
    from arie_cli.cspace.testing import polygon_section
    from arie_cli.features.model import Section

    assert yaw_period_deg(polygon_section(4, 4.0)) == pytest.approx(90.0)
    assert yaw_period_deg(polygon_section(3, 4.0, phase_deg=10.0)) == pytest.approx(120.0)
    assert yaw_period_deg(polygon_section(6, 4.0)) == pytest.approx(60.0)
    rect = Section(kind="convex_polygon", vertices=4, circumradius_mm=5.0, inradius_mm=3.0,
                   outline=((4.0, -3.0), (4.0, 3.0), (-4.0, 3.0), (-4.0, -3.0)))
    assert yaw_period_deg(rect) == pytest.approx(180.0)
    kite = Section(kind="convex_polygon", vertices=4, circumradius_mm=5.0, inradius_mm=1.0,
                   outline=((5.0, 0.0), (0.0, 2.0), (-1.0, 0.0), (0.0, -2.0)))
    assert yaw_period_deg(kite) == pytest.approx(360.0)


def test_polygon_in_round_bore_yaw_holds_its_capture_over_the_yaw_error(square_in_round):
    """The yaw the analysis holds a square in a round bore at: the capture it reports holds at
    that yaw and at +- the orientation uncertainty (tested again here, independently)."""
    import re

    res = analyze_region(square_in_round, friction=0.1, uncertainty_deg=1.5)
    m = re.search(r"held at yaw ([\d.]+) deg .* ([\d.]+) mm\)", res.tilt_reason)
    assert m, res.tilt_reason
    yaw, worst = float(m.group(1)), float(m.group(2))
    assert res.yaw_deg == pytest.approx(yaw)
    hole, peg = HoleModel.from_features(square_in_round.hole), PegModel.from_features(square_in_round.peg)
    for dy in (-1.5, 0.0, 1.5):
        r = region_test(Scene(hole, peg, Orientation(res.tilt_axis, res.tilt_deg, yaw + dy)), friction=0.1)
        assert r.exists and r.capture_radius_mm >= worst - 1e-6, (dy, r.reason)
    assert worst >= math.sqrt(2.0) * 0.5
