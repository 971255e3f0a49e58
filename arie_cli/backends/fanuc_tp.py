"""FANUC TP (.ls) back-end: spells a lowered program as /MN lines and /POS entries.

Every instruction form used here is one that a real controller accepted (see
``shared/reference/fanuc.md``): ``L P[n] 2mm/sec FINE``, ``SKIP CONDITION DI[n]=ON`` with
``Skip,LBL[n]``, ``SOFTFLOAT[n]`` / ``FOLLOW UP`` / ``SOFTFLOAT END``, ``PR[n]=LPOS``,
``PR[n,i]=PR[n,i]+c`` (two operands), ``R[n]=(ABS[R[n]])``, ``IF R[n]>c,JMP LBL[m]``,
``MESSAGE[..]``, ``ABORT``; for the yaw probe ``WAIT t(sec)``, block ``IF (..) THEN`` and the
motion option ``Tool_Offset,PR[n]`` (the kept turn about the tool's Z). Negative literals are never
written (the sign goes into the operator). ``PR[n]=JPOS`` (the yaw probe's J6 reading) and the
register arithmetic of the probe are believed, not quoted: see tests/test_backend_tp_forms.py.
"""

from __future__ import annotations

from dataclasses import dataclass

from arie_cli import ir, tolerances as tol
from arie_cli.backends import lower as lw
from arie_cli.backends.render import fixed, render
from arie_cli.errors import ProgramError


@dataclass(frozen=True)
class TPLine:
    motion: str        # "L" for a motion line, "" otherwise
    body: str          # the text after "L " / "  " and before " ;"


def _signed(op_reg: str, value: float, decimals: int = 3) -> str:
    """``X+c`` / ``X-c`` with a non-negative literal."""
    return f"{op_reg}-{fixed(-value, decimals)}" if value < 0 else f"{op_reg}+{fixed(value, decimals)}"


def _lines(prog: lw.LoweredProgram) -> list[TPLine]:
    out: list[TPLine] = []
    add = lambda body, motion="": out.append(TPLine(motion, body))  # noqa: E731
    for op in prog.ops:
        if isinstance(op, lw.Remark):
            add(f"!{op.text}")
        elif isinstance(op, lw.Frames):
            add(f"UFRAME_NUM={op.uframe}")
            add(f"UTOOL_NUM={op.utool}")
        elif isinstance(op, lw.SetReg):
            add(f"R[{op.reg}]={op.value}")
        elif isinstance(op, lw.Move):
            skip = f" Skip,LBL[{op.skip_label}]" if op.skip_label is not None else ""
            off = f" Tool_Offset,PR[{op.tool_offset}]" if op.tool_offset is not None else ""
            add(f"P[{op.point}] {op.speed_mm_s}mm/sec FINE{skip}{off}", "L")
        elif isinstance(op, lw.Wait):
            add(f"WAIT {fixed(op.seconds, 2)}(sec)")
        elif isinstance(op, lw.YawFloat):
            add(f"SOFTFLOAT[{op.condition}]")
        elif isinstance(op, lw.JointRef):
            add(f"PR[{op.pr}]=JPOS")
        elif isinstance(op, lw.ReadTurn):
            r = f"R[{op.reg}]"
            add(f"PR[{op.pr}]=JPOS")
            first, second = (op.pr, op.ref) if op.j6_sign > 0 else (op.ref, op.pr)
            add(f"{r}=PR[{first},6]-PR[{second},6]")
            # a J6 change across +-180 deg, into (-180, 180] with positive literals only: a
            # difference in (-360, 360) is first brought below 180, then +360 and the same test
            for k in range(2):
                if k:
                    add(f"{r}={r}+360")
                add(f"IF ({r}>180) THEN")
                add(f"{r}={r}-360")
                add("ENDIF")
            if abs(op.bias_deg) > 1e-9:
                add(f"{r}={_signed(r, op.bias_deg)}")
        elif isinstance(op, lw.KeepTurn):
            m = f"R[{op.reg_mean}]"
            add(f"{m}=R[{op.regs[0]}]")
            if op.rule == "largest":
                a, b = f"R[{op.reg_abs}]", f"R[{op.reg_abs2}]"
                for reg in op.regs[1:]:
                    # |R[reg]| - |m| against 0: the block IF with a literal, as the J6 wrap above
                    add(f"{a}=(ABS[{m}])")
                    add(f"{b}=(ABS[R[{reg}]])")
                    add(f"{b}={b}-{a}")
                    add(f"IF ({b}>0) THEN")
                    add(f"{m}=R[{reg}]")
                    add("ENDIF")
            else:
                for reg in op.regs[1:]:
                    add(f"{m}={m}+R[{reg}]")
                add(f"{m}={m}/{len(op.regs)}")
            add(f"PR[{op.pr}]=LPOS")
            add(f"PR[{op.pr}]=PR[{op.pr}]-PR[{op.pr}]")
            add(f"PR[{op.pr},6]={m}")
        elif isinstance(op, lw.SkipCondition):
            add(f"SKIP CONDITION DI[{op.di}]=ON")
        elif isinstance(op, lw.SoftFloat):
            add(f"SOFTFLOAT[{op.condition}]")
        elif isinstance(op, lw.FollowUp):
            add("FOLLOW UP")
        elif isinstance(op, lw.SoftFloatEnd):
            add("SOFTFLOAT END")
        elif isinstance(op, lw.DepthCheck):
            add(f"PR[{op.pr}]=LPOS")
            comps = [(i, n) for i, n in enumerate(op.normal) if abs(n) > 1e-9]
            first = True
            for i, n in comps:
                # the sign of the whole sum does not matter (ABS below): make the first term +
                sign = 1.0 if n > 0 else -1.0
                if first:
                    lead = sign
                target = f"R[{op.reg}]" if first else f"R[{op.reg_tmp}]"
                add(f"{target}={_signed(f'PR[{op.pr},{i + 1}]', -op.expected_mm[i])}")
                if abs(abs(n) - 1.0) > 1e-9:
                    add(f"{target}={target}*{fixed(abs(n), 6)}")
                if not first:
                    opr = "+" if sign * lead > 0 else "-"
                    add(f"R[{op.reg}]=R[{op.reg}]{opr}R[{op.reg_tmp}]")
                first = False
            add(f"R[{op.reg}]=(ABS[R[{op.reg}]])")
            add(f"IF R[{op.reg}]>{fixed(op.tolerance_mm)},JMP LBL[{op.fail_label}]")
        elif isinstance(op, lw.BackOff):
            add(f"PR[{op.pr}]=LPOS")
            for i, c in enumerate(op.offset_mm):
                if abs(c) > 1e-9:
                    add(f"PR[{op.pr},{i + 1}]={_signed(f'PR[{op.pr},{i + 1}]', c)}")
            add(f"PR[{op.pr}] {op.speed_mm_s}mm/sec FINE", "L")
        elif isinstance(op, lw.Label):
            add(f"LBL[{op.n}:{op.comment}]" if op.comment else f"LBL[{op.n}]")
        elif isinstance(op, lw.Message):
            add(f"MESSAGE[{op.text}]")
        elif isinstance(op, lw.Call):
            add(f"CALL {op.program}")
        elif isinstance(op, lw.End):
            add("END")
        elif isinstance(op, lw.Abort):
            add("ABORT")
        else:  # pragma: no cover
            raise ProgramError(f"TP back-end cannot express {type(op).__name__}")
    return out


def emit_tp(strategy: ir.Strategy, date: str | None = None) -> str:
    """The FANUC TP program (.ls text, CRLF-free, ends with a newline) for ``strategy``."""
    prog = lw.lower(strategy, date)
    return render_tp(prog)


def render_tp(prog: lw.LoweredProgram) -> str:
    lines = _lines(prog)
    if len(lines) > tol.TP_MAX_LINES:
        raise ProgramError(f"TP program would have {len(lines)} lines (limit {tol.TP_MAX_LINES})")
    return render("tp/program.ls.j2", prog=prog, lines=lines, line_count=len(lines))
