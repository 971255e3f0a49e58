"""Non-convex pairs (issue 10, item 5): Algorithm 1's else-branch -- tilt axes other than X_h
and Y_h (ir.TiltAxis "h<deg>"), the capture disc inside the basin, the stable point the aligned
peg descends to. Closed forms derived here, an independent z* (shapely) and dimensions not used
by the part library (the library cross is 14.00 / 4.00 in 14.10 / 4.10)."""

import json
import math

import numpy as np
import pytest

from arie_cli import ir
from arie_cli.cspace import analyze_region
from arie_cli.cspace.analysis import corner_tilt_axes
from arie_cli.cspace.exact import HoleModel, PegModel, rotation
from arie_cli.cspace.heightmap import Orientation, Scene
from arie_cli.cspace.region import test_region as region_test
from arie_cli.cspace.testing import (cross_pair, cross_section, polygon_section,
                                     prism_zstar_reference, round_section,
                                     square_diagonal_closed_form)
from arie_cli.cspace.tilt import min_tilt_deg

SPAN, ARM, CLEAR, TILT = 12.0, 3.5, 0.08, 19.2       # an unseen cross, 0.08 mm clearance


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def cross_diagonal_closed_form(span, arm, span_h, arm_h, tilt_deg):
    """O_p (x, y, z) of a cross (arms along X_h and Y_h) tilted by ``tilt_deg`` about the
    diagonal h45 over a cross mouth like it, frictionless. The end falls toward the quadrant
    between the +X and -Y arms; their tip corners (a, -s) and (s, -a) are the lowest (tied) and
    the contacts are: the side edge through (a, -s) passes through the mouth's corner
    (a', -s', 0) (two conditions; the mirror image about the diagonal gives the same for the +X
    arm), and the -Y arm's tip edge from (a, -s) to (-a, -s) crosses the mouth plane on the
    slot's far side x = -a' (one condition). With Z the peg axis and D the tip edge in the hole
    frame, O_p = C - R P - lam Z and the crossing at z = 0 puts the tip edge's parameter at
    lam Z_z / D_z, so x = -a' gives lam linearly."""
    a, s, a2, s2 = arm / 2, span / 2, arm_h / 2, span_h / 2
    r = _rz(math.pi / 4) @ _rx(math.radians(tilt_deg)) @ _rz(-math.pi / 4)
    p1, p0, c1 = np.array([a, -s, 0.0]), np.array([-a, -s, 0.0]), np.array([a2, -s2, 0.0])
    zp, d = r[:, 2], r @ (p0 - p1)
    lam = (-a2 - c1[0]) / (-zp[0] + zp[2] * d[0] / d[2])
    return c1 - r @ p1 - lam * zp


# ---------------------------------------------------------------------------- tilt axes ----
def test_tilt_axis_names_read_and_written_in_one_place():
    assert [ir.tilt_axis_name(a) for a in (0.0, 90.0, 360.0, 60.0, -30.5, 180.0, 1e-8)] == \
        ["x", "y", "x", "h60", "h-30.5", "h180", "x"]
    assert [ir.tilt_axis_deg(n) for n in ("x", "y", "h60", "h-30.5", "h180")] == [0.0, 90.0, 60.0, -30.5, 180.0]
    for bad in ("z", "h200", "h-180", "h+3", "hx", "60", "", "h"):
        with pytest.raises(ValueError, match="tilt axis must be"):
            ir.tilt_axis_deg(bad)
    with pytest.raises(ValueError, match="tilt axis must be"):
        ir.Tilt("q", 10.0, ir.Pose(), 5.0)


@pytest.mark.parametrize("phi", [0.0, 37.0, 90.0, -120.0, 180.0])
def test_a_general_axis_tilt_is_the_x_tilt_turned_about_z(phi):
    th, yaw = math.radians(19.2), math.radians(5.0)
    name = ir.tilt_axis_name(phi)
    want = _rz(math.radians(phi)) @ _rx(th) @ _rz(-math.radians(phi)) @ _rz(yaw)
    got = rotation(name, th, yaw)
    assert np.abs(got - want).max() < 1e-14
    a = np.array([math.cos(math.radians(phi)), math.sin(math.radians(phi)), 0.0])
    assert np.abs(rotation(name, th) @ a - a).max() < 1e-14              # the axis stays put
    assert math.degrees(math.acos(rotation(name, th)[2, 2])) == pytest.approx(19.2, abs=1e-9)
    # the IR writes the same rotation as W, P, R (what every back-end and the simulator read)
    pose = ir.Pose.from_tilt(1.0, 2.0, 3.0, name, 19.2, 5.0)
    assert np.abs(np.array(pose.rotation()) - got).max() < 1e-12


def test_min_tilt_about_a_turned_diagonal_is_the_stretched_section_bound():
    # a square (corners at phi + k 90) tilted about its diagonal h<phi>: stretched along the
    # other diagonal, its corners reach r / cos(theta) -- fits the mouth R until acos(r / R)
    for phi in (0.0, 25.0, -70.0):
        sq_p, sq_h = polygon_section(4, 4.2, phase_deg=phi), polygon_section(4, 4.3, phase_deg=phi)
        assert min_tilt_deg(sq_p, sq_h, ir.tilt_axis_name(phi)) == \
            pytest.approx(math.degrees(math.acos(4.2 / 4.3)), abs=1e-5)


@pytest.mark.parametrize("phi", [30.0, -50.0])
def test_square_tilted_about_a_turned_diagonal_is_the_closed_form_turned(phi):
    """The square-diagonal stable point (cspace.testing.square_diagonal_closed_form, derived
    about X_h with corners on the axes) for a pair turned by phi and tilted about h<phi>: the
    same point turned by phi, to 0.1 um -- exercises the general axis through rotation, the
    stretched section and z* alike."""
    r_peg, r_hole, tilt = 4.2, 4.3, 25.0
    p = polygon_section(4, r_peg, phase_deg=phi)
    h = polygon_section(4, r_hole, phase_deg=phi)
    from arie_cli.cspace.testing import make_pair

    pair = make_pair([p], [30.0], [h], [15.0])
    scene = Scene(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg),
                  Orientation(ir.tilt_axis_name(phi), tilt))
    t = region_test(scene, friction=0.0)
    assert t.exists, t.reason
    z0, y0 = square_diagonal_closed_form(r_peg, r_hole, tilt)
    want = _rz(math.radians(phi)) @ np.array([0.0, y0, z0])
    assert np.abs(np.array(t.stable_point_mm) - want).max() < 1e-4, (t.stable_point_mm, want)


def test_corner_axes_of_a_cross_lower_the_diagonals_between_the_arms_first():
    axes = corner_tilt_axes(cross_section(SPAN + CLEAR, ARM + CLEAR))
    # re-entrant corners (a, a) at 45 + k 90 deg: the axes 90 deg on, then the 8 tip corners
    assert axes[:4] == ["h45", "h135", "h-135", "h-45"]
    assert len(axes) == 12
    tip = math.degrees(math.atan2((ARM + CLEAR) / 2, (SPAN + CLEAR) / 2))
    assert ir.tilt_axis_name(round(tip + 90.0, 3)) in axes[4:]
    assert corner_tilt_axes(round_section(8.0)) == []


# ---------------------------------------------------------------- the cross's R^3 region ----
@pytest.fixture(scope="module")
def cross_scene():
    pair = cross_pair(SPAN, ARM, CLEAR)
    return Scene(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg),
                 Orientation("h45", TILT))


def test_cross_tilted_about_its_diagonal_stable_point_is_the_closed_form(cross_scene):
    """Two arm tips funnelled into their slots: the stable point from the three contacts
    (cross_diagonal_closed_form) to 1 um, on the diagonal's mirror plane (x = -y), with and
    without friction (friction changes the basin, not the contacts)."""
    want = cross_diagonal_closed_form(SPAN, ARM, SPAN + CLEAR, ARM + CLEAR, TILT)
    for mu in (0.0, 0.1):
        t = region_test(cross_scene, friction=mu, capture="basin")
        assert t.exists, t.reason
        assert np.abs(np.array(t.stable_point_mm) - want).max() < 1e-3, (t.stable_point_mm, want)
        assert abs(t.stable_point_mm[0] + t.stable_point_mm[1]) < 1e-6
        assert "three-point contact" in t.reason
        assert t.capture_centre_mm is not None and t.capture_radius_mm > math.sqrt(2) * 0.5


def test_cross_kernel_z_matches_an_independent_prism_z(cross_scene):
    """z* of the non-convex pair from the kernel against prism_zstar_reference (shapely
    triangles, projection containment, bisection) at the stable point and around it: equal to
    1 um, and the reference rises in every direction 10 um away (a strict minimum)."""
    t = region_test(cross_scene, friction=0.1, capture="basin")
    x, y, z = t.stable_point_mm
    rot = rotation("h45", math.radians(TILT))
    peg = cross_section(SPAN, ARM).outline
    mouth = cross_section(SPAN + CLEAR, ARM + CLEAR).outline
    assert prism_zstar_reference(peg, 30.0, rot, mouth, x, y) == pytest.approx(z, abs=1e-3)
    for k in range(8):
        a = k * math.pi / 4
        qx, qy = x + 0.01 * math.cos(a), y + 0.01 * math.sin(a)
        zr = prism_zstar_reference(peg, 30.0, rot, mouth, qx, qy)
        assert zr > z + 1e-5
        assert float(cross_scene.zstar(np.array([qx]), np.array([qy]), fine=True)[0]) == pytest.approx(zr, abs=1e-3)


def test_cross_about_x_h_has_no_arie_and_the_analysis_says_why():
    """Arms along X_h: about X_h (and Y_h) the lowest part is the -Y arm's whole tip edge, not a
    point (Theorem 1 fails): no isolated minimum. Algorithm 1 goes on to the corner axes, finds
    the diagonal's ARIE and its rotate-back; every region is reported with its reason."""
    pair = cross_pair(SPAN, ARM, CLEAR)
    res = analyze_region(pair, friction=0.1)
    r3 = [e for e in res.arie if e.subspace == ("x", "y", "z")]
    assert [e.tilt_axis for e in r3[:2]] == ["x", "y"]
    assert not r3[0].exists and not r3[1].exists and all(e.reason for e in r3)
    chosen = next(e for e in r3 if e.exists)
    assert chosen.tilt_axis in ("h45", "h135", "h-45", "h-135")
    assert res.tilt_axis == chosen.tilt_axis
    # the chosen region by symmetry is the h45 one turned by a multiple of 90 deg
    want = cross_diagonal_closed_form(SPAN, ARM, SPAN + CLEAR, ARM + CLEAR, res.tilt_deg)
    k = (ir.tilt_axis_deg(chosen.tilt_axis) - 45.0) / 90.0
    assert abs(k - round(k)) < 1e-9
    want = _rz(math.radians(90.0 * round(k))) @ want
    assert np.abs(np.array(chosen.stable_point_mm) - want).max() < 1e-3
    assert res.rotate_back.inserted_at_deg is not None, res.rotate_back.reason
    j = res.to_json()
    assert j["arie"][r3.index(chosen)]["capture_centre_mm"] == [round(v, 6) for v in chosen.capture_centre_mm]
    # the regions of arie analyze --json, with the general axis and the capture centre
    from importlib import resources

    import jsonschema

    schema = json.loads(resources.files("arie_cli.schemas").joinpath("analysis.schema.json").read_text())
    for region in j["arie"]:
        jsonschema.validate(region, {"$defs": schema["$defs"], "$ref": "#/$defs/region"})


def test_a_cross_program_tilts_about_the_general_axis_and_round_trips():
    from arie_cli.backends.json_program import emit_json, load_schema, read_program
    from arie_cli.cspace.plan import plan_insertion
    from arie_cli.synthesis import synthesize

    import jsonschema

    pair = cross_pair(SPAN, ARM, CLEAR)
    plan = plan_insertion(pair)
    s = synthesize(pair, plan, name="cross")
    tilt = s.steps_of(ir.Tilt)[0]
    assert tilt.axis == plan.tilt_axis and tilt.axis.startswith("h")
    want = rotation(tilt.axis, math.radians(plan.tilt_deg), math.radians(plan.yaw_deg))
    assert np.abs(np.array(tilt.target.rotation()) - want).max() < 1e-12
    rb = s.steps_of(ir.RotateBack)[0]
    assert rb.axis == tilt.axis
    last = rb.poses[-1]
    assert (last.w_deg, last.p_deg) == (0.0, 0.0)           # tilt removed at the end
    text = emit_json(s)
    jsonschema.validate(json.loads(text), load_schema())
    assert read_program(text) == s
    # approach: the capture disc's analysis point, every start within sqrt(2) u of it descends
    assert plan.capture_radius_mm >= math.sqrt(2) * 0.5


def test_no_arie_message_names_every_region_and_the_position_error_that_would_do():
    """With a position error no capture disc covers, the message lists every region Algorithm 1
    tried with its reason and names the largest error one of them covers; designing for that
    error (a little less) then gives a program."""
    from arie_cli.cspace.plan import plan_insertion
    from arie_cli.errors import InfeasibleError
    from arie_cli.options import DesignOptions

    pair = cross_pair(SPAN, ARM, CLEAR)
    with pytest.raises(InfeasibleError) as ei:
        plan_insertion(pair, DesignOptions(tilt_deg=TILT, uncertainty_mm=1.5))
    msg = ei.value.problem
    res = analyze_region(pair, tilt_deg=TILT, uncertainty_mm=1.5)
    r3 = [e for e in res.arie if e.subspace == ("x", "y", "z")]
    assert f"none of the {len(r3)} regions" in msg
    for i, e in enumerate(r3):
        assert f"{i + 1}) R3 (x, y, z) at {TILT:.2f} deg about {e.tilt_axis}: " in msg
    best = max(e.capture_radius_mm for e in r3 if e.covers_up_to_mm is not None)
    assert f"position error up to {best / math.sqrt(2):.3f} mm" in msg
    plan = plan_insertion(pair, DesignOptions(tilt_deg=TILT, uncertainty_mm=0.99 * best / math.sqrt(2)))
    assert plan.capture_radius_mm == pytest.approx(best)


# ------------------------------------------------------- which minimum, which yaw: the keyed shaft --
def test_grid_sink_follows_steepest_descent_to_the_nearest_well():
    """Two wells, the right one deeper: descent from the left half ends in the left well (the
    grid cell of (-1, 0) exactly), from the right half in the right one."""
    from arie_cli.cspace.region import _grid_sink

    xs = np.linspace(-2.0, 2.0, 81)
    ys = np.linspace(-1.0, 1.0, 41)
    gx, gy = np.meshgrid(xs, ys)
    z = (gx ** 2 - 1.0) ** 2 - 0.3 * gx + gy ** 2
    i, j = _grid_sink(z, (5, 30))                    # start at (-0.5, -0.75)
    assert (xs[j], ys[i]) == (pytest.approx(-0.95, abs=1e-12), pytest.approx(0.0, abs=1e-12))
    i, j = _grid_sink(z, (35, 45))
    assert ys[i] == pytest.approx(0.0, abs=1e-12) and xs[j] > 0.9
    assert np.unravel_index(int(np.argmin(z)), z.shape) == (i, j)     # that one is the global minimum


def test_keyed_shaft_stable_point_is_where_the_aligned_peg_descends(parts_dir):
    """About Y_h the keyed shaft's lowest z* lies with the key hanging in the round part of the
    bore, O_p 2.9 mm off the axis -- no rotate-back from there inserts. The non-convex rule
    (capture="basin") takes the minimum the aligned peg descends to: within 0.1 mm of the axis."""
    from arie_cli.pipeline import load_pair

    pair = load_pair(parts_dir / "keyed_shaft" / "peg.step", parts_dir / "keyed_shaft" / "hole.step")
    scene = Scene(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg),
                  Orientation("y", 19.199244233993625))
    glob = region_test(scene, friction=0.1)
    ours = region_test(scene, friction=0.1, capture="basin")
    assert math.hypot(*glob.stable_point_mm[:2]) > 2.5
    assert math.hypot(*ours.stable_point_mm[:2]) < 0.1
    assert ours.stable_point_mm[2] > glob.stable_point_mm[2]          # a local, not the global, minimum


def test_a_yaw_turn_never_ends_where_the_peg_does_not_fit(parts_dir):
    """The (theta_z, z) entry of a non-convex pair exists only at a yaw where the peg fits the
    bore upright (tilt.fits): the library cross tilted 19.2 deg about h60 (not one of its mirror
    lines) descends deepest from its stable point turned -1.25 deg (-1.875 deg when the curve
    was the lowest z* near the hole, which jumped basins), where its arms are off their slots
    (it fits only within +-0.41 deg)."""
    from arie_cli.cspace.analysis import _Clock, _yaw_subspace
    from arie_cli.cspace.tilt import fits
    from arie_cli.pipeline import load_pair

    pair = load_pair(parts_dir / "cross" / "peg.step", parts_dir / "cross" / "hole.step")
    scene = Scene(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg),
                  Orientation("h60", 19.199244233993625))
    e, curve = _yaw_subspace(scene, 0.1, 1.5, pair, _Clock(60.0, None), {}, "basin")
    assert e.yaw_deg == pytest.approx(-1.25, abs=1e-9)
    assert min(curve.z_mm) == curve.z_mm[curve.yaw_deg.index(e.yaw_deg)]
    assert not fits(pair.peg.layers[0].section, pair.hole.section, 0.0, "h60", math.radians(e.yaw_deg))
    assert not e.exists and "does not fit the bore upright" in e.reason
    # ... and the library's three non-convex parts compile: an R^3 ARIE and a rotate-back
    for name in ("cross", "l_shape", "keyed_shaft"):
        pair = load_pair(parts_dir / name / "peg.step", parts_dir / name / "hole.step")
        res = analyze_region(pair)
        assert res.exists and res.rotate_back.inserted_at_deg is not None, (name, res.rotate_back.reason)
