"""URScript back-end: one def + its call, metres and rotation vectors, every target relative to the
cell's hole pose and equal to the TP program's point, force mode set from the cell and ended on
every path, lint-clean, deterministic; checked against an independent reading (scipy's
rotations, the TP program's /POS)."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from arie_cli import ir
from arie_cli.backends.fanuc_tp import emit_tp
from arie_cli.backends.urscript import emit_urscript, rotvec
from arie_cli.errors import ProgramError
from arie_cli.lint.urscript import lint_urscript
from test_backend_tp import parse_tp
from test_ir_fixtures import PLANNED_PAIRS, crankshaft_pair, hand_strategy, production_strategy, small_square_pair

NUM = r"-?\d+(?:\.\d+)?"
POSE = re.compile(rf"global (arie_\w+) = p\[({NUM}), ({NUM}), ({NUM}), ({NUM}), ({NUM}), ({NUM})\]")


def parse_script(text: str) -> dict:
    """An independent structural reading of the script (raises AssertionError when broken)."""
    lines = text.split("\n")
    assert lines[-1] == "" and lines[-2] != ""
    body = [ln for ln in lines[:-1] if not ln.startswith("#")]
    name = re.fullmatch(r"def (\w+)\(\):", body[0]).group(1)
    assert body[-2] == "end" and body[-1] == f"{name}()", "one def, then the call that runs it"
    poses = {m.group(1): tuple(float(v) for v in m.groups()[1:]) for m in POSE.finditer(text)}
    return {"name": name, "poses": poses, "lines": [ln.strip() for ln in body]}


def matrix(x, y, z, rx, ry, rz) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = Rotation.from_rotvec([rx, ry, rz]).as_matrix()
    m[:3, 3] = (x, y, z)
    return m


def fanuc_matrix(x, y, z, w, p, r) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = Rotation.from_euler("xyz", [w, p, r], degrees=True).as_matrix()   # Rz(R) Ry(P) Rx(W)
    m[:3, 3] = (x / 1000.0, y / 1000.0, z / 1000.0)
    return m


@pytest.fixture(scope="module")
def crank() -> ir.Strategy:
    return production_strategy(crankshaft_pair, name="crank")


def test_shape_units_and_force_mode(crank):
    text = emit_urscript(crank, date="2026-01-01")
    s = parse_script(text)
    assert s["name"] == "CRANK"
    assert text.count("\ndef ") == 1 and "  def arie_fail():" in text
    # metres: the approach point is 50 mm above the mouth, the final depth the TP's
    assert s["poses"]["arie_p1"][2] == pytest.approx(crank.cell.approach_height_mm / 1000.0)
    assert max(abs(v) for p in s["poses"].values() for v in p[:3]) < 0.1
    fm = [ln for ln in s["lines"] if ln.startswith("force_mode(")]
    assert fm == ["force_mode(arie_hole, [1, 1, 1, 0, 0, 0], [0.0, 0.0, -20.0, 0.0, 0.0, 0.0], 2, "
                  "[0.01, 0.01, 0.002, 0.05, 0.05, 0.05])"]
    i = s["lines"].index(fm[0])
    assert s["lines"][i - 2] == "zero_ftsensor()", "the sensor is tared just before force mode"
    # every move between force_mode and end_force_mode runs at the push speed
    j = s["lines"].index("end_force_mode()", i)
    speeds = [float(m) for ln in s["lines"][i:j] for m in re.findall(r"v=([\d.]+)\)", ln)]
    assert speeds and set(speeds) == {0.002}
    assert lint_urscript(text) == []


def test_every_target_is_the_tp_point_relative_to_the_hole_pose():
    hole = ir.Pose(412.5, -130.0, 55.0, 3.0, -4.0, 120.0)
    s = production_strategy(crankshaft_pair, ir.Cell(hole_pose=hole), name="crank")
    tp = parse_tp(emit_tp(s))
    ur = parse_script(emit_urscript(s))
    T_hole = matrix(*ur["poses"]["arie_hole"])
    assert np.allclose(T_hole, fanuc_matrix(*hole.position_mm, hole.w_deg, hole.p_deg, hole.r_deg), atol=1e-6)
    assert len(tp["points"]) == len(ur["poses"]) - 1
    for n, user in tp["points"].items():
        got = T_hole @ matrix(*ur["poses"][f"arie_p{n}"])
        want = fanuc_matrix(*user)
        assert np.allclose(got[:3, 3], want[:3, 3], atol=2e-6), n          # 1 um print resolution
        assert np.allclose(got[:3, :3], want[:3, :3], atol=3e-5), n
    # the depth check compares O_p's height in the hole frame with the expected depth
    text = emit_urscript(s)
    assert "arie_dz = pose_trans(pose_inv(arie_hole), get_actual_tcp_pose())[2] + " \
           f"{s.steps_of(ir.DepthCheck)[0].expected.z_mm / -1000.0:g}" in text
    assert lint_urscript(text) == []


def test_force_mode_follows_the_cell_and_is_capped():
    cell = ir.Cell(push_speed_mm_s=5.0, safe_speed_mm_s=40.0, force_cap_n=150.0)
    text = emit_urscript(production_strategy(crankshaft_pair, cell, name="crank"))
    line = next(ln.strip() for ln in text.splitlines() if ln.strip().startswith("force_mode("))
    # push capped at 100 N, x/y speed at the contact cap (10 mm/s), z at the push speed
    assert line == ("force_mode(arie_hole, [1, 1, 1, 0, 0, 0], [0.0, 0.0, -100.0, 0.0, 0.0, 0.0], 2, "
                    "[0.01, 0.01, 0.005, 0.05, 0.05, 0.05])")
    assert lint_urscript(text) == []


@pytest.mark.parametrize("pair_fn", PLANNED_PAIRS)
def test_every_path_ends_force_mode_and_lint_is_clean(pair_fn):
    strat = production_strategy(pair_fn, ir.Cell(contact_di=3), name="crank")
    text = emit_urscript(strat)
    assert lint_urscript(text) == []
    err = text[text.index("  def arie_fail():"):text.index("\n  end\n", text.index("  def arie_fail():"))]
    assert err.splitlines()[1].strip() == "end_force_mode()", "the error routine ends force mode first"
    assert err.rstrip().endswith("halt") and "arie_status = 2" in err
    assert "DI[3]" in text and "note: the FANUC contact input DI[3] is not used" in text
    main = text[text.index("\n  end\n", text.index("def arie_fail")):]
    starts = [m.start() for m in re.finditer(r"(?<!end_)force_mode\(", main)]
    ends = [m.start() for m in re.finditer(r"end_force_mode\(\)", main)]
    # a yaw probe has a force mode of its own per probe, each ended before the next starts
    probes = sum(len(st.above) for st in strat.steps_of(ir.YawProbe))
    assert len(starts) == len(ends) == 1 + probes
    assert all(a < b < c for a, b, c in zip(starts, ends, starts[1:] + [len(main)]))
    assert starts[-1] < main.index("arie_fail()") < ends[-1]


def test_yaw_probe_force_mode_frees_the_turn_about_the_tool_z_and_pushes_down():
    """The probe's force mode is in the probe pose's frame: selection [1, 1, 1, 0, 0, 1], the
    wrench the push along -Z_h written in that frame (R^T (0, 0, -F)); the turn read from the TCP
    pose against the commanded one; every later move carries the mean turn."""
    strat = production_strategy(small_square_pair, ir.Cell(), name="sq")
    text = emit_urscript(strat)
    assert lint_urscript(text) == []
    s = parse_script(text)
    fm = [ln for ln in s["lines"] if ln.startswith("force_mode(pose_trans(arie_hole, arie_p")]
    probe = strat.steps_of(ir.YawProbe)[0]
    assert len(fm) == len(probe.targets) == 2
    for ln, tg in zip(fm, probe.targets):
        sel, wrench = re.search(r"\), (\[[^\]]*\]), (\[[^\]]*\]), 2, ", ln).groups()
        assert sel == "[1, 1, 1, 0, 0, 1]"
        w = np.array(eval(wrench)[:3])
        r = np.array(tg.rotation())
        assert np.allclose(r @ w, [0.0, 0.0, -strat.cell.force_cap_n], atol=1e-5)
    i = next(k for k, ln in enumerate(s["lines"]) if ln.startswith("arie_turn = "))
    moves = [ln for ln in s["lines"][i:] if ln.startswith("movel(")]
    assert moves and all("arie_turn)" in ln for ln in moves[:-1])
    assert not any("arie_turn" in ln for ln in s["lines"][:i] if ln.startswith("movel("))


def test_hand_strategy_with_every_step_type():
    text = emit_urscript(hand_strategy())
    assert lint_urscript(text) == []
    s = parse_script(text)
    # the yaw sweep: the orientation about Z turns by +-1.5 deg at the tilt
    yaw = [Rotation.from_rotvec(p[3:]).as_euler("xyz", degrees=True) for p in s["poses"].values()]
    assert any(abs(a[2] - 1.5) < 1e-3 for a in yaw) and any(abs(a[2] + 1.5) < 1e-3 for a in yaw)


def test_deterministic_and_dated():
    s = production_strategy(crankshaft_pair, name="crank")
    a, b = emit_urscript(s, date="2026-01-01"), emit_urscript(s, date="2026-01-01")
    assert a == b
    c = emit_urscript(s, date="2026-02-03 04:05:06")
    diff = [(x, y) for x, y in zip(a.splitlines(), c.splitlines()) if x != y]
    assert diff == [("# date 26-01-01 00:00:00", "# date 26-02-03 04:05:06")]


def test_a_release_program_cannot_be_called_from_urscript():
    s = production_strategy(crankshaft_pair, name="crank")
    s = dataclasses.replace(s, cell=dataclasses.replace(s.cell, release_program="OPENGRIP"),
                            steps=s.steps + (ir.Retract(s.steps[0].target, 20.0),))
    with pytest.raises(ProgramError, match="release_program 'OPENGRIP' is a FANUC TP program"):
        emit_urscript(s)


@pytest.mark.parametrize("rv", [(0.0, 0.0, 0.0), (0.3, 0.0, 0.0), (0.0, 0.0, -2.5), (0.1, -0.2, 0.3),
                                (np.pi, 0.0, 0.0), (0.0, np.pi / np.sqrt(2), np.pi / np.sqrt(2)),
                                (3.1, 0.2, -0.1)])
def test_rotation_vector_matches_scipy(rv):
    m = Rotation.from_rotvec(rv).as_matrix()
    got = np.array(rotvec(m.tolist()))
    assert np.allclose(Rotation.from_rotvec(got).as_matrix(), m, atol=1e-9)
    assert np.linalg.norm(got) <= np.pi + 1e-9


def test_compile_writes_a_linted_script_in_metres(tmp_path, parts_dir):
    d = parts_dir / "crankshaft"
    if not (d / "peg.step").exists():
        pytest.skip("part library not built")
    r = subprocess.run([sys.executable, "-m", "arie_cli", "compile", str(d / "peg.step"), str(d / "hole.step"),
                        "-o", str(tmp_path), "--targets", "urscript,json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == [str(tmp_path / "CRANKSHA.script"), str(tmp_path / "CRANKSHA.json")]
    text = (tmp_path / "CRANKSHA.script").read_text()
    assert "force_mode(" in text and "end_force_mode()" in text
    r = subprocess.run([sys.executable, "-m", "arie_cli", "lint", str(tmp_path / "CRANKSHA.script")],
                       capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout == "", r.stdout + r.stderr


@pytest.mark.parametrize("kind", ["round", "square"])
def test_a_pair_the_project_has_never_seen(tmp_path, kind):
    """A pair made here (not in the library), as STL: compile --targets urscript,json, lint it."""
    from arie_cli.cad import Box, HolePart, Peg, Prism, Round, chamfer45, pair, regular_polygon, write_stl

    if kind == "round":
        peg = Peg((Prism(Round(15.9), 30.0),))
        hole = HolePart(Box(50, 50, 25), (Prism(Round(16.0), 20.0),), through=False, mouth_chamfer=chamfer45(0.4))
    else:
        peg = Peg((Prism(regular_polygon(4, side_mm=12.0), 30.0),))
        hole = HolePart(Box(50, 50, 25), (Prism(regular_polygon(4, side_mm=12.15), 20.0),), through=False)
    f = write_stl(pair(peg, hole), tmp_path / "newpair.stl")
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "arie_cli", "compile", str(f), "-o", str(out), "--name", "NEWPAIR",
                        "--targets", "urscript,json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = (out / "NEWPAIR.script").read_text()
    assert "force_mode(" in text and "end_force_mode()" in text
    assert lint_urscript(text) == []
    poses = parse_script(text)["poses"]
    assert max(abs(v) for p in poses.values() for v in p[:3]) < 0.2        # metres, not mm
    import json
    assert json.loads((out / "NEWPAIR.json").read_text())["requires"]
