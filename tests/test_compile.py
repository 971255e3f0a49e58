"""`arie compile` end to end on the part library's STEP/STL files: files, determinism,
refusal to overwrite, no partial output on errors, options, independent structural checks."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest

from arie_cli.cli import main
from entry_point import arie_exe
from test_backend_tp import parse_tp

ROOT = Path(__file__).resolve().parent.parent


def run(args, capsys=None):
    """Run ``arie`` in-process; returns (exit code, stdout, stderr)."""
    try:
        main(list(map(str, args)))
        code = 0
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else 1
    out, err = capsys.readouterr() if capsys else ("", "")
    return code, out, err


@pytest.fixture(scope="module")
def crank(parts_dir):
    d = parts_dir / "crankshaft"
    if not (d / "peg.step").exists():
        pytest.skip("part library not built (python parts/build.py)")
    return d


def test_compile_two_step_files_writes_three_valid_programs(tmp_path, crank, capsys):
    code, out, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", tmp_path], capsys)
    assert code == 0, err
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == ["CRANKSHA.json", "CRANKSHA.kl", "CRANKSHA.ls"]
    assert out.split() == [str(tmp_path / n) for n in ("CRANKSHA.ls", "CRANKSHA.kl", "CRANKSHA.json")]
    tp = parse_tp((tmp_path / "CRANKSHA.ls").read_text())
    assert tp["name"] == "CRANKSHA" and tp["count"] == len(tp["mn"])
    texts = [b for _, b in tp["mn"]]
    assert any(b.startswith("SOFTFLOAT[") for b in texts) and "SOFTFLOAT END" in texts
    kl = (tmp_path / "CRANKSHA.kl").read_text().splitlines()
    assert kl[0] == "PROGRAM CRANKSHA" and kl[-1] == "END CRANKSHA"
    doc = json.loads((tmp_path / "CRANKSHA.json").read_text())
    code, schema, _ = run(["schema"], capsys)
    jsonschema.validate(doc, json.loads(schema))
    assert doc["pair"]["clearance_mm"] == pytest.approx(0.05, abs=1e-3)


def test_same_inputs_give_byte_identical_programs_and_no_overwrite(tmp_path, crank, capsys):
    a, b = tmp_path / "a", tmp_path / "b"
    for d in (a, b):
        code, _, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", d, "--name", "crank"], capsys)
        assert code == 0, err
    for n in ("CRANK.ls", "CRANK.kl", "CRANK.json"):
        assert (a / n).read_bytes() == (b / n).read_bytes()
    before = {n: (a / n).read_bytes() for n in os.listdir(a)}
    code, _, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", a, "--name", "crank",
                        "--tilt", "14"], capsys)
    assert code != 0 and "exists; use --force" in err and "Traceback" not in err
    assert {n: (a / n).read_bytes() for n in os.listdir(a)} == before
    code, _, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", a, "--name", "crank",
                        "--tilt", "14", "--force"], capsys)
    assert code == 0, err
    assert (a / "CRANK.json").read_bytes() != before["CRANK.json"]
    assert json.loads((a / "CRANK.json").read_text())["analysis"]["tilt_deg"] == 14.0


def test_one_two_body_stl_file(tmp_path, crank, capsys):
    code, _, err = run(["compile", crank / "pair.stl", "-o", tmp_path, "--targets", "tp", "--name", "pair1"], capsys)
    assert code == 0, err
    assert sorted(os.listdir(tmp_path)) == ["PAIR1.ls"]


def test_targets_cell_and_date(tmp_path, crank, capsys):
    cell = tmp_path / "cell.toml"
    cell.write_text('user_frame = 4\ntool_frame = 3\ncontact_di = 12\n[hole_pose]\nx_mm = 650.0\nz_mm = 120.5\n')
    out = tmp_path / "out"
    code, _, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", out, "--targets", "json,tp",
                        "--cell", cell, "--date", "2026-05-06 07:08:09"], capsys)
    assert code == 0, err
    assert sorted(os.listdir(out)) == ["CRANKSHA.json", "CRANKSHA.ls"]
    text = (out / "CRANKSHA.ls").read_text()
    assert "UFRAME_NUM=4 ;" in text and "SKIP CONDITION DI[12]=ON ;" in text
    assert "CREATE\t\t= DATE 26-05-06  TIME 07:08:09;" in text
    zs = [float(z) for z in re.findall(r"Z = +(-?[\d.]+)  mm", text)]
    assert min(zs) > 100.0        # every point sits around the hole at z = 120.5 in the user frame


@pytest.mark.parametrize("extra, message", [
    (["--targets", "tp,pdf"], "unknown target 'pdf'"),
    (["--date", "someday"], "bad date"),
    (["--name", "ABCDEFGHIJKLMNOPQRST"], "--name 'ABCDEFGHIJKLMNOPQRST' has 20 characters; a program name has at most 8"),
    (["--name", "my-prog"], "may hold only letters, digits and '_'"),
])
def test_bad_options_fail_cleanly(tmp_path, crank, capsys, extra, message):
    code, _, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", tmp_path / "o", *extra], capsys)
    assert code != 0
    assert message in err and err.startswith("arie: error:") and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("extra, message", [
    (["--tilt", "60"], "Invalid value for '--tilt': 60 is outside (0, 45] deg"),
    (["--tilt", "0"], "Invalid value for '--tilt': 0 is outside (0, 45] deg"),
    (["--tilt", "nan"], "Invalid value for '--tilt': nan is not a finite number"),
    (["--friction", "-1"], "Invalid value for '--friction': -1 is outside [0, 2)"),
    (["--uncertainty-mm", "7"], "Invalid value for '--uncertainty-mm': 7 is outside [0, 5] mm"),
    (["--uncertainty-deg", "x"], "Invalid value for '--uncertainty-deg': 'x' is not a number"),
    (["--tilt-axis", "z"], "Invalid value for '--tilt-axis': 'z' is not one of x, y"),
    (["--units", "furlong"], "Invalid value for '--units': 'furlong' is not one of"),
])
def test_option_out_of_its_range_is_a_usage_error(tmp_path, crank, capsys, extra, message):
    """The ranges of arie_cli.options.RANGES, checked while the command line is parsed: click's
    usage message, exit 2, nothing read or written."""
    code, _, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", tmp_path / "o", *extra], capsys)
    assert code == 2
    assert "Usage: arie compile" in err and message in err and "internal error" not in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("content, message", [
    ("user_frame = 11\n", "user_frame = 11 is outside"),
    ("speed = 3\n", "unknown cell key 'speed'"),
    ("push_speed_mm_s = 'fast'\n", "must be a number"),
    ("[hole_pose]\nq_deg = 1\n", "unknown hole_pose key"),
    ("register_first = 10\nregister_last = 11\n", "at least 3 registers"),
    ("release_program = 'open gripper'\n", "not a TP program name"),
    ("user_frame = \n", "not valid TOML"),
    ("tool_z_along_j6 = 0\n", "tool_z_along_j6 must be -1 or +1"),
    ("softfloat_yaw_condition = 11\n", "softfloat_yaw_condition = 11 is outside"),
])
def test_bad_cell_files(tmp_path, crank, capsys, content, message):
    cell = tmp_path / "cell.toml"
    cell.write_text(content)
    code, _, err = run(["compile", crank / "peg.step", crank / "hole.step", "-o", tmp_path / "o", "--cell", cell],
                       capsys)
    assert code != 0 and message in err and str(cell) in err
    assert not (tmp_path / "o").exists()


def test_missing_input_and_infeasible_pair_leave_no_files(tmp_path, parts_dir, capsys):
    code, _, err = run(["compile", tmp_path / "nope.step", "-o", tmp_path / "o"], capsys)
    assert code != 0 and "nope.step" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()
    cross = parts_dir / "cross"
    if not (cross / "peg.step").exists():
        pytest.skip("part library not built")
    code, out, err = run(["compile", cross / "peg.step", cross / "hole.step", "-o", tmp_path / "c"], capsys)
    if code != 0:
        # a non-convex pair without an ARIE subspace: one line saying which region failed and why
        assert err.startswith("arie: error:") and len(err.strip().splitlines()) == 1
        assert "no strategy" in err and "non-convex" in err
        assert not (tmp_path / "c").exists()
    else:
        doc = json.loads((tmp_path / "c" / "CROSS.json").read_text())
        assert doc["analysis"]["case"] == "nonconvex_subspace" and not doc["analysis"]["convex"]


def test_help_lists_compile_and_schema_and_process_runs(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-m", "arie_cli", "schema"], capture_output=True, text=True, env=env,
                       timeout=60)
    assert r.returncode == 0 and json.loads(r.stdout)["title"] == "arie program"
    r = subprocess.run([sys.executable, "-m", "arie_cli", "compile", "--help"], capture_output=True, text=True,
                       env=env, timeout=60)
    assert r.returncode == 0 and "--targets" in r.stdout and "--cell" in r.stdout


@pytest.mark.parametrize("files", [("pair.step",), ("peg.stl", "hole.stl")])
def test_other_input_forms(tmp_path, parts_dir, capsys, files):
    d = parts_dir / "crankshaft"
    if not all((d / f).exists() for f in files):
        pytest.skip("part library not built")
    code, _, err = run(["compile", *(d / f for f in files), "-o", tmp_path, "--name", "sq"], capsys)
    assert code == 0, err
    assert sorted(os.listdir(tmp_path)) == ["SQ.json", "SQ.kl", "SQ.ls"]
    doc = json.loads((tmp_path / "SQ.json").read_text())
    assert doc["analysis"]["case"] == "round"
    assert doc["pair"]["clearance_mm"] == pytest.approx(0.05, abs=2e-3)


@pytest.mark.parametrize("opts", [[], ["--uncertainty-deg", "2", "--uncertainty-mm", "1", "--tilt-axis", "y"],
                                  ["--friction", "0.05", "--uncertainty-deg", "0.5"]])
def test_compile_designs_for_the_options_analyze_reports(tmp_path, crank, opts):
    """One option set, one planner: the installed `arie compile` takes the options of `arie
    analyze` and its JSON program carries the tilt analyze reports for them, and the options."""
    exe = arie_exe()
    a = subprocess.run([exe, "analyze", str(crank / "peg.step"), str(crank / "hole.step"), "--json", *opts],
                       capture_output=True, text=True, timeout=300)
    assert a.returncode == 0, a.stderr
    c = subprocess.run([exe, "compile", str(crank / "peg.step"), str(crank / "hole.step"), "-o", str(tmp_path),
                        "--targets", "json", "--name", "T", *opts], capture_output=True, text=True, timeout=300)
    assert c.returncode == 0, c.stderr
    analysis = json.loads(a.stdout)
    program = json.loads((tmp_path / "T.json").read_text())
    assert program["analysis"]["tilt_deg"] == pytest.approx(analysis["tilt_deg"], abs=1e-6)
    given = dict(zip(opts[::2], opts[1::2]))
    o = program["options"]
    assert o["tilt_axis"] == given.get("--tilt-axis", "x") == program["analysis"]["tilt_axis"]
    assert o["uncertainty_deg"] == float(given.get("--uncertainty-deg", 1.5))
    assert o["uncertainty_mm"] == float(given.get("--uncertainty-mm", 0.5))
    assert o["friction"] == float(given.get("--friction", 0.1)) == program["analysis"]["friction"]
