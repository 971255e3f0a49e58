"""FANUC TP back-end: structure, limits, user-frame positions, soft float on every path, lint."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from arie_cli import ir, tolerances as tol
from arie_cli.backends.fanuc_tp import emit_tp
from arie_cli.backends.lower import lower, resolve_date
from arie_cli.naming import sanitize_name, short_text
from arie_cli.errors import ProgramError
from test_ir_fixtures import PLANNED_PAIRS, crankshaft_pair, hand_strategy, production_strategy

MN_LINE = re.compile(r"^ {0,3}(\d{1,4}):(?:([JLCA]) (.*)|  (.*)) ;$")


def _strategy(**cell_kw):
    return production_strategy(crankshaft_pair, ir.Cell(**cell_kw), name="crank")


def parse_tp(text: str) -> dict:
    """An independent structural reading of a .ls program (raises AssertionError when broken)."""
    lines = text.split("\n")
    assert lines[-1] == "", "ends with a newline"
    lines = lines[:-1]
    assert lines[0].startswith("/PROG  ")
    name = lines[0][7:].strip()
    sec = {s: lines.index(s) for s in ("/ATTR", "/MN", "/POS", "/END")}
    assert sec["/ATTR"] < sec["/MN"] < sec["/POS"] < sec["/END"] == len(lines) - 1
    attr = lines[sec["/ATTR"] + 1: sec["/MN"]]
    mn = lines[sec["/MN"] + 1: sec["/POS"]]
    pos = "\n".join(lines[sec["/POS"] + 1: sec["/END"]])
    count = int(next(l for l in attr if l.startswith("LINE_COUNT")).split("=")[1].strip(" ;"))
    bodies = []
    for i, l in enumerate(mn, start=1):
        m = MN_LINE.match(l)
        assert m, f"bad /MN line {l!r}"
        assert int(m.group(1)) == i, f"numbering at {l!r}"
        assert not l.endswith(";;") and not l.endswith("; ;")
        bodies.append((m.group(2) or "", m.group(3) if m.group(2) else m.group(4)))
    points = {}
    for m in re.finditer(r"P\[(\d+)\]\{\n   GP1:\n\tUF : (\d+), UT : (\d+),\t\tCONFIG : '([^']*)',\n"
                         r"\tX = +(-?[\d.]+)  mm,\tY = +(-?[\d.]+)  mm,\tZ = +(-?[\d.]+)  mm,\n"
                         r"\tW = +(-?[\d.]+) deg,\tP = +(-?[\d.]+) deg,\tR = +(-?[\d.]+) deg\n\};", pos):
        points[int(m.group(1))] = tuple(float(v) for v in m.groups()[4:])
    assert pos.count("P[") == len(points), "every /POS entry parsed"
    return {"name": name, "attr": attr, "count": count, "mn": bodies, "points": points}


def test_structure_numbering_line_count_and_positions():
    text = emit_tp(_strategy())
    p = parse_tp(text)
    assert p["name"] == "CRANK"
    assert p["count"] == len(p["mn"])
    used = {int(n) for _, b in p["mn"] for n in re.findall(r"(?<!P)P\[(\d+)\]", b)}
    assert used == set(p["points"]), "every P[] used is defined and none is unused"
    assert sorted(p["points"]) == list(range(1, len(p["points"]) + 1))
    assert re.fullmatch(r"[A-Z_][A-Z0-9_]{0,7}", p["name"])
    assert 'COMMENT\t\t= "' in "\n".join(p["attr"])


def _between_softfloat(bodies):
    texts = [b for _, b in bodies]
    first = next(i for i, b in enumerate(texts) if b.startswith("SOFTFLOAT["))
    last = max(i for i, b in enumerate(texts) if b == "SOFTFLOAT END")
    return first, last


@pytest.mark.parametrize("pair_fn", PLANNED_PAIRS)
def test_contact_phase_speeds_and_soft_float_order(pair_fn):
    s = production_strategy(pair_fn, ir.Cell(safe_speed_mm_s=50.0, push_speed_mm_s=25.0), name="x")
    p = parse_tp(emit_tp(s))
    first, last = _between_softfloat(p["mn"])
    for motion, body in p["mn"][first:last + 1]:
        if motion == "L":
            v = int(re.search(r" (\d+)mm/sec", body).group(1))
            assert v <= tol.MAX_CONTACT_SPEED_MM_S, body
    texts = [b for _, b in p["mn"]]
    # soft float on, then follow-up before each SOFTFLOAT END, on the main path and the error path
    # (a yaw probe ends its own soft float once per probe, before the stage's)
    probes = sum(len(st.above) for st in s.steps_of(ir.YawProbe))
    ends = [i for i, b in enumerate(texts) if b == "SOFTFLOAT END"]
    assert len(ends) == 2 + probes
    for i in ends:
        follow = max(j for j in range(i) if texts[j] == "FOLLOW UP")
        assert not any(m for m, _ in p["mn"][follow:i]), "no motion between FOLLOW UP and SOFTFLOAT END"
    err = next(i for i, b in enumerate(texts) if b.startswith("LBL["))
    assert ends[-2] < texts.index("END") < err < ends[-1]
    assert texts[-1] == "ABORT" and any(b.startswith("MESSAGE[") for b in texts[err:])
    # every jump goes to a defined label
    labels = {int(m) for b in texts for m in re.findall(r"^LBL\[(\d+)", b)}
    jumps = {int(m) for b in texts for m in re.findall(r"(?:JMP |Skip,)LBL\[(\d+)\]", b)}
    assert jumps <= labels


def test_limits_on_names_remarks_messages():
    s = _strategy()
    p = parse_tp(emit_tp(s))
    for _, b in p["mn"]:
        if b.startswith("!"):
            assert len(b) - 1 <= tol.TP_REMARK_MAX_CHARS
        if b.startswith("MESSAGE["):
            assert len(b) - len("MESSAGE[]") <= tol.TP_MESSAGE_MAX_CHARS
        m = re.match(r"LBL\[\d+:(.*)\]$", b)
        if m:
            assert len(m.group(1)) <= tol.TP_LABEL_COMMENT_MAX_CHARS
        # never a negative literal (the controller's arithmetic takes the sign in the operator)
        assert not re.search(r"[=+\-*/<>]\s*-\d", b), b
        assert ";" not in b


@pytest.mark.parametrize("raw, want", [("crank", "CRANK"), ("input-shaft 2", "INPUT_SH"), ("9lives", "P9LIVES"),
                                       ("", "ARIE"), ("__", "ARIE"), ("a.b/c", "A_B_C"), ("ÄÖ", "ARIE")])
def test_sanitize_name(raw, want):
    assert sanitize_name(raw) == want


def test_short_text_strips_unsafe_characters():
    assert short_text('a;b"c[d]  e', 30) == "a b c d e"
    assert len(short_text("x" * 100, 29)) == 29


def test_positions_are_composed_with_the_hole_pose():
    hole = ir.Pose(512.0, -140.0, 80.0, 0.0, 0.0, 90.0)
    s = _strategy(hole_pose=hole, user_frame=3, tool_frame=2)
    p = parse_tp(emit_tp(s))
    prog = lower(s)
    h = np.array(hole.matrix())
    for pt in prog.points:
        got = p["points"][pt.index]
        assert got[:3] == pytest.approx(pt.pose.position_mm, abs=6e-4)
    # independent: the approach point = hole pose @ IR approach pose, with numpy
    ap = s.steps[0].target
    want = h @ np.array(ap.matrix())
    assert p["points"][1][:3] == pytest.approx(tuple(want[:3, 3]), abs=6e-4)
    assert p["points"][1][5] == pytest.approx(90.0, abs=1e-3)
    text = emit_tp(s)
    assert "UFRAME_NUM=3 ;" in text and "UTOOL_NUM=2 ;" in text and "UF : 3, UT : 2," in text


def _eval_depth_check(bodies, lpos):
    """Run the R[]/PR[] arithmetic of a depth check on a given LPOS (x, y, z); returns the
    deviation register value and whether the IF jumps."""
    R: dict[int, float] = {}
    PR = {}
    jumped = None
    for _, b in bodies:
        m = re.fullmatch(r"PR\[(\d+)\]=LPOS", b)
        if m:
            PR[int(m.group(1))] = list(lpos)
            continue
        m = re.fullmatch(r"R\[(\d+)\]=PR\[(\d+),(\d)\]([+-])([\d.]+)", b)
        if m:
            v = PR[int(m.group(2))][int(m.group(3)) - 1]
            R[int(m.group(1))] = v + float(m.group(5)) if m.group(4) == "+" else v - float(m.group(5))
            continue
        m = re.fullmatch(r"R\[(\d+)\]=R\[(\d+)\]\*([\d.]+)", b)
        if m:
            R[int(m.group(1))] = R[int(m.group(2))] * float(m.group(3))
            continue
        m = re.fullmatch(r"R\[(\d+)\]=R\[(\d+)\]([+-])R\[(\d+)\]", b)
        if m:
            a, c = R[int(m.group(2))], R[int(m.group(4))]
            R[int(m.group(1))] = a + c if m.group(3) == "+" else a - c
            continue
        m = re.fullmatch(r"R\[(\d+)\]=\(ABS\[R\[(\d+)\]\]\)", b)
        if m:
            R[int(m.group(1))] = abs(R[int(m.group(2))])
            continue
        m = re.fullmatch(r"IF R\[(\d+)\]>([\d.]+),JMP LBL\[\d+\]", b)
        if m:
            jumped = R[int(m.group(1))] > float(m.group(2))
            return R[int(m.group(1))], jumped
    raise AssertionError("no depth check found")


@pytest.mark.parametrize("hole", [ir.Pose(300.0, 20.0, 100.0, 0.0, 0.0, 30.0),
                                  ir.Pose(300.0, 20.0, 100.0, 20.0, -15.0, 70.0)])
def test_depth_check_arithmetic_measures_along_the_hole_axis(hole):
    s = _strategy(hole_pose=hole)
    p = parse_tp(emit_tp(s))
    chk = s.steps_of(ir.DepthCheck)[0]
    e = np.array(hole.compose(chk.expected).position_mm)
    n = np.array(hole.rotation())[:, 2]
    start = next(i for i, (_, b) in enumerate(p["mn"]) if b.startswith("PR[") and b.endswith("=LPOS"))
    body = p["mn"][start:]
    for offset, jumps in ((0.3, False), (-0.3, False), (0.7, True), (-0.7, True)):
        side = np.cross(n, [1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.cross(n, [0.0, 1.0, 0.0])
        lpos = e + offset * n + 2.0 * side / np.linalg.norm(side)      # sideways error is ignored
        dev, jumped = _eval_depth_check(body, lpos)
        assert dev == pytest.approx(abs(offset), abs=2e-3)
        assert bool(jumped) is jumps


def test_guarded_push_with_contact_signal():
    p = parse_tp(emit_tp(_strategy(contact_di=7)))
    texts = [b for _, b in p["mn"]]
    i = texts.index("SKIP CONDITION DI[7]=ON")
    assert re.fullmatch(r"P\[\d+\] 2mm/sec FINE Skip,LBL\[90\]", texts[i + 1])


def test_release_program_is_called_before_retract():
    p = parse_tp(emit_tp(_strategy(release_program="GRIP_OPN")))
    texts = [b for _, b in p["mn"]]
    i = texts.index("CALL GRIP_OPN")
    assert texts.index("SOFTFLOAT END") < i < texts.index("END")


def test_registers_labels_stay_in_the_cell_ranges():
    s = _strategy(register_first=10, register_last=12, pr_first=5, pr_last=5, label_first=500, label_last=501)
    text = emit_tp(s)
    regs = {int(x) for x in re.findall(r"(?<![PS])R\[(\d+)\]", text)}
    assert regs <= {10, 11, 12}
    assert {int(x) for x in re.findall(r"PR\[(\d+)", text)} == {5}
    assert {int(x) for x in re.findall(r"LBL\[(\d+)", text)} <= {500, 501}
    with pytest.raises(ProgramError, match="register range too small"):
        lower(_strategy(register_first=10, register_last=11))
    with pytest.raises(ProgramError, match="position register range"):
        lower(_strategy(pr_first=100, pr_last=101))


def test_dates_are_never_the_clock(monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    assert resolve_date(None) == ("70-01-01", "00:00:00")
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    assert resolve_date(None) == ("23-11-14", "22:13:20")
    assert resolve_date("2026-03-04 05:06:07") == ("26-03-04", "05:06:07")
    assert resolve_date("2026-03-04") == ("26-03-04", "00:00:00")
    with pytest.raises(ProgramError):
        resolve_date("yesterday")
    strategy = _strategy()      # planned before the bad value is set (numpy's f2py reads it at import)
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "soon")
    with pytest.raises(ProgramError):
        resolve_date(None)
    text = emit_tp(strategy, date="2026-03-04 05:06:07")
    assert "CREATE\t\t= DATE 26-03-04  TIME 05:06:07;" in text


def test_deterministic():
    assert emit_tp(_strategy()) == emit_tp(_strategy())


def test_hand_built_strategy_renders():
    p = parse_tp(emit_tp(hand_strategy()))
    assert p["count"] == len(p["mn"]) and p["name"] == "CRANK"


def _linter():
    try:
        from arie_cli.lint import has_errors, lint_tp
    except ImportError:
        pytest.skip("arie_cli.lint is not available")
    return lint_tp, has_errors


@pytest.mark.parametrize("cell_kw", [{}, {"contact_di": 4, "release_program": "OPEN_G"},
                                     {"hole_pose": ir.Pose(300.0, 20.0, 100.0, 20.0, -15.0, 70.0)}])
@pytest.mark.parametrize("pair_fn", PLANNED_PAIRS)
def test_emitted_programs_pass_lint(pair_fn, cell_kw):
    lint_tp, has_errors = _linter()
    s = production_strategy(pair_fn, ir.Cell(**cell_kw), name="x")
    diags = lint_tp(emit_tp(s), path="X.ls")
    assert not has_errors(diags), [str(d) for d in diags]


def test_yaw_probe_in_tp_reads_the_turn_from_j6_and_every_later_motion_keeps_it():
    """The probe: per corner, PR[ref]=JPOS at the commanded orientation, SOFTFLOAT[yaw
    condition], the push, WAIT, FOLLOW UP, PR=JPOS, the J6 change (times tool_z_along_j6 = -1:
    ref minus now) plus the probe's bias, SOFTFLOAT END; then the mean into PR[n,6] and
    Tool_Offset,PR[n] on every motion after it, none before. KAREL (passive compliance) says it
    cannot read the turn and waits as long."""
    from arie_cli.backends.karel import emit_karel
    from test_ir_fixtures import small_square_pair

    s = production_strategy(small_square_pair, ir.Cell(), name="sq")
    probe = s.steps_of(ir.YawProbe)[0]
    texts = [b for _, b in parse_tp(emit_tp(s))["mn"]]
    motions = [(i, b) for i, (m, b) in enumerate(parse_tp(emit_tp(s))["mn"]) if m == "L"]
    assert texts.count("SOFTFLOAT[2]") == 2 and texts.count("SOFTFLOAT[1]") == 1
    assert texts.index("SOFTFLOAT[2]") < texts.index("SOFTFLOAT[1]")
    assert texts.count("WAIT 4.00(sec)") == 2 and tol.YAW_PROBE_DWELL_S == 4.0
    keep = next(i for i, b in enumerate(texts) if re.fullmatch(r"PR\[\d+,6\]=R\[\d+\]", b))
    pr = int(re.match(r"PR\[(\d+),6\]", texts[keep]).group(1))
    before = [b for i, b in motions if i < keep]
    after = [b for i, b in motions if i > keep]
    err = next(i for i, b in enumerate(texts) if b.startswith("LBL["))
    assert before and not any("Tool_Offset" in b for b in before)
    assert all(b.endswith(f"Tool_Offset,PR[{pr}]") for i, b in motions if keep < i < err)
    assert after
    reads = [i for i, b in enumerate(texts) if re.fullmatch(r"R\[\d+\]=PR\[\d+,6\]-PR\[\d+,6\]", b)]
    assert len(reads) == 2
    for i, b in zip(reads, probe.bias_deg):
        ref, now = re.findall(r"PR\[(\d+),6\]", texts[i])
        assert f"PR[{ref}]=JPOS" in texts[:i] and texts[i - 1] == f"PR[{now}]=JPOS"   # ref - now: J6 opposite
        assert texts[i - 2] == "FOLLOW UP"
    kl = emit_karel(s)
    assert kl.count("DELAY 4000") == 2 and "no turn to read" in kl
    with pytest.raises(ProgramError, match="softfloat_yaw_condition"):
        emit_tp(production_strategy(small_square_pair, ir.Cell(softfloat_condition=2), name="sq"))
    lint_tp, has_errors = _linter()
    for cell in (ir.Cell(), ir.Cell(hole_pose=ir.Pose(300.0, 20.0, 100.0, 20.0, -15.0, 70.0), tool_z_along_j6=1)):
        assert not has_errors(lint_tp(emit_tp(production_strategy(small_square_pair, cell, name="x")), path="X.ls"))
