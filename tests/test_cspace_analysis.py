"""analyze_region: JSON contract, tilt choice, rotate-back, stepped shafts, plot, errors."""

import json
import math

import pytest

from arie_cli.cspace import Orientation, Scene, analyze_region, plot
from arie_cli.cspace.region import test_region as region_test
from arie_cli.cspace.tilt import choose_tilt
from arie_cli.cspace.testing import round_pair, stepped_pair, three_point_closed_form as closed_form
from arie_cli.errors import GeometryError, InputError, OutputError

KEYS = {"tilt_deg", "min_tilt_deg", "tilt_reason", "friction", "arie", "rotate_back"}
ENTRY_KEYS = {"subspace", "fixed", "stage", "exists", "reason", "stable_point_mm",
              "lowest_point_depth_mm", "capture_radius_mm"}


@pytest.fixture(scope="module")
def crank0():
    return analyze_region(round_pair(9.75, 9.80, peg_length=24.0), friction=0.0)


def test_json_contract_and_determinism(crank0):
    j = crank0.to_json()
    assert set(j) == KEYS
    assert set(j["rotate_back"]) >= {"steps", "step_deg", "stable_points_mm"}
    e0 = j["arie"][0]
    # the first stage's region also reports its worst case over the orientation errors
    assert set(e0) == ENTRY_KEYS | {"stable_point_spread_mm", "worst_case"}
    assert e0["subspace"] == ["x", "y", "z"] and e0["stage"] == 0
    assert e0["worst_case"]["orientations"] == 8          # a round peg: no yaw, 4 corners + 4 extremes
    assert set(e0["fixed"]) == {"tilt_axis", "tilt_deg", "yaw_deg"}
    again = analyze_region(round_pair(9.75, 9.80, peg_length=24.0), friction=0.0).to_json()
    assert json.dumps(j, sort_keys=True) == json.dumps(again, sort_keys=True)


def test_tilt_choice_names_the_deciding_bound(crank0):
    assert crank0.min_tilt_deg == pytest.approx(math.degrees(math.acos(9.75 / 9.80)), abs=0.01)
    # the three-point bound holds for every orientation within the 1.5 deg uncertainty, + 1 deg margin
    assert crank0.tilt_deg == pytest.approx(crank0.min_tilt_deg + 1.5 + 1.0, abs=1e-9)
    assert crank0.tilt_reason.startswith("three-point contact")
    e = crank0.arie[0]
    assert e.exists and e.capture_radius_mm == pytest.approx(4.9, rel=0.02)
    forced = analyze_region(round_pair(9.75, 9.80), friction=0.0, tilt_deg=10.0)
    assert forced.tilt_deg == 10.0 and forced.tilt_reason == "forced by --tilt"
    assert forced.arie[0].stable_point_mm[2] == pytest.approx(-0.2771, abs=1e-4)
    # friction decides: tan(theta)/2 > 1.5 mu at the worst orientation, + 1 deg margin
    t, why = choose_tilt(crank0.min_tilt_deg, 0.2, 1.5)
    assert why.startswith("friction") and t == pytest.approx(math.degrees(math.atan(2 * 1.5 * 0.2)) + 1.5 + 1.0)
    assert choose_tilt(1.0, 0.0, 3.0) == (9.0, choose_tilt(1.0, 0.0, 3.0)[1])
    assert "uncertainty" in choose_tilt(1.0, 0.0, 3.0)[1]
    # ... but at mu 0.2 the valley towards the three-point contact (both chord ends on the
    # rim, floor slope ~0.3 between walls of slope ~3) squeezes the peg: friction ~2.7 mu
    # stops it (the simulator agrees, test_sim_validation), so Algorithm 1 raises the tilt
    stick = region_test(Scene.from_pair(round_pair(9.75, 9.80), Orientation("x", t)),
                        friction=0.2)
    assert not stick.exists and "sticks" in stick.reason
    raised = analyze_region(round_pair(9.75, 9.80), friction=0.2)
    assert raised.exists and raised.tilt_deg > t + 5.0 and "raised to" in raised.tilt_reason


def test_rotate_back_schedule(crank0):
    rb = crank0.rotate_back
    assert rb.steps >= math.ceil(crank0.tilt_deg / 2.0) and rb.step_deg <= 2.0 + 1e-12
    assert rb.steps * rb.step_deg == pytest.approx(crank0.tilt_deg)
    assert rb.inserted_at_deg is not None and rb.inserted_at_deg < crank0.min_tilt_deg
    zs = [p[2] for p in rb.stable_points_mm]
    assert all(b < a for a, b in zip(zs, zs[1:]))          # each step goes deeper
    assert rb.stable_points_mm[0] == crank0.arie[0].stable_point_mm


def test_stepped_shaft_single_tilt_puts_the_shoulder_in_a_three_point_contact():
    """One tilt for the whole peg: the 17 mm end hangs in the 24 mm bore and the 23.4 mm
    layer's shoulder (6 mm up the axis from O_p) sits where arie.md's closed form puts a lone
    23.4 mm peg over the 24 mm hole at that tilt."""
    pair = stepped_pair([17.0, 23.4], [6.0, 14.0], 24.0, depth=30.0)
    for mu in (0.0, 0.1):
        res = analyze_region(pair, friction=mu)
        stages = res.stage_entries()
        assert [e.stage for e in stages] == [1] and res.exists
        assert "one tilt for the whole stepped peg" in res.tilt_reason
        e = stages[0]
        assert e.tilt_deg > math.degrees(math.acos(11.7 / 12.0))
        th = math.radians(e.tilt_deg)
        z0, y0 = closed_form(11.7, 12.0, e.tilt_deg)
        x, y, z = e.stable_point_mm
        # the shoulder's centre is O_p + 6 mm along the axis, (0, -sin, cos) for a tilt about X_h
        sy, sz = y - 6.0 * math.sin(th), z + 6.0 * math.cos(th)
        assert abs(sz - z0) < 1e-5 and abs(sy - y0) < 1e-5 and abs(x) < 1e-5
        rb = res.rotate_back
        assert rb.steps > 0 and rb.inserted_at_deg is not None
        zs = [p[2] for p in rb.stable_points_mm]
        assert all(b < a for a, b in zip(zs, zs[1:]))      # each step goes deeper


def test_stepped_shaft_single_tilt_with_layers_against_the_walls():
    """Three layers at one tilt: the stable point holds the peg at the mouth with its lower
    layers against the bore walls (no closed form); it is strict and one stage does it all."""
    pair = stepped_pair([17.0, 20.6, 23.4], [9.0, 9.0, 14.0], 24.0, depth=40.0)
    res = analyze_region(pair, friction=0.0)
    assert [e.stage for e in res.stage_entries()] == [2] and res.exists
    assert "other parts against the bore walls" in res.stage_entries()[0].reason
    assert res.rotate_back.inserted_at_deg is not None


def test_stepped_shaft_one_arie_per_stage_in_order():
    pair = stepped_pair([17.0, 20.6, 23.4], [9.0, 9.0, 14.0], 24.0, depth=40.0)
    res = analyze_region(pair, friction=0.0, stepped="per_layer")
    stages = res.stage_entries()
    assert [e.stage for e in stages] == [0, 1, 2]
    assert all(e.exists for e in stages)
    tilts = [e.tilt_deg for e in stages]
    assert tilts == sorted(tilts, reverse=True)              # the tilt returns stage by stage
    for e in stages[1:]:
        assert "back-projection holds" in e.reason
    for k, e in enumerate(stages):                           # stage k's bound acos(r_k / R)
        r = [8.5, 10.3, 11.7][k]
        assert e.tilt_deg > math.degrees(math.acos(r / 12.0))
    assert res.rotate_back.inserted_at_deg is not None


def test_plot_png(tmp_path, crank0):
    out = tmp_path / "z.png"
    plot(crank0, out)
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    with pytest.raises(OutputError):
        plot(crank0, out)                                    # refuses to overwrite
    plot(crank0, out, force=True)
    assert out.read_bytes() == data                          # deterministic bytes
    with pytest.raises(OutputError):
        plot(crank0, tmp_path / "z.jpg")


def test_bad_input_raises_one_line_errors():
    with pytest.raises(InputError, match="friction"):
        analyze_region(round_pair(9.75, 9.80), friction=-0.1)
    with pytest.raises(InputError, match="tilt"):
        analyze_region(round_pair(9.75, 9.80), tilt_deg=75.0)
    with pytest.raises(GeometryError):
        analyze_region(round_pair(10.0, 9.9))


def test_an_analysis_past_its_time_bound_stops_with_a_clear_error(monkeypatch):
    """No analysis runs on without a word: past CSPACE_ANALYSIS_MAX_S a GeometryError names the
    peg's file and the step it stopped in."""
    import arie_cli.cspace.analysis as an
    from arie_cli.errors import GeometryError

    monkeypatch.setattr(an, "CSPACE_ANALYSIS_MAX_S", 0.0)
    with pytest.raises(GeometryError, match=r"<model>: the configuration-space analysis stopped after 0 s "
                                            r"\(stage 1, the R\^3 region at tilt"):
        analyze_region(round_pair(9.75, 9.8))


def test_convex_partition_is_exact_fast_and_bounded():
    """The partition covers a non-convex ring exactly with convex pieces (a 512-point noisy
    circle and the cross), and a ring over the bound is refused with a message."""
    import time

    import numpy as np
    from shapely.geometry import Polygon

    from arie_cli.cspace.pieces import convex_partition, is_convex
    from arie_cli.errors import GeometryError
    from arie_cli.tolerances import CSPACE_PARTITION_MAX_VERTICES

    rng = np.random.default_rng(0)
    a = np.linspace(0, 2 * np.pi, 512, endpoint=False)
    r = 6 + rng.normal(0, 1e-3, 512)
    noisy = np.column_stack([r * np.cos(a), r * np.sin(a)])
    cross = np.array([[-2, -7], [2, -7], [2, -2], [7, -2], [7, 2], [2, 2], [2, 7], [-2, 7], [-2, 2], [-7, 2],
                      [-7, -2], [-2, -2]], float)
    for ring, most in ((noisy, 512), (cross, 5)):
        t = time.perf_counter()
        parts = convex_partition(ring)
        assert time.perf_counter() - t < 30.0          # a bound, not a benchmark: it was cubic
        assert all(is_convex(p) for p in parts) and len(parts) <= most
        union = Polygon(parts[0])
        for p in parts[1:]:
            union = union.union(Polygon(p))
        assert abs(union.area - Polygon(ring).area) < 1e-9
        assert abs(sum(Polygon(p).area for p in parts) - Polygon(ring).area) < 1e-9   # no overlap
    big = np.column_stack([np.cos(np.linspace(0, 6.2, CSPACE_PARTITION_MAX_VERTICES + 1)),
                           np.sin(np.linspace(0, 6.2, CSPACE_PARTITION_MAX_VERTICES + 1))]) * 5
    big = np.vstack([big, [[0.0, 0.0]]])              # a pie with a notch: non-convex
    with pytest.raises(GeometryError, match="too complex for the convex partition"):
        convex_partition(big)


def test_approach_point_distance_transform_equals_scipys():
    """approach_xy measures the room inside the basin with a numpy Euclidean distance
    transform (scipy stays off the compile path); scipy.ndimage's (an independent
    implementation) gives the same values bit for bit on random masks and a basin-like disc."""
    import numpy as np
    from scipy.ndimage import distance_transform_edt

    from arie_cli.cspace.plan import distance_to_outside

    rng = np.random.default_rng(7)
    masks = [rng.random(tuple(rng.integers(1, 50, size=2))) < p
             for p in (0.2, 0.6, 0.9, 0.99) for _ in range(25)]
    yy, xx = np.mgrid[:121, :121]
    masks.append((yy - 61) ** 2 + (xx - 48) ** 2 < 47 ** 2)
    for m in masks:
        if m.all():
            continue
        assert np.array_equal(distance_to_outside(m), distance_transform_edt(m))
    assert np.isinf(distance_to_outside(np.ones((3, 4), dtype=bool))).all()
