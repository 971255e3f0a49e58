"""Polygon pairs (Theorems 3-4): an ARIE at the chosen tilt, the (theta_z, z) yaw alignment and
Algorithm 1's report of every region tried. Dimensions not used by the part library."""

import math

import pytest

from arie_cli.cspace import analyze_region
from arie_cli.cspace.testing import polygon_pair, polygon_section
from arie_cli.cspace.tilt import min_tilt_deg


@pytest.mark.parametrize("n,r_peg,r_hole", [(4, 4.2, 4.3), (3, 4.0, 4.12)])
def test_polygon_in_polygon_has_an_arie_and_a_yaw_alignment(n, r_peg, r_hole):
    res = analyze_region(polygon_pair(n, r_peg, r_hole), friction=0.1)
    e0 = res.arie[0]
    assert e0.subspace == ("x", "y", "z") and e0.exists, e0.reason
    assert res.tilt_deg > res.min_tilt_deg
    assert e0.lowest_point_depth_mm > 0                    # L_p below the mouth
    assert e0.capture_radius_mm > 0.5                      # covers the position uncertainty
    yaw = [e for e in res.arie if e.subspace == ("theta_z", "z")]
    assert len(yaw) == 1 and yaw[0].exists, yaw[0].reason
    # aligned with the mouth up to the small turn that best fits the tilted (stretched)
    # section: exactly 0 for the square (symmetric about the tilt plane)
    assert abs(yaw[0].yaw_deg) <= (1e-9 if n == 4 else 1.5)
    lo, hi = yaw[0].yaw_capture_deg
    assert lo <= -1.5 and hi >= 1.5
    yc, zc = res.yaw_curve.yaw_deg, res.yaw_curve.z_mm
    k = zc.index(min(zc))
    inside = [i for i, y in enumerate(yc) if lo - 1e-9 <= y - yc[k] <= hi + 1e-9]
    left = [zc[i] for i in inside if i <= k]
    right = [zc[i] for i in inside if i >= k]
    assert all(a > b for a, b in zip(left, left[1:]))      # descends toward the alignment
    assert all(a < b for a, b in zip(right, right[1:]))
    assert res.rotate_back.inserted_at_deg is not None
    j = res.to_json()
    assert j["arie"][-1]["subspace"] == ["theta_z", "z"] and "yaw_capture_deg" in j["arie"][-1]


def test_polygon_min_tilt_is_the_stretched_section_bound():
    # square in square, sides parallel to the tilt axis' normal: a / cos(theta) = A
    sq_p = polygon_section(4, 4.2, phase_deg=45.0)
    sq_h = polygon_section(4, 4.3, phase_deg=45.0)
    assert min_tilt_deg(sq_p, sq_h) == pytest.approx(math.degrees(math.acos(4.2 / 4.3)), abs=1e-5)


def test_square_peg_in_round_hole_reports_every_region_tried():
    res = analyze_region(polygon_pair(4, 4.0, 4.08, hole_round=True), friction=0.0)
    tried = [e for e in res.arie if e.subspace == ("x", "y", "z")]
    assert tried[-1].exists and not any(e.exists for e in tried[:-1])
    assert len(tried) >= 2 and all(e.reason for e in tried)
    assert res.tilt_deg == pytest.approx(tried[-1].tilt_deg)
    assert "raised" in res.tilt_reason
    assert tried[-1].capture_radius_mm > 0.5


def test_square_tilted_about_its_diagonal_sits_with_its_corner_in_the_mouths_corner():
    """The stable point of a square peg tilted about a diagonal over a square mouth, from the
    geometry alone (cspace.testing.square_diagonal_closed_form): the side edge through the
    lowest corner passes through the mouth's corner, both lower end-face edges cross the rim's
    sides. The analysis finds it to 0.1 um (frictionless, forced tilt)."""
    from arie_cli.cspace.testing import square_diagonal_closed_form

    for r_peg, r_hole, tilt in ((5.0 * math.sqrt(2), 5.05 * math.sqrt(2), 19.2), (4.2, 4.3, 25.0)):
        res = analyze_region(polygon_pair(4, r_peg, r_hole, depth=15.0), tilt_deg=tilt, friction=0.0)
        e = res.arie[0]
        assert e.exists and e.tilt_deg == tilt, e.reason
        z0, y0 = square_diagonal_closed_form(r_peg, r_hole, tilt)
        x, y, z = e.stable_point_mm
        assert abs(x) < 1e-4 and abs(y - y0) < 1e-4 and abs(z - z0) < 1e-4, (e.stable_point_mm, (y0, z0))


@pytest.mark.parametrize("n, r_peg, r_hole, tilt", [(4, 4.0, 4.08, 30.0), (3, 4.0, 4.1, 30.0), (6, 4.0, 4.05, 30.0)])
def test_polygon_peg_in_round_bore_touches_the_circle_with_its_corners(n, r_peg, r_hole, tilt):
    """Theorem 3: a convex polygon peg meets a round bore only with its corners (its side and
    end-face edges). At the stable point at least three of them reach the bore's circle (to
    0.1 um) somewhere over the bore's depth, and none reaches beyond it."""
    from arie_cli.cspace.exact import rotation
    from arie_cli.cspace.testing import polygon_section, prism_radial_reach

    res = analyze_region(polygon_pair(n, r_peg, r_hole, hole_round=True, depth=15.0), tilt_deg=tilt, friction=0.0)
    e = next(e for e in res.arie if e.subspace == ("x", "y", "z") and e.exists)
    rot = rotation(e.tilt_axis, math.radians(e.tilt_deg), math.radians(e.yaw_deg))
    reach = prism_radial_reach(polygon_section(n, r_peg).outline, 30.0, rot, e.stable_point_mm, -15.0, 0.0)
    assert max(reach) <= r_hole + 1e-4                      # nothing of the peg outside the bore
    touching = [r for r in reach if r >= r_hole - 1e-4]
    assert len(touching) >= 3, sorted(reach, reverse=True)[:4]


def test_largest_inset_is_the_lp_scipy_solves():
    """fits' convex-mouth test is the LP max s s.t. n_i . t + s <= b_i, solved in numpy by the
    three-side vertices (tilt.largest_inset); scipy's HiGHS (an independent solver) gives the
    same optimum to 1e-12 on random convex mouths and outlines, squares included (parallel
    sides: the maximisers form a segment)."""
    import numpy as np
    from scipy.optimize import linprog

    from arie_cli.cspace.tilt import largest_inset

    rng = np.random.default_rng(5)
    mouths = [np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]) * 7.14,
              np.array([[2.0, -1.0], [2.0, 1.0], [-2.0, 1.0], [-2.0, -1.0]])]
    while len(mouths) < 120:
        ang = np.sort(rng.uniform(0.0, 2.0 * np.pi, int(rng.integers(3, 30))))
        if np.diff(np.r_[ang, ang[0] + 2.0 * np.pi]).max() < 0.9 * np.pi:    # a closed convex mouth
            mouths.append(np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(1.0, 10.0))
    for poly in mouths:
        e = np.roll(poly, -1, axis=0) - poly
        n = np.column_stack([e[:, 1], -e[:, 0]]) / np.linalg.norm(e, axis=1)[:, None]
        pts = rng.normal(size=(int(rng.integers(3, 20)), 2)) * rng.uniform(0.1, 3.0)
        b = np.einsum("ij,ij->i", n, poly) - (pts @ n.T).max(axis=0)
        res = linprog(c=[0, 0, -1], A_ub=np.column_stack([n, np.ones(len(n))]), b_ub=b,
                      bounds=[(None, None), (None, None), (None, None)], method="highs")
        assert res.status == 0
        assert largest_inset(n, b) == pytest.approx(-res.fun, abs=1e-12)


@pytest.mark.parametrize("pair_args", [(4, 4.2, 4.3, {}), (3, 4.0, 4.12, {"through": False}),
                                       (4, 4.2, 4.3, {"chamfer": (0.3, 0.3)})])
def test_yaw_depth_grid_skips_only_resting_starts(pair_args):
    """The yaw sweep's start grid leaves out the starts where L_p rests on the top face (z* is
    at least the resting height there); it must pick the same start, and so the same depth,
    bit for bit, as z* over the whole 41 x 41 window -- through and blind bores, a chamfer."""
    import numpy as np

    from arie_cli.cspace import Orientation, Scene
    from arie_cli.cspace.analysis import _stable_z
    from arie_cli.cspace.region import refine_min

    n, rp, rh, kw = pair_args
    pair = polygon_pair(n, rp, rh, **kw)
    for yaw in (-30.0, -7.5, 0.0, 3.75, 22.5):
        sc = Scene.from_pair(pair, Orientation("x", 19.2, yaw))
        centre = -np.array(sc.peg.lowest_point()[:2])
        hw = sc.hole.mouth.rmax * 1.2
        xs, ys = centre[0] + np.linspace(-hw, hw, 41), centre[1] + np.linspace(-hw, hw, 41)
        z = sc.zstar(*np.meshgrid(xs, ys))                       # the whole window
        assert np.isfinite(z).all()
        i, j = np.unravel_index(int(np.argmin(z)), z.shape)
        want = refine_min(sc, np.array([xs[j], ys[i]]), 1.5 * (xs[1] - xs[0]), xtol=1e-4, planes=False)
        got = _stable_z(sc, centre, 1e-4)
        assert np.array_equal(got[0], want[0]) and got[1] == want[1]
