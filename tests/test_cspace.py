"""z*, the stable point, the basin and the capture radius against closed forms (arie.md) and an
independent sampled computation. Dimensions differ from the part library on purpose."""

import math

import numpy as np
import pytest

from arie_cli.cspace import Orientation, Scene, heightmap
from arie_cli.cspace.region import test_region as region_test
from arie_cli.cspace.testing import round_pair
from arie_cli.cspace.tilt import min_tilt_deg
from arie_cli.cspace.testing import round_section
from arie_cli.cspace.testing import three_point_closed_form as closed_form


@pytest.mark.parametrize("d_peg,d_hole,tilt", [(9.75, 9.80, 8.0), (9.75, 9.80, 10.0),
                                               (9.75, 9.80, 12.0), (14.62, 14.70, 9.0)])
def test_stable_point_matches_closed_form(d_peg, d_hole, tilt):
    res = region_test(Scene.from_pair(round_pair(d_peg, d_hole), Orientation("x", tilt)),
                      friction=0.0)
    assert res.exists, res.reason
    z0, y0 = closed_form(d_peg / 2, d_hole / 2, tilt)
    x, y, z = res.stable_point_mm
    assert abs(z - z0) < 1e-3                    # 1 um
    assert math.hypot(x, y - y0) < 2e-3          # 2 um laterally
    assert abs(z - z0) < 1e-5 and abs(y - y0) < 1e-5   # in fact ~1e-7 mm


def test_crankshaft_depth_and_capture_radius():
    res = region_test(Scene.from_pair(round_pair(9.75, 9.80), Orientation("x", 10.0)),
                      friction=0.0)
    assert res.lowest_point_depth_mm == pytest.approx(1.124, abs=5e-4)   # arie.md
    assert res.capture_radius_mm == pytest.approx(4.90, rel=0.02)
    ch = region_test(Scene.from_pair(round_pair(9.75, 9.80, chamfer=(0.5, 0.5)),
                                     Orientation("x", 10.0)), friction=0.0)
    assert ch.exists
    assert ch.capture_radius_mm - res.capture_radius_mm == pytest.approx(0.5, abs=0.05)
    # the chamfer lowers the stable point by its depth at the same (x, y) (geometry.md)
    assert ch.stable_point_mm[2] == pytest.approx(res.stable_point_mm[2] - 0.5, abs=1e-5)
    assert ch.stable_point_mm[1] == pytest.approx(res.stable_point_mm[1], abs=1e-5)


def test_tilt_about_y_moves_the_stable_point_along_x():
    pair = round_pair(11.2, 11.28)
    rx = region_test(Scene.from_pair(pair, Orientation("x", 9.0)), friction=0.0)
    ry = region_test(Scene.from_pair(pair, Orientation("y", 9.0)), friction=0.0)
    assert ry.exists and abs(ry.stable_point_mm[1]) < 1e-5
    assert abs(ry.stable_point_mm[0]) == pytest.approx(rx.stable_point_mm[1], abs=1e-5)
    assert ry.stable_point_mm[2] == pytest.approx(rx.stable_point_mm[2], abs=1e-6)


def test_min_tilt_is_acos_r_over_r():
    assert min_tilt_deg(round_section(9.75), round_section(9.80)) == pytest.approx(
        math.degrees(math.acos(9.75 / 9.80)), abs=1e-9)
    # arie.md's "29.5 in 30 needs 10.4": acos(29.5 / 30) = 10.475 deg
    assert min_tilt_deg(round_section(29.5), round_section(30.0)) == pytest.approx(10.475, abs=1e-3)


def test_tilt_too_small_and_friction_are_not_arie():
    small = region_test(Scene.from_pair(round_pair(9.75, 9.80), Orientation("x", 4.0)),
                        friction=0.0)
    assert not small.exists and "tilt too small" in small.reason
    stick = region_test(Scene.from_pair(round_pair(9.75, 9.80), Orientation("x", 10.0)),
                        friction=0.3)                       # mu > tan(10 deg) = 0.176
    assert not stick.exists and "sticks" in stick.reason


def test_heightmap_against_sampled_peg_surface():
    """Independent check: sample the tilted peg's end circle and side densely and take
    max over samples of T(p + q) - p_z with the analytic top envelope of a through bore."""
    pair = round_pair(7.7, 7.8, peg_length=12.0)
    o = Orientation("x", 11.0)
    xs = np.array([-0.6, 0.0, 0.45, 1.3])
    ys = np.array([-0.2, 0.3, 1.1, 2.4, 3.0])
    z = heightmap(pair, o, xs, ys, fine=True)
    assert z.shape == (len(ys), len(xs))
    r, big_r, length = 3.85, 3.9, 12.0
    rot = o.matrix()
    phi = np.linspace(0, 2 * np.pi, 1441)[:-1]
    hgt = np.linspace(0, length, 1201)
    ring = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
    side = np.concatenate([np.column_stack([ring, np.full(len(ring), h)]) for h in hgt])
    disk = np.concatenate([np.column_stack([ring * f, np.zeros(len(ring))])
                           for f in np.linspace(0, 1, 60)])
    pts = np.vstack([side, disk]) @ rot.T
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            px, py = pts[:, 0] + x, pts[:, 1] + y
            over = np.hypot(px, py) >= big_r          # over the top face (T = 0)
            ref = float((-pts[over, 2]).max()) if over.any() else -np.inf
            # sampling approaches z* from below within ~ slope x spacing
            assert ref <= z[i, j] + 1e-9
            assert z[i, j] - ref < 4e-3, (x, y, z[i, j], ref)


def test_refine_lp_is_the_exact_box_lp_scipy_solves():
    """refine_min's cutting-plane LP (min t, t >= c_k + g_k . u, |u|_inf <= 1) is solved in
    numpy by enumerating the arrangement's vertices; scipy's HiGHS (an independent solver)
    must find the same optimum: equal values to 1e-12 (relative), and the numpy point must
    attain it. Random planes at three gradient scales, few and many planes, and degenerate
    sets (parallel and repeated planes, a flat plane)."""
    from scipy.optimize import linprog

    from arie_cli.cspace.region import box_lp_min

    rng = np.random.default_rng(12)
    cases = []
    for _ in range(200):
        n = int(rng.integers(3, 34))
        scale = float(rng.choice([1e-3, 1.0, 30.0]))
        cases.append((rng.normal(size=n) * scale, rng.normal(size=(n, 2)) * scale))
    g = rng.normal(size=(5, 2))
    cases.append((rng.normal(size=10), np.vstack([g, g])))                  # repeated gradients
    cases.append((np.zeros(4), np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [0.0, 0.0]])))
    cases.append((np.array([0.0, 0.0, 0.0]), np.zeros((3, 2))))            # flat: any point
    for c, g in cases:
        u, t = box_lp_min(c, g[:, 0], g[:, 1])
        res = linprog([0, 0, 1], A_ub=np.column_stack([g, -np.ones(len(c))]), b_ub=-c,
                      bounds=[(-1, 1), (-1, 1), (None, None)], method="highs")
        assert res.status == 0
        tol = 1e-12 * max(1.0, float(np.abs(c).max()), float(np.abs(g).max()))
        assert abs(t - res.fun) <= tol
        assert np.all(np.abs(u) <= 1.0)
        assert abs(float(np.max(c + g @ u)) - t) <= tol
