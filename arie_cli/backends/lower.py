"""Lower a Strategy into a flat, target-neutral robot program before rendering.

The pass does everything a template must not: it composes every IR pose (hole frame) with the
cell's hole pose into the user frame, numbers the points (one per distinct pose, none unused),
expands yaw sweeps and rotate-back schedules into explicit points, clamps speeds (every motion
below the safe distance, in soft float or in the error branch at most
``tolerances.MAX_CONTACT_SPEED_MM_S``) and the force cap, allocates registers, position
registers and labels inside the cell's ranges, sanitises the program name and shortens remarks
and messages to the controller's limits. The TP and KAREL back-ends then only spell the ops.

All lengths mm, angles deg, speeds mm/s (integers, as a TP program writes them).
"""

from __future__ import annotations

import math
import os
import re
import time
from dataclasses import dataclass

from arie_cli import ir, tolerances as tol
from arie_cli.errors import ProgramError
from arie_cli.naming import sanitize_name, short_text


# --------------------------------------------------------------------------------------------
# Lowered ops
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Remark:
    text: str


@dataclass(frozen=True)
class Frames:
    uframe: int
    utool: int


@dataclass(frozen=True)
class SetReg:
    reg: int
    value: int


@dataclass(frozen=True)
class Move:
    """Linear FINE move to point ``point`` (1-based) at ``speed_mm_s``; ``skip_label``: guarded."""

    point: int
    speed_mm_s: int
    contact: bool
    skip_label: int | None = None
    tool_offset: int | None = None     # PR[n] holding the kept turn about the tool's Z (yaw probe)


@dataclass(frozen=True)
class SkipCondition:
    di: int


@dataclass(frozen=True)
class SoftFloat:
    condition: int


@dataclass(frozen=True)
class FollowUp:
    pass


@dataclass(frozen=True)
class SoftFloatEnd:
    pass


@dataclass(frozen=True)
class DepthCheck:
    """Fail to ``fail_label`` unless |n . (actual - expected)| <= tolerance (user frame, mm)."""

    pr: int
    reg: int
    reg_tmp: int
    expected_mm: ir.Vec3
    normal: ir.Vec3
    tolerance_mm: float
    fail_label: int


@dataclass(frozen=True)
class BackOff:
    """Read the actual pose into PR[pr], add ``offset_mm`` (user frame) and move there."""

    pr: int
    offset_mm: ir.Vec3
    speed_mm_s: int


@dataclass(frozen=True)
class Label:
    n: int
    comment: str


@dataclass(frozen=True)
class Message:
    text: str


@dataclass(frozen=True)
class Call:
    program: str


@dataclass(frozen=True)
class End:
    pass


@dataclass(frozen=True)
class Abort:
    pass


@dataclass(frozen=True)
class Wait:
    """Hold still (the push held by the soft float) for ``seconds``."""

    seconds: float


@dataclass(frozen=True)
class YawFloat:
    """Soft float ``condition`` with x, y, z and the turn about the tool's Z free, for the yaw
    probe at ``point`` (the probe's push target; URScript takes its frame as the task frame)."""

    condition: int
    point: int
    pose: ir.Pose          # the same point in the hole frame


@dataclass(frozen=True)
class JointRef:
    """Before the yaw probe's float, at the commanded probe orientation: the joints into PR[``pr``]."""

    pr: int


@dataclass(frozen=True)
class ReadTurn:
    """After FOLLOW UP: the turn about the tool's Z the robot made since :class:`JointRef`
    (deg) into R[``reg``], plus ``bias_deg`` (the probe's commanded turn from its reference yaw,
    ir.YawProbe). TP: the change of J6 (PR[``pr``] = JPOS against PR[``ref``]) times ``j6_sign``: J6
    turns about the flange's Z, which the tool's Z is parallel (+1) or opposite (-1) to. URScript
    reads it from the TCP pose against the commanded ``point``."""

    pr: int
    ref: int
    reg: int
    point: int
    j6_sign: int
    bias_deg: float


@dataclass(frozen=True)
class KeepTurn:
    """The mean of R[``regs``] (``rule`` "mean"), or the one of the largest magnitude ("largest",
    R[``reg_abs``] and R[``reg_abs2``] scratch), into PR[``pr``] as a turn about the tool's Z (a
    tool offset that every later motion carries)."""

    pr: int
    regs: tuple[int, ...]
    reg_mean: int
    rule: str = "mean"
    reg_abs: int = 0
    reg_abs2: int = 0


Op = (Remark | Frames | SetReg | Move | SkipCondition | SoftFloat | FollowUp | SoftFloatEnd | DepthCheck | BackOff
      | Label | Message | Call | End | Abort | Wait | YawFloat | JointRef | ReadTurn | KeepTurn)


@dataclass(frozen=True)
class Point:
    index: int
    pose: ir.Pose          # TCP (O_p) in the user frame, mm / deg


@dataclass(frozen=True)
class LoweredProgram:
    name: str                      # sanitised, <= 8 chars A-Z0-9_
    comment: str                   # <= 16 chars
    date: str                      # "yy-mm-dd"
    time: str                      # "hh:mm:ss"
    group: int
    uframe: int
    utool: int
    config: str
    points: tuple[Point, ...]
    ops: tuple[Op, ...]            # main path, then the error block (starts with its Label)
    status_reg: int
    fail_label: int
    strategy_summary: tuple[str, ...]   # short lines describing the strategy (for headers)


# --------------------------------------------------------------------------------------------
# Names, text, dates
# --------------------------------------------------------------------------------------------
def message_text(text: str) -> str:
    s = re.sub(r"[^A-Z0-9 _]+", " ", text.upper())
    s = re.sub(r"\s+", " ", s).strip()
    return s[: tol.TP_MESSAGE_MAX_CHARS].rstrip() or "ARIE ERROR"


def resolve_date(date: str | None) -> tuple[str, str]:
    """``(yy-mm-dd, hh:mm:ss)`` from ``date`` ('YYYY-MM-DD[ hh:mm:ss]' or 'yy-mm-dd hh:mm:ss'),
    else from SOURCE_DATE_EPOCH, else the fixed default 1970-01-01 00:00:00. Never the clock.

    The date must exist (no 2024-02-31, no 24:00) and lie in 1970..2068, the years the
    header's two-digit year names (POSIX: 00-68 are 20xx, 69-99 19xx); SOURCE_DATE_EPOCH must
    be a whole number of seconds in that range. Anything else is a one-line ProgramError."""
    import datetime as _dt

    first, last = _dt.datetime(1970, 1, 1), _dt.datetime(2068, 12, 31, 23, 59, 59)
    if date:
        m = re.fullmatch(r"\s*(\d{2}|\d{4})-(\d{2})-(\d{2})(?:[ T](\d{2}):(\d{2})(?::(\d{2}))?)?\s*", date)
        if not m:
            raise ProgramError(f"bad date {date!r} (want YYYY-MM-DD or 'YYYY-MM-DD hh:mm:ss')")
        y, mo, d, hh, mi, ss = m.groups()
        year = int(y) if len(y) == 4 else (2000 + int(y) if int(y) <= 68 else 1900 + int(y))
        try:
            when = _dt.datetime(year, int(mo), int(d), int(hh or 0), int(mi or 0), int(ss or 0))
        except ValueError as e:
            raise ProgramError(f"bad date {date!r}: {e}") from None
        if not first <= when <= last:
            raise ProgramError(f"bad date {date!r}: the program header holds a two-digit year, "
                               "so the date must lie in 1970..2068")
        return when.strftime("%y-%m-%d"), when.strftime("%H:%M:%S")
    epoch = os.environ.get("SOURCE_DATE_EPOCH", "").strip()
    secs = 0
    if epoch:
        if not re.fullmatch(r"[0-9]+", epoch):
            raise ProgramError(f"SOURCE_DATE_EPOCH is not an integer number of seconds >= 0: {epoch!r}")
        secs = int(epoch) if len(epoch) <= 20 else -1          # (no 4300-digit int())
        top = int((last - first).total_seconds())
        if not 0 <= secs <= top:
            shown = epoch if len(epoch) <= 24 else epoch[:20] + "..."
            raise ProgramError(f"SOURCE_DATE_EPOCH {shown} is outside 0..{top} (1970-01-01 to "
                               "2068-12-31 23:59:59 UTC: the program header holds a two-digit year)")
    t = time.gmtime(secs)
    return time.strftime("%y-%m-%d", t), time.strftime("%H:%M:%S", t)


# --------------------------------------------------------------------------------------------
# The pass
# --------------------------------------------------------------------------------------------
class _Alloc:
    def __init__(self, first: int, last: int, what: str, limit: int):
        if not (1 <= first <= last <= limit):
            raise ProgramError(f"cell: {what} range {first}..{last} must lie within 1..{limit}")
        self.next, self.last, self.what = first, last, what

    def take(self) -> int:
        if self.next > self.last:
            raise ProgramError(f"cell: {self.what} range too small for this program")
        n = self.next
        self.next += 1
        return n


def _speed(v: float, cap: float | None = None) -> int:
    if not math.isfinite(v) or v <= 0:
        raise ProgramError(f"speed {v!r} mm/s is not positive")
    if cap is not None:
        v = min(v, cap)
    return max(1, int(math.floor(v + 1e-9)))


def lower(strategy: ir.Strategy, date: str | None = None) -> LoweredProgram:
    """Lower ``strategy`` for the FANUC back-ends. Raises ProgramError on impossible limits."""
    cell = strategy.cell
    if not 0 <= cell.user_frame <= tol.TP_MAX_UFRAME:
        raise ProgramError(f"cell: user_frame {cell.user_frame} must be 0..{tol.TP_MAX_UFRAME}")
    if not 1 <= cell.tool_frame <= tol.TP_MAX_UTOOL:
        raise ProgramError(f"cell: tool_frame {cell.tool_frame} must be 1..{tol.TP_MAX_UTOOL}")
    regs = _Alloc(cell.register_first, cell.register_last, "register", tol.TP_MAX_REGISTER)
    prs = _Alloc(cell.pr_first, cell.pr_last, "position register", tol.TP_MAX_POSITION_REGISTER)
    lbls = _Alloc(cell.label_first, cell.label_last, "label", tol.TP_MAX_LABEL)
    status_reg, dev_reg, tmp_reg = regs.take(), regs.take(), regs.take()
    pos_reg = prs.take()
    probe_pr = pos_reg                   # the yaw probe's LPOS reading (before the depth check uses it)
    fail_label = lbls.take()

    hole = cell.hole_pose
    rot = hole.rotation()
    normal = (rot[0][2], rot[1][2], rot[2][2])          # Z_h in the user frame
    cap = min(cell.safe_speed_mm_s, tol.MAX_CONTACT_SPEED_MM_S)

    points: list[Point] = []
    index_of: dict[tuple, int] = {}

    def point(p: ir.Pose) -> int:
        user = hole.compose(p)
        key = tuple(round(v, 3) + 0.0 for v in (user.x_mm, user.y_mm, user.z_mm, user.w_deg, user.p_deg, user.r_deg))
        if key not in index_of:
            index_of[key] = len(points) + 1
            points.append(Point(len(points) + 1, user))
        return index_of[key]

    ops: list[Op] = [Remark(short_text(f"ARIE {strategy.analysis.case} insert", tol.TP_REMARK_MAX_CHARS)),
                     Frames(cell.user_frame, cell.tool_frame), SetReg(status_reg, 0)]
    near = False            # below the safe distance: every speed is capped
    floating = False
    approach_point: int | None = None

    def rem(text: str):
        ops.append(Remark(short_text(text, tol.TP_REMARK_MAX_CHARS)))

    offset_pr: int | None = None      # the kept turn of a yaw probe, from there on

    def mv(n, speed, contact, skip_label=None) -> Move:   # every main-path motion
        return Move(n, speed, contact, skip_label, offset_pr)

    for step in strategy.steps:
        if isinstance(step, ir.YawProbe):
            if offset_pr is not None:
                raise ProgramError("a program may hold one yaw probe")
            if step.condition_number == cell.softfloat_condition:
                raise ProgramError(f"cell: softfloat_yaw_condition {step.condition_number} is softfloat_condition: "
                                   "the yaw probe's condition also frees the turn about the tool's Z (set "
                                   "softfloat_yaw_condition to another condition number)")
            rem(step.remark or "yaw probe")
            ref_pr = prs.take()
            turn_regs = []
            for k, (ab, tg, b) in enumerate(zip(step.above, step.targets, step.bias_deg), start=1):
                rem(f"probe {k}: corner into corner")
                ops.append(mv(point(ab), _speed(step.safe_speed_mm_s, cap), True))
                ops.append(JointRef(ref_pr))
                n_t = point(tg)
                ops.append(YawFloat(step.condition_number, n_t, tg))
                ops.append(mv(n_t, _speed(step.speed_mm_s, cap), True))
                ops.append(Wait(step.dwell_s))
                ops.append(FollowUp())
                reg = regs.take()
                turn_regs.append(reg)
                ops.append(ReadTurn(probe_pr, ref_pr, reg, n_t, cell.tool_z_along_j6, b))
                ops.append(SoftFloatEnd())
                ops.append(mv(point(ab), _speed(step.safe_speed_mm_s, cap), True))
            offset_pr = prs.take()
            if step.reading == "largest":
                ops.append(KeepTurn(offset_pr, tuple(turn_regs), tmp_reg, "largest", regs.take(), regs.take()))
            else:
                ops.append(KeepTurn(offset_pr, tuple(turn_regs), tmp_reg))
            continue
        if isinstance(step, ir.Approach):
            rem(step.remark or "approach")
            n = point(step.target)
            approach_point = approach_point or n
            ops.append(mv(n, _speed(step.speed_mm_s, cap if near else None), near))
        elif isinstance(step, ir.Tilt):
            rem(step.remark or f"tilt {step.angle_deg:.1f} deg about {step.axis}")
            n = point(step.target)
            approach_point = approach_point or n
            ops.append(mv(n, _speed(cell.safe_speed_mm_s, cap), near))
        elif isinstance(step, ir.SlowDown):
            rem(step.remark or "slow down at epsilon")
            ops.append(mv(point(step.target), _speed(step.speed_mm_s, cap if near else None), near))
            near = True
        elif isinstance(step, ir.SoftFloatOn):
            rem(step.remark or "soft float on")
            rem(f"float {','.join(step.floating_axes)} cap {min(step_force(strategy), tol.MAX_FORCE_CAP_N):.0f} N")
            ops.append(SoftFloat(step.condition_number))
            floating = near = True
        elif isinstance(step, ir.Push):
            rem(step.remark or "push")
            n = point(step.target)
            if step.stop_condition == "contact" and cell.contact_di > 0:
                ops.append(SkipCondition(cell.contact_di))
                ops.append(mv(n, _speed(step.speed_mm_s, cap), True, skip_label=fail_label))
            else:
                ops.append(mv(n, _speed(step.speed_mm_s, cap), True))
        elif isinstance(step, (ir.YawAlign, ir.RotateBack)):
            rem(step.remark or step.kind.replace("_", " "))
            v = _speed(cell.push_speed_mm_s, cap)
            for p in step.poses:
                ops.append(mv(point(p), v, True))
        elif isinstance(step, ir.DepthCheck):
            rem(step.remark or "depth check")
            if floating:
                ops.append(FollowUp())
            e = hole.compose(step.expected)
            ops.append(DepthCheck(pos_reg, dev_reg, tmp_reg, e.position_mm, normal, step.tolerance_mm, fail_label))
        elif isinstance(step, ir.SoftFloatOff):
            rem(step.remark or "soft float off")
            last = next(o for o in reversed(ops) if not isinstance(o, Remark))
            if step.follow_up and not isinstance(last, (FollowUp, DepthCheck)):
                ops.append(FollowUp())
            ops.append(SoftFloatEnd())
            floating = False
        elif isinstance(step, ir.Retract):
            if cell.release_program:
                rem("release the peg")
                ops.append(Call(sanitize_name(cell.release_program, tol.TP_CALL_NAME_MAX_CHARS)))
            rem(step.remark or "retract")
            ops.append(mv(point(step.target), _speed(step.speed_mm_s, cap), True))
            near = False
        else:  # pragma: no cover - every IR step type is handled above
            raise ProgramError(f"back-end cannot express step {type(step).__name__}")
    if floating:
        raise ProgramError("strategy leaves soft float on at its end")
    ops += [SetReg(status_reg, 1), End()]

    # error branch: soft float off, back off along +Z_h, to the approach point, message, abort
    err = strategy.error
    d = err.retract_mm
    back = tuple(d * c for c in normal)
    ops += [Label(fail_label, short_text("ARIE FAILED", tol.TP_LABEL_COMMENT_MAX_CHARS)),
            Remark(short_text("error: stop condition failed", tol.TP_REMARK_MAX_CHARS))]
    if err.soft_float_off:
        ops += [FollowUp(), SoftFloatEnd()]
    ops.append(BackOff(pos_reg, back, _speed(err.speed_mm_s, cap)))   # type: ignore[arg-type]
    target = point(err.retract) if err.retract is not None else approach_point
    if target is not None:
        ops.append(Move(target, _speed(err.speed_mm_s), False))
    ops += [SetReg(status_reg, 2), Message(message_text(err.message)), Abort()]

    used = {o.point for o in ops if isinstance(o, Move)}
    assert used == {p.index for p in points}, "every point is used"
    yy, hh = resolve_date(date or strategy.date or None)
    summary = (f"case {strategy.analysis.case}, tilt {strategy.analysis.tilt_deg:.2f} deg about "
               f"{strategy.analysis.tilt_axis}", f"stages {len(strategy.stages)}, clearance "
               f"{strategy.pair.clearance_mm:.3f} mm")
    return LoweredProgram(
        name=sanitize_name(strategy.name), comment=short_text(strategy.comment or "ARIE insert",
                                                              tol.TP_COMMENT_MAX_CHARS),
        date=yy, time=hh, group=cell.group, uframe=cell.user_frame, utool=cell.tool_frame,
        config=cell.config, points=tuple(points), ops=tuple(ops), status_reg=status_reg,
        fail_label=fail_label, strategy_summary=summary)


def step_force(strategy: ir.Strategy) -> float:
    """The largest force cap any contact step asks for (N)."""
    caps = [s.force_cap_n for s in strategy.steps if isinstance(s, (ir.Push, ir.YawAlign, ir.YawProbe, ir.RotateBack))]
    return max(caps) if caps else strategy.cell.force_cap_n
