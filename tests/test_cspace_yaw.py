"""The yaw probe's geometry (arie_cli.cspace.yaw): which pairs are their own mirror image through
the tilt plane, where the probe starts, and the coupling of the cross-tilt error into the turn
the corner's V finds, against the kernel's own z*. Dimensions not used by the part library."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from arie_cli.cspace import analyze_region
from arie_cli.cspace.analysis import _stable_z
from arie_cli.cspace.exact import HoleModel, PegModel
from arie_cli.cspace.heightmap import Orientation, Scene
from arie_cli.cspace.plan import plan_insertion
from arie_cli.cspace.testing import polygon_pair, polygon_section
from arie_cli.cspace.testing import cross_pair
from arie_cli.cspace.yaw import mirror_symmetric, probe_bias_deg, probe_reading, slow_side


def test_mirror_symmetry_of_regular_polygons():
    sq, tri = polygon_section(4, 5.0), polygon_section(3, 5.0)            # a corner on +X
    assert mirror_symmetric(sq, "x") and mirror_symmetric(sq, "y")
    assert mirror_symmetric(tri, "x") and not mirror_symmetric(tri, "y")   # y -> -y only
    up = polygon_section(3, 5.0, phase_deg=90.0)                           # a corner on +Y
    assert mirror_symmetric(up, "y") and not mirror_symmetric(up, "x")
    assert not mirror_symmetric(polygon_section(4, 5.0, phase_deg=10.0), "x")


def _curve(left: float, right: float):
    """A V of depth against yaw with the given slopes (mm/rad) on each side of 0."""
    ys = np.linspace(-10.0, 10.0, 41)
    return ys, [(left if y < 0 else right) * abs(math.radians(y)) for y in ys]


def test_probe_bias_from_the_slopes_of_the_v():
    u, tilt, mu, lever = 1.5, 20.0, 0.1, 7.0                # needs a slope above mu x lever = 0.7
    assert probe_bias_deg(*_curve(2.0, 2.0), u, tilt, mu, lever)[0] == 0.0
    want = u * (1.0 + 1.0 / math.tan(math.radians(tilt)))
    b, why = probe_bias_deg(*_curve(2.0, 0.1), u, tilt, mu, lever)      # only the negative side turns
    assert b == pytest.approx(-want, abs=1e-12) and "steep side" in why
    assert probe_bias_deg(*_curve(0.1, 2.0), u, tilt, mu, lever)[0] == pytest.approx(want, abs=1e-12)
    assert probe_bias_deg(*_curve(0.5, 0.6), u, tilt, mu, lever)[0] is None


def test_slow_side_of_a_shifted_v():
    """From the turn 0 the depth rises at ``a`` to one side and falls at ``d`` to the other
    (mm/rad): the descending and rising slopes are d and a, and the excess ratio is
    (d - need) / (a - need); a V whose sides both rise from 0 does not turn the peg (1.0)."""
    ys = np.linspace(-3.0, 3.0, 25)
    need = 0.7
    for a, d in ((2.6, 1.2), (2.0, 0.3), (1.5, 1.4)):
        z = [a * math.radians(-y) if y < 0 else -d * math.radians(y) for y in ys]
        desc, rise, ratio = slow_side(ys, z, 1.5, need)
        assert desc == pytest.approx(d, rel=1e-12) and rise == pytest.approx(a, rel=1e-12)
        assert ratio == pytest.approx((d - need) / (a - need), rel=1e-12)
        # its mirror image (the fall on the other side) reads the same
        assert slow_side(ys, z[::-1], 1.5, need)[2] == pytest.approx(ratio, rel=1e-12)
    desc, rise, ratio = slow_side(ys, [2.0 * abs(math.radians(y)) for y in ys], 1.5, need)
    assert (desc, ratio) == (0.0, 1.0) and rise == pytest.approx(2.0, rel=1e-12)
    assert slow_side(ys, [-0.5 * math.radians(y) if y > 0 else 0.6 * math.radians(-y) for y in ys], 1.5,
                     need)[2] == 0.0        # the rising side does not beat friction either


def test_probe_reading_mean_for_a_square_largest_for_a_cross():
    """The square's corner V keeps both sides steep under the worst cross-tilt (the whole V
    shifts): the mean; the cross (two arms, each turning one side of the V) leaves the side the
    cross-tilt turns the peg to creeping: the larger turn, after the short hold; probes with a
    start turn keep the mean."""
    from arie_cli.tolerances import YAW_PROBE_DWELL_S, YAW_PROBE_KNEE_DWELL_S

    for pair, want, hold in ((polygon_pair(4, 6.0, 6.07, depth=15.0), "mean", YAW_PROBE_DWELL_S),
                             (cross_pair(12.0, 4.0, 0.1), "largest", YAW_PROBE_KNEE_DWELL_S)):
        plan = plan_insertion(pair)
        assert plan.yaw_probes, plan.notes
        main = plan.yaw_probes[-1]
        got, h, why = probe_reading(pair, plan.tilt_axis, main.tilt_deg, plan.yaw_deg, main.stable_mm, 1.5, 0.1,
                                    pair.peg.layers[0].section.radius_mm)
        assert (got, h) == (want, hold), why
        assert (plan.yaw_probe_reading, plan.yaw_probe_dwell_s) == (want, hold)
    assert probe_reading(pair, plan.tilt_axis, main.tilt_deg, 0.0, main.stable_mm, 1.5, 0.1, 6.0, bias_deg=2.0)[0] == "mean"


@dataclass(frozen=True)
class _Turned:
    """An orientation given by its matrix (the kernel reads matrix() and tilt_deg)."""

    m: np.ndarray
    tilt_deg: float
    tilt_axis: str = "x"
    yaw_deg: float = 0.0

    def matrix(self) -> np.ndarray:
        return self.m


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _best_turn(hole, peg, tilt_deg, dp_deg):
    """The turn about the peg axis (deg) with the deepest stable point, peg at Rx(tilt) Rz(phi)
    Ry(dp): a 0.25 deg grid, then a parabola through the lowest three."""
    phis = np.arange(-6.0, 6.001, 0.25)
    zs = []
    for phi in phis:
        sc = Scene(hole, peg, _Turned(_rx(math.radians(tilt_deg)) @ _rz(math.radians(phi)) @ _ry(math.radians(dp_deg)),
                                      tilt_deg))
        zs.append(_stable_z(sc, -np.array(sc.peg.lowest_point()[:2]), 1e-5)[1])
    k = int(np.argmin(zs))
    z0, z1, z2 = zs[k - 1], zs[k], zs[k + 1]
    return float(phis[k] + 0.25 * 0.5 * (z0 - z2) / (z0 - 2 * z1 + z2))


def test_the_corner_turns_the_peg_by_the_cross_tilt_over_tan_theta_and_the_mirror_cancels_it():
    """Square 6.0 in 6.07 (circumradii): with a cross-tilt error dp the deepest turn is not the
    mouth's yaw but about dp / tan(theta) (the corner of the end face that points down the tilt
    is the lowest: sin(theta) phi = dp cos(theta) to first order); at -theta the same dp turns it
    the other way, so the mean of the mirrored pair is the yaw alone."""
    pair = polygon_pair(4, 6.0, 6.07, depth=15.0)
    res = analyze_region(pair, friction=0.1)
    tilt = res.tilt_deg
    hole, peg = HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg)
    dp = 0.5
    plus = _best_turn(hole, peg, tilt, dp)
    minus = _best_turn(hole, peg, -tilt, dp)
    assert plus == pytest.approx(dp / math.tan(math.radians(tilt)), rel=0.25)
    assert 0.5 * (plus + minus) == pytest.approx(0.0, abs=0.1)
    assert abs(_best_turn(hole, peg, tilt, 0.0)) <= 0.05


def test_the_mirrored_probe_is_the_kernels_stable_point_at_minus_theta():
    pair = polygon_pair(4, 6.0, 6.07, depth=15.0)
    plan = plan_insertion(pair)
    mirrored, main = plan.yaw_probes
    assert main.tilt_deg == plan.tilt_deg and mirrored.tilt_deg == -plan.tilt_deg
    sc = Scene(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg), Orientation("x", -plan.tilt_deg, 0.0))
    q, z = _stable_z(sc, np.array(mirrored.stable_mm[:2]), 1e-5)
    assert (float(q[0]), float(q[1]), z) == pytest.approx(mirrored.stable_mm, abs=2e-3)
    assert main.stable_mm == pytest.approx(plan.stages[0].stable.position_mm, abs=1e-12)


def test_a_pair_that_is_not_its_own_mirror_image_gets_no_probe():
    """A square turned 10 deg in the hole frame (no mirror image through either tilt plane):
    no probe; the program keeps the yaw sweep and the note says the yaw error is not removed."""
    from arie_cli.cspace.testing import make_pair

    pair = make_pair([polygon_section(4, 6.0, phase_deg=10.0)], [30.0], [polygon_section(4, 6.07, phase_deg=10.0)],
                     [15.0], through=False)
    plan = plan_insertion(pair)
    assert plan.yaw_probes == () and plan.yaw_sweep_deg > 0
    assert any(n.startswith("no yaw probe") and "mirror image" in n and "not removed" in n for n in plan.notes)


def test_a_one_sided_v_starts_the_probe_turned_at_the_kernels_stable_point_there():
    """Triangles (corner on +X, sides 8.00 in 8.09): the corner meets the mouth's corner
    askew, the V turns the peg from one side only, so the probes start turned by -+u (1 + 1 /
    tan theta) and push to the kernel's own stable point at that turn (and its mirror image)."""
    pair = polygon_pair(3, 8.00 / math.sqrt(3.0), 8.09 / math.sqrt(3.0))
    plan = plan_insertion(pair)
    mirrored, main = plan.yaw_probes
    want = 1.5 * (1.0 + 1.0 / math.tan(math.radians(plan.tilt_deg)))
    assert abs(main.bias_deg) == pytest.approx(want, abs=1e-9) and mirrored.bias_deg == -main.bias_deg
    sc = Scene(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg),
               Orientation("x", plan.tilt_deg, plan.yaw_deg + main.bias_deg))
    q, z = _stable_z(sc, np.array(main.stable_mm[:2]), 1e-5)
    assert (float(q[0]), float(q[1]), z) == pytest.approx(main.stable_mm, abs=2e-3)
    assert mirrored.stable_mm == pytest.approx((main.stable_mm[0], -main.stable_mm[1], main.stable_mm[2]), abs=1e-12)


def test_no_probe_for_round_or_non_convex_sections():
    from arie_cli.cspace.testing import round_pair
    from arie_cli.cspace.yaw import probe_plan
    from dataclasses import replace

    assert probe_plan(round_pair(9.75, 9.80), (0.0, 0.0, 0.0), 10.0, "x", (0.0, 0.0))[0] == ()
    sq = polygon_pair(4, 6.0, 6.07)
    odd = replace(sq, peg=replace(sq.peg, layers=(replace(sq.peg.layers[0], section=replace(
        sq.peg.layers[0].section, kind="nonconvex")),)))
    # a section called non-convex gets the probes when the tilt plane is a mirror line of both
    # outlines (the square's x axis is), not otherwise (h10 is not one of the square's)
    assert len(probe_plan(odd, (0.0, 0.3, 0.0), 19.0, "x", (0.1, 0.9))[0]) == 2
    probes, why = probe_plan(odd, (0.0, 0.3, 0.0), 19.0, "h10", (0.1, 0.9))
    assert probes == () and "non-convex" in why and "is not a mirror line" in why
    assert probe_plan(sq, (0.0, 0.3, 0.0), 19.0, "x", (0.1, 0.9))[0]      # the same pair, convex: probes


def _outline_section(pts, kind="nonconvex") -> "Section":
    from arie_cli.features.model import Section

    return Section(kind=kind, vertices=len(pts), circumradius_mm=max(math.hypot(*p) for p in pts),
                   outline=tuple((float(x), float(y)) for x, y in pts))


def test_mirror_lines_and_half_turn_of_outlines_with_and_without_symmetry():
    """Mirror lines through the centre (deg from X_h, mod 180) and the half turn, by hand: a
    cross has its two bars and the two diagonals (and they turn with it), a regular triangle
    its three corner lines and no half turn, an L with equal legs (centred on its box) the
    diagonal through its corner only, an L with unequal legs and a Z none, the Z a half turn."""
    from arie_cli.cspace.testing import cross_section
    from arie_cli.cspace.yaw import half_turn_symmetric, mirror_lines_deg

    cr = cross_section(14.0, 4.0)
    assert mirror_lines_deg(cr) == pytest.approx((0.0, 45.0, 90.0, 135.0), abs=1e-6)
    assert half_turn_symmetric(cr)
    assert mirror_lines_deg(cross_section(14.0, 4.0, phase_deg=20.0)) == pytest.approx((20.0, 65.0, 110.0, 155.0),
                                                                                        abs=1e-6)
    tri = polygon_section(3, 5.0)                                        # a corner on +X
    assert mirror_lines_deg(tri) == pytest.approx((0.0, 60.0, 120.0), abs=1e-6) and not half_turn_symmetric(tri)
    for sec in (polygon_section(4, 5.0), tri, polygon_section(4, 5.0, phase_deg=10.0)):   # agrees with the x / y test
        lines = mirror_lines_deg(sec)
        assert mirror_symmetric(sec, "x") == any(abs(d) < 1e-6 for d in lines)
        assert mirror_symmetric(sec, "y") == any(abs(d - 90.0) < 1e-6 for d in lines)

    def ell(a, b, t):
        raw = ((0, 0), (a, 0), (a, t), (t, t), (t, b), (0, b))
        return _outline_section([(x - a / 2.0, y - b / 2.0) for x, y in raw])

    assert mirror_lines_deg(ell(10.0, 10.0, 4.0)) == pytest.approx((45.0,), abs=1e-6)
    assert not half_turn_symmetric(ell(10.0, 10.0, 4.0))
    assert mirror_lines_deg(ell(14.0, 10.0, 4.0)) == () and not half_turn_symmetric(ell(14.0, 10.0, 4.0))
    zed = _outline_section(((-3, -2), (1, -2), (1, 0), (3, 0), (3, 2), (-1, 2), (-1, 0), (-3, 0)))
    assert mirror_lines_deg(zed) == () and half_turn_symmetric(zed)
    moved = _outline_section([(x + 1e-3, y) for x, y in cr.outline])     # off its centre by 1 um: none
    assert mirror_lines_deg(moved) == (0.0,) and not half_turn_symmetric(moved)


def test_a_non_convex_pair_gets_the_mirrored_probes_only_about_a_mirror_line():
    """A cross pair: about a diagonal (h45, a mirror line of both outlines) the two probes are
    each other's mirror image through the tilt plane (aim and stable point reflected about the
    45 deg line, tilts opposite); about h10 (not a mirror line) none, and the note says so and
    that the yaw error is not removed. The same cross turned by 16.2129 deg has its mirror line
    at an "h" axis named to 1e-3 deg (h16.213): it counts (within half the last digit)."""
    from arie_cli.cspace.testing import cross_pair
    from arie_cli.cspace.yaw import mirror_symmetric, probe_plan

    pair = cross_pair(14.0, 4.0, 0.1)
    on, why_on = probe_plan(pair, (0.3, 0.1, 1.0), 19.0, "h45", (0.5, -0.2))
    off, why_off = probe_plan(pair, (0.3, 0.1, 1.0), 19.0, "h10", (0.5, -0.2))
    assert len(on) == 2 and off == ()
    mirrored, main = on
    assert (main.tilt_deg, mirrored.tilt_deg) == (19.0, -19.0)
    assert main.approach_xy_mm == (0.5, -0.2) and main.stable_mm == (0.3, 0.1, 1.0)
    assert mirrored.approach_xy_mm == pytest.approx((-0.2, 0.5), abs=1e-12)     # reflected about y = x
    assert mirrored.stable_mm == pytest.approx((0.1, 0.3, 1.0), abs=1e-12)
    assert "(axis h45, 45.000 deg) is a mirror line" in why_on and "is not a mirror line" in why_off
    for why in (why_on, why_off):
        assert "0.000, 45.000, 90.000, 135.000 deg" in why and "maps both onto themselves" in why
    assert "yaw error is not removed" in why_off
    turned = cross_pair(14.0, 4.0, 0.1, phase_deg=16.2129)
    assert mirror_symmetric(turned.peg.layers[0].section, "h16.213")
    assert not mirror_symmetric(turned.peg.layers[0].section, "h16.215")


def test_a_cross_pairs_depth_against_yaw_follows_its_own_basin_and_is_its_mirror_image():
    """The (theta_z, z) curve of a non-convex pair is the depth the peg descends to from the
    stage's stable point at each yaw (the turn happens there). About a mirror line of the pair the
    geometry is its own mirror image, so z(+yaw) = z(-yaw) (to 2e-5 mm: the descent stops
    within its xy tolerance on a slope) and the V is strict. The lowest z* in a window around the hole (the convex
    pairs' rule) jumped to another arm's basin and read the library cross one-sided (0.25 /
    2.05 mm/rad)."""
    from arie_cli.cspace import analyze_region
    from arie_cli.cspace.testing import cross_pair
    from arie_cli.cspace.yaw import mirror_symmetric

    pair = cross_pair(14.0, 4.0, 0.1, phase_deg=16.2129)
    res = analyze_region(pair)
    assert mirror_symmetric(pair.peg.layers[0].section, res.tilt_axis), res.tilt_axis
    curve = dict(zip((round(y, 9) for y in res.yaw_curve.yaw_deg), res.yaw_curve.z_mm))
    pairs = [(y, curve[round(-y, 9)]) for y in curve if y > 0 and round(-y, 9) in curve and abs(y) <= 5.0]
    assert len(pairs) >= 4
    for y, z_minus in pairs:
        assert curve[round(y, 9)] == pytest.approx(z_minus, abs=2e-5), y
        assert curve[round(y, 9)] > curve[0.0] + 1e-4, y


@pytest.fixture(scope="module")
def long_arm_cross():
    """A cross whose arms are long against their width (16 x 5 in 16.16 x 5.16, as the unseen
    pair cross_c): tilted 19.2 deg about the diagonal its R^3 region is an ARIE, but depth against
    yaw descends only within +-0.25 deg before a shelf."""
    return cross_pair(16.0, 5.0, 0.16)


def test_the_tilt_is_raised_where_the_yaw_region_is_no_arie(long_arm_cross):
    """Algorithm 1 for the yaw: at the chosen tilt the (theta_z, z) region does not cover the yaw
    uncertainty, so the same axis at the next larger tilt (24.0 deg = 1.25 x 19.2) is tried; there
    both regions are ARIEs and the plan's stage, yaw entry and probes are the raised ones. Every
    region tried stays in arie[] (the 19.2 deg R^3 ARIE too)."""
    from arie_cli.cspace.analysis import _larger_tilts

    r = analyze_region(long_arm_cross)
    low = [e for e in r.arie if e.tilt_axis == r.tilt_axis and e.tilt_deg < r.tilt_deg]
    assert [e.subspace for e in low] == [("x", "y", "z"), ("theta_z", "z")]
    assert low[0].exists and not low[1].exists and "does not cover" in low[1].reason
    assert r.tilt_deg == pytest.approx(_larger_tilts(low[0].tilt_deg, r.min_tilt_deg)[0], abs=1e-12)
    assert r.tilt_deg == pytest.approx(1.25 * low[0].tilt_deg, abs=1e-9)
    assert ("raised to 24.00 deg by Algorithm 1 because the (theta_z, z) region at 19.20 deg about h45 is not "
            "an ARIE") in r.tilt_reason
    first, yaw = r.stage_entries()[0], r.yaw_entry()
    assert first.tilt_deg == yaw.tilt_deg == r.tilt_deg and first.exists and yaw.exists
    lo, hi = yaw.yaw_capture_deg
    assert lo <= -1.5 and hi >= 1.5
    plan = plan_insertion(long_arm_cross)
    assert plan.tilt_deg == r.tilt_deg and len(plan.yaw_probes) == 2
    assert {abs(p.tilt_deg) for p in plan.yaw_probes} == {r.tilt_deg}


def test_a_raise_that_finds_no_yaw_arie_keeps_the_stage(long_arm_cross, monkeypatch):
    """Where no larger tilt gives a (theta_z, z) ARIE, the stage stays at its tilt: its own R^3
    and yaw entries are the plan's (not the later ones tried), and the plan has no probe."""
    from arie_cli.cspace import analysis

    monkeypatch.setattr(analysis, "_larger_tilts", lambda t, m: [t + 0.05])
    r = analyze_region(long_arm_cross)
    assert r.tilt_deg == pytest.approx(19.199244, abs=1e-6) and "raised" not in r.tilt_reason
    tried = [e for e in r.arie if e.tilt_deg > r.tilt_deg]
    assert [e.subspace for e in tried] == [("x", "y", "z"), ("theta_z", "z")] and tried[0].exists
    assert not tried[1].exists
    assert r.stage_entries()[0].tilt_deg == r.tilt_deg and r.yaw_entry().tilt_deg == r.tilt_deg
    from arie_cli.cspace.plan import plan_from_result
    from arie_cli.options import DesignOptions

    plan = plan_from_result(long_arm_cross, r, DesignOptions())
    assert plan.tilt_deg == r.tilt_deg and not plan.yaw_probes
    assert any("no yaw probe" in n and "does not cover" in n for n in plan.notes)


def test_weakest_rise_finds_a_reversal_the_mean_slope_hides():
    """A V (2 mm/rad each side) whose upper side jumps up by 0.1 mm at +0.3 deg and then falls at
    1 mm/rad: the mean slope over 1.5 deg rises steeply, but walking out from the minimum the
    weakest local slope is -1 mm/rad (the interval beside the lowest sample left out)."""
    from arie_cli.cspace.yaw import weakest_rise

    ys = [0.25 * k for k in range(-6, 7)]

    def z(y):
        r = math.radians(abs(y))
        if y <= 0.3:
            return 2.0 * r
        return 2.0 * math.radians(0.3) + 0.1 - 1.0 * math.radians(y - 0.3)
    lo, hi = weakest_rise(ys, [z(y) for y in ys])
    assert lo == pytest.approx(2.0, rel=1e-9) and hi == pytest.approx(-1.0, rel=1e-9)
    # the plain V keeps rising both ways; one sample beside the lowest leaves no interval: inf
    assert weakest_rise(ys, [2.0 * math.radians(abs(y)) for y in ys]) == pytest.approx((2.0, 2.0), rel=1e-9)
    assert weakest_rise([0.0, 0.25, 0.5], [0.0, 0.1, 0.2])[0] == math.inf


def test_a_convex_pair_moves_to_the_other_axis_for_the_yaw():
    """A small triangle (5.00 in 5.05 across the sides, corner on X_h): about X_h at 19.2 deg its
    capture is short of the position error; about Y_h (no mirror line of the triangle) the R^3
    region is an ARIE but its V is one-sided, so no probe suits it. Algorithm 1 then takes X_h at
    the next larger tilt, where both regions are ARIEs and the plan probes the yaw."""
    from arie_cli.cspace.analysis import _larger_tilts

    pair = polygon_pair(3, 5.0 / math.sqrt(3.0), 5.05 / math.sqrt(3.0), depth=15.0)
    r = analyze_region(pair)
    r3 = [e for e in r.arie if e.subspace == ("x", "y", "z")]
    assert (r3[0].tilt_axis, r3[0].exists) == ("x", False) and "does not cover the position" in r3[0].reason
    assert (r3[1].tilt_axis, r3[1].exists) == ("y", True)
    assert r.tilt_axis == "x" and r.tilt_deg == pytest.approx(_larger_tilts(r3[0].tilt_deg, r.min_tilt_deg)[0], abs=1e-9)
    assert "moved to 24.00 deg about x by Algorithm 1 because the (theta_z, z) region at 19.20 deg about y" in r.tilt_reason
    assert r.stage_entries()[0].tilt_axis == "x" and r.yaw_entry().exists and r.yaw_entry().tilt_axis == "x"
    # each orientation is listed once
    keys = [(e.subspace, e.tilt_axis, e.tilt_deg) for e in r.arie]
    assert len(keys) == len(set(keys))
    plan = plan_insertion(pair)
    assert plan.tilt_axis == "x" and len(plan.yaw_probes) == 2


def test_the_mirrored_probe_is_held_at_the_mirror_image_of_the_yaw():
    """probe_plan: the main probe at the V's minimum plus its start turn, the mirrored one at minus
    that (the mirror through the tilt plane maps a yaw to its negative; the outlines are their own
    mirror images at yaw 0)."""
    from arie_cli.cspace.yaw import probe_plan

    pair = polygon_pair(3, 9.0 / math.sqrt(3.0), 9.09 / math.sqrt(3.0), depth=15.0)
    (mirrored, main), _ = probe_plan(pair, (1.0, 0.5, 0.3), 19.2, "x", (0.9, 0.4), bias_deg=2.0, yaw_deg=-1.0)
    assert (main.tilt_deg, main.bias_deg, main.yaw_deg) == (19.2, 2.0, 1.0)
    assert (mirrored.tilt_deg, mirrored.bias_deg, mirrored.yaw_deg) == (-19.2, -2.0, -1.0)
    assert mirrored.stable_mm == (1.0, -0.5, 0.3) and mirrored.approach_xy_mm == (0.9, -0.4)
    plan = plan_insertion(polygon_pair(3, 9.0 / math.sqrt(3.0), 9.09 / math.sqrt(3.0), depth=15.0, chamfer=(0.3, 0.3)))
    m, p = plan.yaw_probes
    assert abs(plan.yaw_deg) > 0.5
    assert p.yaw_deg == pytest.approx(plan.yaw_deg + p.bias_deg, abs=1e-12)
    assert m.yaw_deg == pytest.approx(-(plan.yaw_deg + p.bias_deg), abs=1e-12)


def test_a_chamfered_triangle_is_checked_at_its_full_depth():
    """The depth the program checks is the one at the stage's own yaw, where the push and the
    rotate-back are: a 0.3 mm mouth chamfer puts the triangle's V minimum a degree off 0, where
    the peg does not fit the bore upright, and the depth taken there was the chamfer's (0.3 mm,
    "seated") -- a program that called a peg 0.3 mm into the bore inserted."""
    pair = polygon_pair(3, 9.0 / math.sqrt(3.0), 9.09 / math.sqrt(3.0), depth=15.0, chamfer=(0.3, 0.3),
                        through=False)
    plan = plan_insertion(pair)
    assert abs(plan.yaw_deg) > 0.5 and plan.yaw_probes
    assert plan.target_depth_mm == pytest.approx(15.0, abs=1e-9) and plan.seated
