"""Universal Robots back-end (URScript, ``.script``): the lowered program as one ``def NAME():``
... ``end`` plus the call that runs it.

The same lowered program as the TP and KAREL back-ends (:func:`arie_cli.backends.lower.lower`:
points, clamped speeds, force cap, depth check, error branch), spelt for a UR controller:

* Units: metres, radians, seconds, newtons; a pose is ``p[x, y, z, rx, ry, rz]`` with the
  orientation as a rotation vector (axis times angle), never RPY.
* Frames: ``arie_hole`` is the cell file's ``hole_pose`` -- the hole frame in the robot's base
  frame, the user frame of a UR program; every target is ``pose_trans(arie_hole, P)`` with ``P``
  the pose of O_p (the TCP) in the hole frame. Re-teaching the hole moves one line. The TCP
  must be set (installation or ``set_tcp``) to O_p with the tool axes equal to the peg's.
* The soft float is ``force_mode(arie_hole, selection, wrench, 2, limits)`` (type 2: the task
  frame as given): compliant along the floating axes of the hole frame (x, y and z for the
  ARIE push), the orientation held (rotations not compliant), the push ``-force cap`` along
  Z_h, the speed limits of the compliant axes the contact cap (x, y) and the push speed (z), a
  small deviation limit on the held rotations (beyond it the robot protective-stops).
  ``zero_ftsensor()`` tares the sensor first, with the peg still clear of the part, and the
  manual's short pause precedes force mode ("consider inserting a short sleep command of at
  least 0.02 s just before entering force mode": UR script manual, ``force_mode``).
* Every path out ends force mode: the success path calls ``end_force_mode()`` after the depth
  check, and the error routine ``arie_fail()`` calls it first, then backs off along +Z_h,
  returns to the approach point, sets ``arie_status`` to 2, shows a popup and halts -- as the
  TP program's error label does. ``arie_status``: 0 running, 1 inserted, 2 failed.
* The depth check reads the TCP in the hole frame and fails unless O_p is within the tolerance
  of the expected depth along Z_h (``norm`` of a number is its absolute value).

What a UR controller cannot take from the lowered program is said, not guessed: the FANUC
contact DI of a guarded push is not used (force mode caps the push force and the depth check
catches a missed contact: a comment says so), and ``release_program`` (a TP program) cannot be
called from URScript: a ProgramError.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from arie_cli import ir, tolerances as tol
from arie_cli.backends import lower as lw
from arie_cli.backends.render import fixed, render
from arie_cli.errors import ProgramError

# Accelerations (m/s^2): free-space moves, and moves while in force mode or near the part
# (the manual: "avoid high acceleration in force mode as this decreases the force control
# accuracy").
ACCEL_FREE_M_S2 = 0.5
ACCEL_CONTACT_M_S2 = 0.1
# force_mode limits of the axes that are not compliant: the largest deviation from the
# commanded path before the robot protective-stops (m, rad).
DEVIATION_M = 0.002
DEVIATION_RAD = 0.05
YAW_SPEED_RAD_S = 0.1           # the yaw probe: the largest turn rate about the peg axis (5.7 deg/s)
SETTLE_S = 0.2                  # still before zero_ftsensor() (the tare must see no motion)
BEFORE_FORCE_MODE_S = 0.02      # the manual's pause before force_mode()

_AXES = ("x", "y", "z")


@dataclass(frozen=True)
class URLine:
    indent: int
    text: str


def _num(v: float, decimals: int = 6) -> str:
    """A fixed-point number without trailing zeros (``0.002``, ``-0.0125``, ``0.0``)."""
    s = fixed(v, decimals)
    if "." in s:
        s = s.rstrip("0")
        if s.endswith("."):
            s += "0"
    return s


def rotvec(rot) -> tuple[float, float, float]:
    """The rotation vector (axis * angle, rad) of a 3x3 rotation matrix (rows)."""
    tr = rot[0][0] + rot[1][1] + rot[2][2]
    c = max(-1.0, min(1.0, (tr - 1.0) / 2.0))
    angle = math.acos(c)
    if angle < 1e-12:
        return (0.0, 0.0, 0.0)
    if math.pi - angle < 1e-6:
        # near 180 deg: the axis from the diagonal (the antisymmetric part vanishes)
        xx, yy, zz = ((rot[i][i] + 1.0) / 2.0 for i in range(3))
        k = max(range(3), key=lambda i: (xx, yy, zz)[i])
        axis = [0.0, 0.0, 0.0]
        axis[k] = math.sqrt(max((xx, yy, zz)[k], 0.0))
        for j in range(3):
            if j != k:
                axis[j] = (rot[k][j] + rot[j][k]) / (4.0 * axis[k])
        n = math.sqrt(sum(a * a for a in axis))
        return tuple(angle * a / n for a in axis)  # type: ignore[return-value]
    s = 2.0 * math.sin(angle)
    axis = ((rot[2][1] - rot[1][2]) / s, (rot[0][2] - rot[2][0]) / s, (rot[1][0] - rot[0][1]) / s)
    return tuple(angle * a for a in axis)  # type: ignore[return-value]


def _inverse(pose: ir.Pose) -> ir.Pose:
    m = pose.matrix()
    r = [[m[j][i] for j in range(3)] for i in range(3)]            # transpose
    t = [-(r[i][0] * m[0][3] + r[i][1] * m[1][3] + r[i][2] * m[2][3]) for i in range(3)]
    return ir.Pose.from_matrix([r[0] + [t[0]], r[1] + [t[1]], r[2] + [t[2]], [0.0, 0.0, 0.0, 1.0]])


def ur_pose(pose: ir.Pose) -> str:
    """``p[x, y, z, rx, ry, rz]`` of a pose given in mm / deg (m, rotation vector in rad)."""
    rv = rotvec(pose.rotation())
    vals = [pose.x_mm / 1000.0, pose.y_mm / 1000.0, pose.z_mm / 1000.0, *rv]
    return "p[" + ", ".join(_num(v) for v in vals) + "]"


def _vec(vals) -> str:
    return "[" + ", ".join(_num(v) for v in vals) + "]"


def _floating(strategy: ir.Strategy) -> list[tuple[str, ...]]:
    return [tuple(s.floating_axes) for s in strategy.steps if isinstance(s, ir.SoftFloatOn)]


class _Writer:
    def __init__(self, strategy: ir.Strategy, prog: lw.LoweredProgram):
        self.s = strategy
        self.prog = prog
        cell = strategy.cell
        self.hole = cell.hole_pose
        self.hole_inv = _inverse(cell.hole_pose)
        self.cap_m_s = min(cell.safe_speed_mm_s, tol.MAX_CONTACT_SPEED_MM_S) / 1000.0
        self.push_m_s = min(cell.push_speed_mm_s, tol.MAX_CONTACT_SPEED_MM_S) / 1000.0
        self.force_n = min(lw.step_force(strategy), tol.MAX_FORCE_CAP_N)
        self.axes = _floating(strategy)
        self.notes: list[str] = []

    def point(self, n: int) -> str:
        return f"arie_p{n}"

    def move(self, op: lw.Move) -> str:
        a = ACCEL_CONTACT_M_S2 if op.contact else ACCEL_FREE_M_S2
        target = f"pose_trans(arie_hole, {self.point(op.point)})"
        if op.tool_offset is not None:           # the turn a yaw probe kept, about the tool's Z
            target = f"pose_trans({target}, arie_turn)"
        return f"movel({target}, a={_num(a)}, v={_num(op.speed_mm_s / 1000.0)})"

    def yaw_force_mode(self, op: lw.YawFloat) -> str:
        """force_mode in the probe pose's frame (type 2: as given): its z is the peg axis, so the
        selection [1, 1, 1, 0, 0, 1] frees x, y, z and the turn about the peg axis and holds the
        axis; the push along -Z_h is written in that frame."""
        rot = op.pose.rotation()
        f = self.force_n
        wrench = [-f * rot[2][i] for i in range(3)] + [0.0, 0.0, 0.0]   # R^T (0, 0, -F)
        limits = [self.push_m_s] * 3 + [DEVIATION_RAD, DEVIATION_RAD, YAW_SPEED_RAD_S]
        return (f"force_mode(pose_trans(arie_hole, {self.point(op.point)}), [1, 1, 1, 0, 0, 1], "
                f"{_vec(wrench)}, 2, {_vec(limits)})")

    def force_mode(self, axes: tuple[str, ...]) -> str:
        sel = [1 if a in axes else 0 for a in _AXES] + [0, 0, 0]
        wrench = [0.0, 0.0, -self.force_n if "z" in axes else 0.0, 0.0, 0.0, 0.0]
        speeds = [self.cap_m_s, self.cap_m_s, self.push_m_s]
        limits = [speeds[i] if sel[i] else DEVIATION_M for i in range(3)] + [DEVIATION_RAD] * 3
        return (f"force_mode(arie_hole, [{', '.join(str(v) for v in sel)}], {_vec(wrench)}, 2, "
                f"{_vec(limits)})")

    def depth(self, op: lw.DepthCheck) -> list[str]:
        o = self.hole.position_mm
        z_h = sum(n * (e - c) for n, e, c in zip(op.normal, op.expected_mm, o)) / 1000.0
        rhs = f"- {_num(z_h)}" if z_h >= 0 else f"+ {_num(-z_h)}"
        return [f"arie_dz = pose_trans(pose_inv(arie_hole), get_actual_tcp_pose())[2] {rhs}",
                f"if norm(arie_dz) > {_num(op.tolerance_mm / 1000.0)}:"]

    def lines(self) -> tuple[list[URLine], list[URLine]]:
        """(main body, error routine body), each at indent 0 relative to its block."""
        main: list[URLine] = []
        err: list[URLine] = []
        out = main
        floats = iter(self.axes)
        floating = False
        add = lambda text, indent=0: out.append(URLine(indent, text))  # noqa: E731
        for op in self.prog.ops:
            if isinstance(op, lw.Label):
                out = err
                add = lambda text, indent=0: out.append(URLine(indent, text))  # noqa: E731
                add("end_force_mode()")
                continue
            if isinstance(op, lw.Remark):
                add(f"# {op.text}")
            elif isinstance(op, lw.Frames):
                add("# user frame: the robot base; tool: the active TCP = O_p, tool axes = peg axes")
            elif isinstance(op, lw.SetReg):
                add(f"arie_status = {op.value}")
            elif isinstance(op, lw.Move):
                add(self.move(op))
            elif isinstance(op, lw.SkipCondition):
                add(f"# TP guards this push with DI[{op.di}]: here force_mode caps the push force and")
                add("# the depth check catches a missed contact")
                self.notes.append(f"the FANUC contact input DI[{op.di}] is not used (force mode caps the push)")
            elif isinstance(op, lw.SoftFloat):
                axes = next(floats, ("x", "y", "z"))
                held = [a for a in axes if a not in _AXES]
                if held:
                    add(f"# TP soft float condition {op.condition} also frees {', '.join(held)}: "
                        "force_mode holds the orientation")
                if not floating:
                    add(f"sleep({_num(SETTLE_S)})")
                    add("zero_ftsensor()")
                    add(f"sleep({_num(BEFORE_FORCE_MODE_S)})")
                add(self.force_mode(tuple(a for a in axes if a in _AXES)))
                floating = True
            elif isinstance(op, lw.Wait):
                add(f"sleep({_num(op.seconds, 3)})")
            elif isinstance(op, lw.YawFloat):
                if not floating:
                    add(f"sleep({_num(SETTLE_S)})")
                    add("zero_ftsensor()")
                    add(f"sleep({_num(BEFORE_FORCE_MODE_S)})")
                add(self.yaw_force_mode(op))
                floating = True
            elif isinstance(op, lw.JointRef):
                pass                     # the turn is read from the TCP pose against the command
            elif isinstance(op, lw.ReadTurn):
                # the turn about the tool's Z from the commanded probe pose (rad), plus the bias
                add(f"arie_t{op.reg} = pose_trans(pose_inv(pose_trans(arie_hole, {self.point(op.point)})), "
                    f"get_actual_tcp_pose())[5]"
                    + (f" + {_num(math.radians(op.bias_deg))}" if op.bias_deg > 0 else
                       f" - {_num(-math.radians(op.bias_deg))}" if op.bias_deg < 0 else ""))
            elif isinstance(op, lw.KeepTurn):
                if op.rule == "largest":
                    add(f"arie_keep = arie_t{op.regs[0]}")
                    for r in op.regs[1:]:
                        add(f"if norm(arie_t{r}) > norm(arie_keep):")
                        add(f"arie_keep = arie_t{r}", 1)
                        add("end")
                    add("arie_turn = p[0.0, 0.0, 0.0, 0.0, 0.0, arie_keep]")
                else:
                    mean = " + ".join(f"arie_t{r}" for r in op.regs)
                    add(f"arie_turn = p[0.0, 0.0, 0.0, 0.0, 0.0, ({mean}) / {len(op.regs)}]")
            elif isinstance(op, lw.FollowUp):
                pass                     # force mode needs no follow-up: the command is the actual
            elif isinstance(op, lw.SoftFloatEnd):
                if out is main:
                    add("end_force_mode()")
                    floating = False
            elif isinstance(op, lw.DepthCheck):
                first, cond = self.depth(op)
                add(first)
                add(cond)
                add("arie_fail()", 1)
                add("end")
            elif isinstance(op, lw.BackOff):
                off = [c / 1000.0 for c in op.offset_mm]
                add(f"movel(pose_add(get_actual_tcp_pose(), p[{_num(off[0])}, {_num(off[1])}, {_num(off[2])}, "
                    f"0.0, 0.0, 0.0]), a={_num(ACCEL_CONTACT_M_S2)}, v={_num(op.speed_mm_s / 1000.0)})")
            elif isinstance(op, lw.Message):
                add(f'textmsg("{self.prog.name}: ", "{op.text}")')
                add(f'popup("{op.text}", "{self.prog.name}", False, True)')
            elif isinstance(op, lw.Call):
                raise ProgramError(f"urscript: the cell's release_program {op.program!r} is a FANUC TP "
                                   "program; a URScript program cannot call it (leave release_program empty "
                                   "for the UR program)")
            elif isinstance(op, lw.End):
                pass
            elif isinstance(op, lw.Abort):
                add("halt")
            else:  # pragma: no cover - every lowered op is handled above
                raise ProgramError(f"urscript back-end cannot express {type(op).__name__}")
        if floating:                     # pragma: no cover - lower() refuses such a strategy
            raise ProgramError("urscript: force mode is still on at the end of the program")
        return main, err


def emit_urscript(strategy: ir.Strategy, date: str | None = None) -> str:
    """The URScript program (``NAME.script`` text, ends with a newline) for ``strategy``."""
    prog = lw.lower(strategy, date)
    return render_urscript(strategy, prog)


def render_urscript(strategy: ir.Strategy, prog: lw.LoweredProgram) -> str:
    w = _Writer(strategy, prog)
    main, err = w.lines()
    points = [(w.point(p.index), ur_pose(w.hole_inv.compose(p.pose))) for p in prog.points]
    header = [f"ARIE insertion {prog.name} for a Universal Robots controller (URScript), written by arie",
              *prog.strategy_summary,
              f"date {prog.date} {prog.time}",
              "units: m, rad, s, N; poses p[x, y, z, rx, ry, rz], the orientation a rotation vector",
              "frames: arie_hole is the cell's hole_pose (the hole frame in the robot base frame);",
              "  every target is pose_trans(arie_hole, P), P the pose of O_p (the TCP) in the hole frame",
              "TCP: the active TCP must be O_p, the centre of the peg's insertion end, tool axes = peg axes",
              "needs: an e-Series controller (PolyScope 5 or later) for zero_ftsensor(); the JSON program's",
              "  'requires' lists every controller need with its source",
              *(f"note: {n}" for n in w.notes)]
    return render("urscript/program.script.j2", name=prog.name, header=header,
                  hole=ur_pose(strategy.cell.hole_pose), points=points, main=main, error=err)


__all__ = ["emit_urscript", "render_urscript", "ur_pose", "rotvec", "ACCEL_FREE_M_S2", "ACCEL_CONTACT_M_S2",
           "DEVIATION_M", "DEVIATION_RAD"]
