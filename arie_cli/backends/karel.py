"""FANUC KAREL (.kl) back-end: the same lowered program as KAREL statements.

Decision (see README): the KAREL program is the *same strategy* as the TP program -- same points
(user frame), same speeds, the same guarded push (a CONDITION on the contact DI cancels the
move; no contact before the travel limit runs the error routine), the same depth check
(CURPOS against the expected pose along Z_h) and the same error branch (back off along +Z_h,
to the approach point, status register 2, message, ABORT). KAREL has no soft-float statement:
soft float is a TP instruction (a paid option selected by condition number), so the KAREL
program marks where soft float is switched and is meant for cells whose compliance is passive
(a compliant wrist) or for dry runs above the part; on a controller with the soft-float option
load the TP program. Both write the status register: 0 running, 1 inserted, 2 failed.
"""

from __future__ import annotations

from dataclasses import dataclass

from arie_cli import ir, tolerances as tol
from arie_cli.backends import lower as lw
from arie_cli.backends.render import fixed, render
from arie_cli.errors import ProgramError


@dataclass(frozen=True)
class KLine:
    indent: int
    text: str


def _statements(prog: lw.LoweredProgram) -> tuple[list[KLine], bool]:
    """Main-body statements and whether the contact flag is needed."""
    out: list[KLine] = []
    add = lambda text, indent=1: out.append(KLine(indent, text))  # noqa: E731
    speed: int | None = None
    in_error = False
    uses_contact = False
    for op in prog.ops:
        if isinstance(op, lw.Label):       # the error block becomes the fail_out routine
            in_error = True
            continue
        if in_error:
            continue
        if isinstance(op, lw.Remark):
            add(f"-- {op.text}")
        elif isinstance(op, lw.Frames):
            if op.uframe > 0:
                add(f"$GROUP[{prog.group}].$UFRAME = $MNUFRAME[{prog.group}, {op.uframe}]")
            else:
                add("-- user frame 0: world")
            add(f"$GROUP[{prog.group}].$UTOOL = $MNUTOOL[{prog.group}, {op.utool}]")
            add(f"$GROUP[{prog.group}].$MOTYPE = LINEAR")
            add(f"$GROUP[{prog.group}].$TERMTYPE = FINE")
            add("init_pts")
        elif isinstance(op, lw.SetReg):
            add(f"SET_INT_REG({op.reg}, {op.value}, stat)")
        elif isinstance(op, lw.SkipCondition):
            uses_contact = True
            add("contact = FALSE")
            add("CONDITION[1]:")
            add(f"WHEN DIN[{op.di}] DO", 2)
            add("contact = TRUE", 3)
            add("CANCEL", 3)
            add("ENDCONDITION")
            add("ENABLE CONDITION[1]")
        elif isinstance(op, lw.Move):
            if op.speed_mm_s != speed:
                add(f"$GROUP[{prog.group}].$SPEED = {op.speed_mm_s:.1f}")
                speed = op.speed_mm_s
            add(f"MOVE TO pts[{op.point}]")
            if op.skip_label is not None:
                add("DISABLE CONDITION[1]")
                add("IF NOT contact THEN")
                add("fail_out", 2)
                add("ENDIF")
        elif isinstance(op, lw.SoftFloat):
            add(f"-- TP: SOFTFLOAT[{op.condition}] (KAREL: compliance must be passive)")
        elif isinstance(op, lw.YawFloat):
            add(f"-- TP: SOFTFLOAT[{op.condition}], the turn about the tool Z free (KAREL: passive)")
        elif isinstance(op, lw.Wait):
            add(f"DELAY {int(round(op.seconds * 1000))}")
        elif isinstance(op, lw.JointRef):
            pass
        elif isinstance(op, lw.ReadTurn):
            add("-- TP reads the turn the soft float let the robot make; a passive compliance turns")
            add("-- the peg, not the robot, so this program has no turn to read")
        elif isinstance(op, lw.KeepTurn):
            add(f"-- TP keeps the {'largest' if op.rule == 'largest' else 'mean'} turn as a tool offset; here the "
                "nominal yaw is kept")
        elif isinstance(op, lw.FollowUp):
            add("-- TP: FOLLOW UP")
        elif isinstance(op, lw.SoftFloatEnd):
            add("-- TP: SOFTFLOAT END")
        elif isinstance(op, lw.DepthCheck):
            add("cur = CURPOS(0, 0)")
            add(f"dev = ABS({_dot(op.normal, op.expected_mm)})")
            add(f"IF dev > {fixed(op.tolerance_mm)} THEN")
            add("fail_out", 2)
            add("ENDIF")
        elif isinstance(op, lw.Call):
            add(f"CALL_PROG('{op.program}', stat)")
        elif isinstance(op, (lw.End, lw.Abort, lw.Message, lw.BackOff)):
            pass
        else:  # pragma: no cover
            raise ProgramError(f"KAREL back-end cannot express {type(op).__name__}")
    return out, uses_contact


def _dot(normal: ir.Vec3, expected: ir.Vec3) -> str:
    terms = []
    for comp, n, e in zip(("x", "y", "z"), normal, expected):
        if abs(n) <= 1e-9:
            continue
        diff = f"(cur.{comp} - {fixed(e)})" if e >= 0 else f"(cur.{comp} + {fixed(-e)})"
        terms.append(diff if abs(n - 1.0) <= 1e-9 else f"{fixed(n, 6)} * {diff}")
    return " + ".join(terms) if terms else "0.0"


def _error_routine(prog: lw.LoweredProgram) -> list[KLine]:
    out: list[KLine] = []
    add = lambda text, indent=1: out.append(KLine(indent, text))  # noqa: E731
    started = False
    for op in prog.ops:
        if isinstance(op, lw.Label):
            started = True
            continue
        if not started:
            continue
        if isinstance(op, lw.Remark):
            add(f"-- {op.text}")
        elif isinstance(op, lw.FollowUp):
            add("-- TP: FOLLOW UP")
        elif isinstance(op, lw.SoftFloatEnd):
            add("-- TP: SOFTFLOAT END")
        elif isinstance(op, lw.BackOff):
            add("cur = CURPOS(0, 0)")
            for comp, c in zip(("x", "y", "z"), op.offset_mm):
                if abs(c) > 1e-9:
                    add(f"cur.{comp} = cur.{comp} + {fixed(c)}" if c > 0 else f"cur.{comp} = cur.{comp} - {fixed(-c)}")
            add(f"$GROUP[{prog.group}].$SPEED = {op.speed_mm_s:.1f}")
            add("MOVE TO cur")
        elif isinstance(op, lw.Move):
            add(f"$GROUP[{prog.group}].$SPEED = {op.speed_mm_s:.1f}")
            add(f"MOVE TO pts[{op.point}]")
        elif isinstance(op, lw.SetReg):
            add(f"SET_INT_REG({op.reg}, {op.value}, stat)")
        elif isinstance(op, lw.Message):
            add(f"WRITE TPERROR('{op.text}', CR)")
        elif isinstance(op, lw.Abort):
            add("ABORT")
        else:  # pragma: no cover
            raise ProgramError(f"KAREL back-end cannot express {type(op).__name__} in the error routine")
    return out


def emit_karel(strategy: ir.Strategy, date: str | None = None) -> str:
    """The KAREL program (.kl text) for ``strategy``; PROGRAM and END carry the same name."""
    prog = lw.lower(strategy, date)
    name = prog.name
    if len(name) > tol.KAREL_NAME_MAX_CHARS:  # pragma: no cover - sanitize_name keeps <= 8
        raise ProgramError(f"KAREL program name {name!r} longer than {tol.KAREL_NAME_MAX_CHARS}")
    body, uses_contact = _statements(prog)
    return render("karel/program.kl.j2", prog=prog, body=body, fail=_error_routine(prog),
                  uses_contact=uses_contact, fixed=fixed)
