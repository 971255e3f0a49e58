"""Strategy IR: poses against closed forms, lossless JSON round trip, malformed input."""

from __future__ import annotations

import json
import math

import pytest

from arie_cli import ir
from arie_cli.errors import ProgramError
from test_ir_fixtures import hand_strategy


def _matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]


def test_pose_rotation_is_fanuc_fixed_xyz():
    # Rx(90) maps y to z; then Rz(90) maps x to y. R = Rz Ry Rx.
    p = ir.Pose(0, 0, 0, 90.0, 0.0, 90.0)
    rot = p.rotation()
    y = [row[1] for row in rot]          # image of the unit y axis
    assert y == pytest.approx([0.0, 0.0, 1.0], abs=1e-12)
    x = [row[0] for row in rot]
    assert x == pytest.approx([0.0, 1.0, 0.0], abs=1e-12)


@pytest.mark.parametrize("wpr", [(10, 20, 30), (-170, 45, 100), (0, -89, 0), (5.5, 0, -179)])
def test_pose_matrix_round_trip(wpr):
    p = ir.Pose(12.5, -3.0, 7.25, *wpr)
    q = ir.Pose.from_matrix(p.matrix())
    assert q.position_mm == pytest.approx(p.position_mm, abs=1e-12)
    assert (q.w_deg, q.p_deg, q.r_deg) == pytest.approx(wpr, abs=1e-9)


def test_pose_compose_matches_matrix_product():
    a = ir.Pose(100.0, 20.0, 5.0, 0.0, 0.0, 90.0)
    b = ir.Pose(1.0, 2.0, 3.0, 10.0, 0.0, 0.0)
    c = a.compose(b)
    m = _matmul(a.matrix(), b.matrix())
    assert c.position_mm == pytest.approx((100.0 - 2.0, 20.0 + 1.0, 8.0), abs=1e-12)
    for row_c, row_m in zip(c.matrix(), m):
        assert list(row_c) == pytest.approx(row_m, abs=1e-12)
    # tilt about hole x, then hole yawed 90 deg about z: the peg's W stays 10, R becomes 90
    assert (c.w_deg, c.p_deg, c.r_deg) == pytest.approx((10.0, 0.0, 90.0), abs=1e-9)


def test_json_round_trip_is_lossless():
    s = hand_strategy()
    text = s.to_json()
    back = ir.Strategy.from_json(text)
    assert back == s
    assert back.to_json() == text
    d = json.loads(text)
    assert d["format"] == "arie-program" and d["format_version"] == ir.FORMAT_VERSION
    assert d["units"]["length"] == "mm" and d["units"]["force"] == "N"
    assert [st["kind"] for st in d["steps"]] == [
        "approach", "tilt", "slow_down", "soft_float_on", "push", "yaw_align", "rotate_back",
        "depth_check", "soft_float_off", "retract"]


def test_json_is_deterministic():
    assert hand_strategy().to_json() == hand_strategy().to_json()


def test_steps_of_and_types():
    s = hand_strategy()
    assert len(s.steps_of(ir.Push)) == 1
    assert isinstance(s.steps[0], ir.Approach)
    assert set(ir.STEP_TYPES) == {"approach", "tilt", "slow_down", "soft_float_on", "soft_float_off", "push",
                                  "yaw_align", "yaw_probe", "rotate_back", "depth_check", "retract"}


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.update(format="x"), "not an arie program"),
    (lambda d: d.update(format_version=99), "unsupported format_version"),
    (lambda d: d["steps"][0].update(kind="jump"), "unknown step kind"),
    (lambda d: d["steps"][0].update(speed_mm_s="fast"), "expected a number"),
    (lambda d: d["steps"][1].update(axis="q"), "tilt axis must be"),
    (lambda d: d["steps"][1].update(axis="h200"), "tilt axis must be"),
    (lambda d: d.pop("cell"), "malformed"),
])
def test_malformed_programs_raise_program_error(mutate, message):
    d = json.loads(hand_strategy().to_json())
    mutate(d)
    with pytest.raises(ProgramError, match=message):
        ir.Strategy.from_json(json.dumps(d), path="p.json")


def test_not_json():
    with pytest.raises(ProgramError, match="not JSON"):
        ir.Strategy.from_json("{", path="p.json")
    with pytest.raises(ProgramError, match="top level"):
        ir.Strategy.from_json("[]", path="p.json")


def test_frozen():
    s = hand_strategy()
    with pytest.raises(Exception):
        s.name = "X"  # type: ignore[misc]
    assert math.isclose(s.analysis.tilt_deg, 10.0)
