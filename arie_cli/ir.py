"""The Strategy IR: the one contract between synthesis, the back-ends and the simulator.

Everything here is plain, frozen data with units in the field names (mm, deg, mm/s, deg/s, N).
Synthesis is the only producer; the FANUC TP / KAREL / JSON back-ends render it and the
simulator runs it. Nobody downstream sees a mesh: the geometry travels as
:class:`arie_cli.features.model.PairFeatures`.

Frames
------
* Every :class:`Pose` in a step is the pose of the peg frame (O_p at the centre of the peg's
  insertion end, Z_p up the peg) expressed in the HOLE frame (O_h at the centre of the mouth,
  Z_h up out of the hole). Position in mm; orientation as fixed-axis X-Y-Z angles W, P, R in
  degrees with the FANUC convention ``Rot = Rz(R) @ Ry(P) @ Rx(W)``.
* The cell (:class:`Cell`) gives the hole pose in the robot's user frame; the back-ends compose
  ``T_user_peg = T_user_hole @ T_hole_peg``. The robot's tool frame is taught so that the TCP is
  O_p and the tool axes are the peg axes (see README, "arie compile and the cell file").

Program shape
-------------
``Strategy.steps`` is the whole nominal program in execution order. Each step carries the
``stage`` it belongs to (0: before/after the contact phase; 1..n: insertion stage n, one per
peg layer for stepped shafts) and a short ``remark``. ``Strategy.error`` is the branch taken
when a stop condition fails (a guarded push ends without contact, a depth check is out of
tolerance): soft float off, retract, message.

JSON
----
:meth:`Strategy.to_json` / :meth:`Strategy.from_json` are a lossless round trip
(``Strategy.from_json(s.to_json()) == s``); the document carries :data:`FORMAT_VERSION`.
"""

from __future__ import annotations

import json
import math
import re
import typing
from dataclasses import dataclass, fields
from typing import Any, ClassVar, Literal

from arie_cli.errors import ArieError, ProgramError
from arie_cli.features.model import PairFeatures
from arie_cli.options import DesignOptions

FORMAT_NAME = "arie-program"
FORMAT_VERSION = 1

Axis = Literal["x", "y", "z"]
# A tilt axis: a direction in the X_h Y_h plane. "x" (X_h) and "y" (Y_h), or "h<angle>": the
# horizontal axis at <angle> deg from X_h toward Y_h (the analysis tilts a non-convex peg about
# such an axis so that its lowest point is unique, Theorem 1). Named and read only here.
TiltAxis = typing.NewType("TiltAxis", str)
TILT_AXIS_PATTERN = r"^(x|y|h-?[0-9]+(\.[0-9]+)?)$"     # the JSON schema's form of a TiltAxis
Vec3 = tuple[float, float, float]


def tilt_axis_deg(axis: str) -> float:
    """The angle (deg) from X_h toward Y_h of the tilt axis named ``axis`` (see TiltAxis)."""
    if axis == "x":
        return 0.0
    if axis == "y":
        return 90.0
    if isinstance(axis, str) and re.fullmatch(TILT_AXIS_PATTERN, axis):
        a = float(axis[1:])
        if -180.0 < a <= 180.0:
            return a
    raise ValueError(f"tilt axis must be 'x', 'y' or 'h<deg>' (a horizontal axis at <deg> from "
                     f"X_h, -180 < deg <= 180), not {axis!r}")


def tilt_axis_name(angle_deg: float) -> str:
    """The TiltAxis naming the horizontal axis at ``angle_deg`` from X_h (1e-6 deg): "x" for 0,
    "y" for 90, else "h<deg>". An axis and its opposite are different tilts (the sign)."""
    a = _clean_deg(round(float(angle_deg), 6))
    if a == 0.0:
        return "x"
    if a == 90.0:
        return "y"
    return f"h{a:.6f}".rstrip("0").rstrip(".")


def _rh(phi: float, a: float):
    """Rotation by ``a`` (rad) about the horizontal axis at ``phi`` (rad) from X_h:
    Rz(phi) Rx(a) Rz(-phi)."""
    return _mm(_rz(phi), _mm(_rx(a), _rz(-phi)))


def tilt_rotation(axis: str, tilt_rad: float):
    """The 3x3 rotation (rows) of a tilt by ``tilt_rad`` about the TiltAxis ``axis``."""
    if axis == "x":
        return _rx(tilt_rad)
    if axis == "y":
        return _ry(tilt_rad)
    return _rh(math.radians(tilt_axis_deg(axis)), tilt_rad)


# --------------------------------------------------------------------------------------------
# Poses
# --------------------------------------------------------------------------------------------
def _rx(a: float):
    c, s = math.cos(a), math.sin(a)
    return ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c))


def _ry(a: float):
    c, s = math.cos(a), math.sin(a)
    return ((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c))


def _rz(a: float):
    c, s = math.cos(a), math.sin(a)
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


def _mm(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


@dataclass(frozen=True)
class Pose:
    """A frame pose: position (mm) and fixed-axis X-Y-Z angles (deg), Rot = Rz(R) Ry(P) Rx(W)."""

    x_mm: float = 0.0
    y_mm: float = 0.0
    z_mm: float = 0.0
    w_deg: float = 0.0
    p_deg: float = 0.0
    r_deg: float = 0.0

    def rotation(self) -> tuple[Vec3, Vec3, Vec3]:
        """The 3x3 rotation matrix (rows), dimensionless."""
        w, p, r = (math.radians(v) for v in (self.w_deg, self.p_deg, self.r_deg))
        return _mm(_rz(r), _mm(_ry(p), _rx(w)))  # type: ignore[return-value]

    def matrix(self) -> tuple[tuple[float, float, float, float], ...]:
        """The 4x4 homogeneous transform (rows), translation in mm."""
        rot = self.rotation()
        t = (self.x_mm, self.y_mm, self.z_mm)
        return tuple((*rot[i], t[i]) for i in range(3)) + ((0.0, 0.0, 0.0, 1.0),)

    @classmethod
    def from_matrix(cls, m) -> "Pose":
        """Pose from a 4x4 transform (rows, mm). W, P, R in (-180, 180], P in [-90, 90]."""
        r20 = max(-1.0, min(1.0, float(m[2][0])))
        p = math.asin(-r20)
        if abs(r20) < 1.0 - 1e-12:
            w = math.atan2(float(m[2][1]), float(m[2][2]))
            r = math.atan2(float(m[1][0]), float(m[0][0]))
        else:  # gimbal lock: put everything into R
            w = 0.0
            r = math.atan2(-float(m[0][1]), float(m[1][1]))
        return cls(float(m[0][3]), float(m[1][3]), float(m[2][3]),
                   _clean_deg(math.degrees(w)), _clean_deg(math.degrees(p)), _clean_deg(math.degrees(r)))

    @classmethod
    def from_tilt(cls, x_mm: float, y_mm: float, z_mm: float, axis: str, tilt_deg: float,
                  yaw_deg: float = 0.0) -> "Pose":
        """The peg pose of the method: yaw ``yaw_deg`` about the peg's own axis Z_p, then tilt
        ``tilt_deg`` about the hole's X_h, Y_h or a horizontal axis "h<deg>" (TiltAxis;
        Rot = Rt(tilt) @ Rz(yaw)), as W, P, R."""
        t, y = math.radians(tilt_deg), math.radians(yaw_deg)
        rot = _mm(tilt_rotation(axis, t), _rz(y))
        m = [list(rot[i]) + [(x_mm, y_mm, z_mm)[i]] for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]]
        p = cls.from_matrix(m)
        return cls(float(x_mm), float(y_mm), float(z_mm), p.w_deg, p.p_deg, p.r_deg)

    def compose(self, other: "Pose") -> "Pose":
        """``self @ other``: ``other`` expressed in the frame this pose describes."""
        a, b = self.matrix(), other.matrix()
        m = [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
        return Pose.from_matrix(m)

    @property
    def position_mm(self) -> Vec3:
        return (self.x_mm, self.y_mm, self.z_mm)


def _clean_deg(v: float) -> float:
    """Normalise an angle to (-180, 180] and drop float noise below 1e-9 deg."""
    v = math.remainder(v, 360.0)
    if v <= -180.0:
        v += 360.0
    return 0.0 if abs(v) < 1e-9 else v


# --------------------------------------------------------------------------------------------
# Cell parameters (read from cell TOML by arie_cli.cell; documented in the README)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Cell:
    """Robot-cell parameters a program needs. Defaults: see :mod:`arie_cli.cell`."""

    user_frame: int = 1                     # UFRAME_NUM (0..10)
    tool_frame: int = 1                     # UTOOL_NUM (1..10); TCP = O_p, tool axes = peg axes
    group: int = 1                          # motion group
    hole_pose: Pose = Pose()                # hole frame in the user frame (mm, deg)
    config: str = "N U T, 0, 0, 0"          # arm configuration written in /POS
    approach_height_mm: float = 50.0        # O_p above the mouth plane at the approach point
    safe_distance_mm: float = 5.0           # epsilon: below this height only the safe speed is used
    approach_speed_mm_s: float = 100.0      # fast moves outside epsilon
    safe_speed_mm_s: float = 10.0           # at and inside epsilon (clamped to the contact cap)
    push_speed_mm_s: float = 2.0            # contact phase (paper: about 2)
    rotate_speed_deg_s: float = 5.0         # rotate-back and yaw sweeps (sim reference: 10)
    retract_speed_mm_s: float = 20.0        # leaving the hole
    force_cap_n: float = 20.0               # push force cap
    softfloat_condition: int = 1            # SOFTFLOAT[n] condition number (set on the controller)
    softfloat_yaw_condition: int = 2        # SOFTFLOAT[n] of the yaw probe: x, y, z and the turn
                                            # about the tool's Z free (set on the controller)
    tool_z_along_j6: int = -1               # the tool's Z (up the peg, toward the flange) against
                                            # J6's axis (the flange's Z, out of the faceplate): -1
                                            # opposite, +1 the same; the TP yaw probe reads its turn
                                            # as the change of J6 times this
    contact_di: int = 0                     # DI that goes ON at contact (0: no such signal)
    register_first: int = 150               # R[] range the program may use (inclusive)
    register_last: int = 169
    pr_first: int = 90                      # PR[] range the program may use (inclusive)
    pr_last: int = 99
    label_first: int = 90                   # LBL[] range the program may use (inclusive)
    label_last: int = 99
    depth_tolerance_mm: float = 0.5         # depth check tolerance along Z_h
    error_retract_mm: float = 30.0          # error branch: back off along +Z_h by this much
    release_program: str = ""               # TP program called to open the gripper after a
                                            # successful insertion, then retract; "" = end the
                                            # program holding the inserted peg (caller releases)


# --------------------------------------------------------------------------------------------
# Steps
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Approach:
    """Fast move (linear) to ``target``, outside the safe distance epsilon above the mouth."""

    kind: ClassVar[str] = "approach"
    target: Pose
    speed_mm_s: float
    stage: int = 0
    remark: str = "approach"


@dataclass(frozen=True)
class Tilt:
    """Rotate the peg about the hole's ``axis`` (a TiltAxis: x, y or h<deg>) to ``angle_deg``,
    in free space."""

    kind: ClassVar[str] = "tilt"
    axis: TiltAxis
    angle_deg: float
    target: Pose
    speed_deg_s: float
    stage: int = 0
    remark: str = "tilt"

    def __post_init__(self):
        tilt_axis_deg(self.axis)        # a TiltAxis, else ValueError (a loaded program: ProgramError)


@dataclass(frozen=True)
class SlowDown:
    """Move at ``speed_mm_s`` to ``target`` at the safe distance epsilon above the first contact;
    from there on every motion runs at or below ``safe_speed_mm_s``."""

    kind: ClassVar[str] = "slow_down"
    target: Pose
    speed_mm_s: float
    safe_speed_mm_s: float
    safe_distance_mm: float
    stage: int = 0
    remark: str = "slow down"


@dataclass(frozen=True)
class SoftFloatOn:
    """Switch soft float on: ``floating_axes`` (of "x", "y", "z") of the hole frame are not
    position-controlled; the orientation stays held. (The turn about the peg's own axis is freed
    only inside a YawProbe, which says how the turn it finds is kept.) The condition
    ``condition_number`` must be set up so on the controller."""

    kind: ClassVar[str] = "soft_float_on"
    floating_axes: tuple[str, ...]
    condition_number: int
    stage: int = 0
    remark: str = "soft float on"

    def __post_init__(self):
        bad = [a for a in self.floating_axes if a not in ("x", "y", "z")]
        if bad:
            raise ProgramError(f"soft_float_on: floating_axes {bad} are not hole-frame axes x, y, z "
                               "(a turn about the peg axis is freed only by a yaw_probe step)")


@dataclass(frozen=True)
class SoftFloatOff:
    """Soft float off; ``follow_up`` first makes the command position follow the actual one."""

    kind: ClassVar[str] = "soft_float_off"
    follow_up: bool = True
    stage: int = 0
    remark: str = "soft float off"


@dataclass(frozen=True)
class Push:
    """Guarded push along ``direction`` (hole frame, unit; -Z_h) from ``start`` to ``target``.

    ``travel_mm`` = |target - start| is the travel limit; the push stops at contact
    (``stop_condition`` "contact": a contact signal must come before the travel limit, else the
    error branch runs) or at the travel limit ("travel": soft float absorbs the overtravel and
    a depth check follows). ``expected_stop`` is where the analysis puts the stable point
    (O_p, hole frame), within ``stop_tolerance_mm`` along Z_h.
    """

    kind: ClassVar[str] = "push"
    start: Pose
    target: Pose
    direction: Vec3
    force_cap_n: float
    speed_mm_s: float
    travel_mm: float
    stop_condition: Literal["contact", "travel"]
    expected_stop: Pose
    stop_tolerance_mm: float
    stage: int = 0
    remark: str = "push"


@dataclass(frozen=True)
class YawAlign:
    """Polygon pegs: rotate about the peg's own axis through ``poses`` (commanded, hole frame)
    while pushing, sweeping +-``sweep_deg`` in steps of ``step_deg`` and ending at the nominal
    yaw; the peg drops by about ``expected_drop_mm`` when the yaw error is gone."""

    kind: ClassVar[str] = "yaw_align"
    sweep_deg: float
    step_deg: float
    poses: tuple[Pose, ...]
    speed_deg_s: float
    force_cap_n: float
    expected_drop_mm: float
    stage: int = 0
    remark: str = "yaw align"


@dataclass(frozen=True)
class YawProbe:
    """Polygon pegs: measure the peg's yaw in the grip on the mouth's corners, then keep it.

    For each probe ``i`` (poses in the hole frame): move to ``above[i]`` at ``safe_speed_mm_s``,
    switch on soft float ``condition_number`` (x, y, z and the rotation about the peg's own axis
    Z_p free, the axis held), push along -Z_h toward ``targets[i]`` at ``speed_mm_s`` (force
    cap ``force_cap_n``), hold ``dwell_s`` while the peg's corner pushed into the mouth's corner
    turns the peg about its axis, make the command follow (FOLLOW UP) and read the turn the
    robot made about the tool's Z, end the soft float and move back to ``above[i]``.
    ``expected[i]`` is the stable point the analysis puts the push at; probe ``i``'s poses are
    turned by ``bias_deg[i]`` about the peg axis from its own reference yaw (the program's yaw for
    the +theta probe, its mirror image, minus that yaw, for the -theta one), so that the yaw error
    starts on the side of the corner's V steep enough to turn the peg (a corner that meets the
    mouth's corner askew, the triangle's, turns it one way only); the turn found is
    ``bias_deg[i]`` plus the turn read. The probes are mirror
    images through the tilt plane (tilt +theta and -theta): the turn each finds is the peg's
    yaw error plus a term of the cross-tilt error with opposite signs, so their mean is the yaw
    error alone (``reading`` "mean"). ``reading`` "largest": the turn of the larger magnitude
    is the yaw error instead (a V one of whose sides the cross-tilt leaves creeping: the probe
    that met its steep side turned to the yaw, the other crept or stayed; cspace.yaw decides).
    Every later commanded orientation is turned by that turn about the tool's Z (a tool
    offset), so the peg keeps the mouth's yaw."""

    kind: ClassVar[str] = "yaw_probe"
    above: tuple[Pose, ...]
    targets: tuple[Pose, ...]
    expected: tuple[Pose, ...]
    bias_deg: tuple[float, ...]
    condition_number: int
    speed_mm_s: float
    safe_speed_mm_s: float
    force_cap_n: float
    dwell_s: float
    stage: int = 1
    remark: str = "yaw probe"
    reading: Literal["mean", "largest"] = "mean"

    def __post_init__(self):
        if self.reading not in ("mean", "largest"):
            raise ProgramError(f"yaw_probe: reading {self.reading!r} is not 'mean' or 'largest'")


@dataclass(frozen=True)
class RotateBack:
    """Rotate back about the hole's ``axis`` in ``steps`` steps of ``delta_deg`` while the push
    is held (``hold_mm`` below the expected contact). ``poses[i]`` is the commanded pose after
    step i+1 (hole frame); ``expected[i]`` the pose the analysis expects the peg to reach."""

    kind: ClassVar[str] = "rotate_back"
    axis: TiltAxis
    steps: int
    delta_deg: float
    poses: tuple[Pose, ...]
    expected: tuple[Pose, ...]
    speed_deg_s: float
    force_cap_n: float
    hold_mm: float
    stage: int = 0
    remark: str = "rotate back"

    def __post_init__(self):
        tilt_axis_deg(self.axis)        # a TiltAxis, else ValueError (a loaded program: ProgramError)


@dataclass(frozen=True)
class DepthCheck:
    """Read the actual pose; fail (error branch) unless O_p is within ``tolerance_mm`` of
    ``expected`` along Z_h."""

    kind: ClassVar[str] = "depth_check"
    expected: Pose
    tolerance_mm: float
    stage: int = 0
    remark: str = "depth check"


@dataclass(frozen=True)
class Retract:
    """Linear move out of the hole to ``target``."""

    kind: ClassVar[str] = "retract"
    target: Pose
    speed_mm_s: float
    stage: int = 0
    remark: str = "retract"


Step = (Approach | Tilt | SlowDown | SoftFloatOn | SoftFloatOff | Push | YawAlign | YawProbe | RotateBack
        | DepthCheck | Retract)
STEP_TYPES: dict[str, type] = {c.kind: c for c in (Approach, Tilt, SlowDown, SoftFloatOn, SoftFloatOff, Push,
                                                    YawAlign, YawProbe, RotateBack, DepthCheck, Retract)}


@dataclass(frozen=True)
class ErrorBranch:
    """What happens when a stop condition fails: soft float off (with follow-up), retract along
    +Z_h by ``retract_mm`` at ``speed_mm_s`` (then to ``retract`` if given), show ``message``."""

    soft_float_off: bool
    retract_mm: float
    speed_mm_s: float
    message: str
    retract: Pose | None = None


@dataclass(frozen=True)
class Stage:
    """One insertion stage (one ARIE): peg layer ``peg_layer`` entering hole layer ``hole_layer``.
    ``expected_stop`` is the stable contact pose (hole frame); ``final`` the pose at the end of
    the stage (tilt removed)."""

    index: int
    peg_layer: int
    hole_layer: int
    description: str
    clearance_mm: float
    tilt_deg: float
    expected_stop: Pose
    final: Pose


@dataclass(frozen=True)
class AnalysisSummary:
    """What the configuration-space analysis concluded (all in hole frame, mm / deg)."""

    case: Literal["round", "convex_polygon", "stepped", "nonconvex_subspace"]
    convex: bool
    tilt_axis: TiltAxis
    tilt_deg: float
    friction: float
    capture_radius_mm: float
    stable_points: tuple[Pose, ...]
    subspace: str = "R3 (x, y, z), orientation fixed"
    notes: tuple[str, ...] = ()

    def __post_init__(self):
        tilt_axis_deg(self.tilt_axis)


@dataclass(frozen=True)
class Requirement:
    """What the program one back-end renders from this strategy needs on, or for, its controller:
    a paid ``option``, a ``software`` version, an offline ``tool`` or a ``setup`` step. Filled by
    :mod:`arie_cli.manifest` (each entry names the vendor document it was found in)."""

    target: str                         # back-end: "tp", "karel" or "urscript"
    file: str                           # the program file, e.g. "CRANKSHA.ls"
    vendor: str                         # "FANUC" or "Universal Robots"
    kind: Literal["option", "software", "tool", "setup"]
    item: str                           # the option or software, as the vendor names it
    needed_for: str                     # which instructions or step of the program need it
    source: str                         # where the name was found (web addresses, "; "-separated)


@dataclass(frozen=True)
class Strategy:
    """A complete insertion strategy. ``name`` is the program name (<= 8 chars, A-Z0-9_)."""

    name: str
    steps: tuple[Step, ...]
    stages: tuple[Stage, ...]
    error: ErrorBranch
    cell: Cell
    pair: PairFeatures
    analysis: AnalysisSummary
    comment: str = ""
    date: str = ""                      # yy-mm-dd hh:mm:ss written into headers; "" = fixed default
    options: DesignOptions | None = None  # what the strategy was designed for (None: not recorded)
    requires: tuple[Requirement, ...] = ()  # controller needs of every back-end's program
                                            # (arie_cli.manifest; the compiler fills it)

    # -- JSON -------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        """A JSON-ready dict: format name/version, units, and every field."""
        return {
            "format": FORMAT_NAME,
            "format_version": FORMAT_VERSION,
            "units": {"length": "mm", "angle": "deg", "speed": "mm/s", "angular_speed": "deg/s",
                      "force": "N"},
            "frames": {"pose": "peg frame O_p in the hole frame; Rot = Rz(R) Ry(P) Rx(W)",
                       "cell.hole_pose": "hole frame in the robot user frame"},
            "name": self.name,
            "comment": self.comment,
            "date": self.date,
            "analysis": _encode(self.analysis),
            "cell": _encode(self.cell),
            "stages": [_encode(s) for s in self.stages],
            "steps": [_encode(s) for s in self.steps],
            "error": _encode(self.error),
            "pair": self.pair.to_dict(),
            "options": _encode(self.options),
            "requires": [_encode(r) for r in self.requires],
        }

    def to_json(self) -> str:
        """Deterministic JSON text (sorted keys, 2-space indent, trailing newline)."""
        return json.dumps(self.to_dict(), indent=2, sort_keys=True, allow_nan=False) + "\n"

    @classmethod
    def from_dict(cls, d: dict, path: str | None = None) -> "Strategy":
        """Rebuild a Strategy from :meth:`to_dict` output. Raises ProgramError when malformed."""
        try:
            if d.get("format") != FORMAT_NAME:
                raise ProgramError(f"not an arie program (format {d.get('format')!r})", path)
            if d.get("format_version") != FORMAT_VERSION:
                raise ProgramError(f"unsupported format_version {d.get('format_version')!r} "
                                   f"(this arie reads {FORMAT_VERSION})", path)
            _check_finite(d, "")        # JSON NaN / Infinity / 1e999 anywhere: one line naming it
            steps = []
            for i, s in enumerate(d["steps"]):
                kind = s.get("kind")
                if kind not in STEP_TYPES:
                    raise ProgramError(f"steps[{i}]: unknown step kind {kind!r}", path)
                steps.append(_decode(STEP_TYPES[kind], s, f"steps[{i}]"))
            return cls(
                name=str(d["name"]),
                steps=tuple(steps),
                stages=tuple(_decode(Stage, s, f"stages[{i}]") for i, s in enumerate(d["stages"])),
                error=_decode(ErrorBranch, d["error"], "error"),
                cell=_decode(Cell, d["cell"], "cell"),
                pair=PairFeatures.from_dict(d["pair"]),
                analysis=_decode(AnalysisSummary, d["analysis"], "analysis"),
                comment=str(d.get("comment", "")),
                date=str(d.get("date", "")),
                options=_decode(DesignOptions | None, d.get("options")),
                requires=tuple(_decode(Requirement, r) for r in d.get("requires", ())),
            )
        except ProgramError:
            raise
        except _FieldError as e:        # a field's value is wrong: name the field, not the type
            raise ProgramError(str(e), path) from e
        except ArieError as e:          # an option out of its declared range
            raise ProgramError(f"malformed arie program: options: {e.problem}", path) from e
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise ProgramError(f"malformed arie program: {type(e).__name__}: {e}", path) from e

    @classmethod
    def from_json(cls, text: str, path: str | None = None) -> "Strategy":
        try:
            d = json.loads(text)
        except json.JSONDecodeError as e:
            raise ProgramError(f"not JSON: {e.msg} at line {e.lineno}", path) from e
        except ValueError as e:             # e.g. an integer of more digits than Python converts
            raise ProgramError(f"not a usable JSON program: {str(e).splitlines()[0]}", path) from e
        except RecursionError as e:
            raise ProgramError("not a usable JSON program: nested too deep", path) from e
        if not isinstance(d, dict):
            raise ProgramError("not an arie program (top level is not an object)", path)
        return cls.from_dict(d, path)

    # -- convenience ------------------------------------------------------------------------
    def steps_of(self, kind: type) -> list:
        """The steps of one type, in order."""
        return [s for s in self.steps if isinstance(s, kind)]


# --------------------------------------------------------------------------------------------
# Generic (de)serialisation of the dataclasses above
# --------------------------------------------------------------------------------------------
def _encode(obj: Any) -> Any:
    if isinstance(obj, PairFeatures):
        return obj.to_dict()
    if hasattr(obj, "__dataclass_fields__"):
        out = {}
        kind = getattr(type(obj), "kind", None)
        if isinstance(kind, str):
            out["kind"] = kind
        hints = _hints(type(obj))
        for f in fields(obj):
            v = getattr(obj, f.name)
            # a float field given an int (Pose(0, 0, 1)) is written as a float, so that a
            # decoded Strategy writes byte-identical JSON
            out[f.name] = float(v) if hints[f.name] is float and isinstance(v, int) else _encode(v)
        return out
    if isinstance(obj, tuple):
        return [_encode(v) for v in obj]
    return obj


_HINTS: dict[type, dict[str, Any]] = {}


def _hints(cls: type) -> dict[str, Any]:
    if cls not in _HINTS:
        _HINTS[cls] = typing.get_type_hints(cls)
    return _HINTS[cls]


class _FieldError(ValueError):
    """A loaded program's field holds a wrong value; the message starts with the field."""


def _check_finite(value: Any, where: str) -> None:
    """Every number of a loaded JSON document is finite (json reads NaN, Infinity, 1e999)."""
    if isinstance(value, float):
        if not math.isfinite(value):
            raise _FieldError(f"{where or 'the program'}: {value!r} is not a finite number")
    elif isinstance(value, dict):
        for k, v in value.items():
            _check_finite(v, f"{where}.{k}" if where else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_finite(v, f"{where}[{i}]")


def _must_be_positive(name: str) -> bool:
    """Speeds and force caps: a zero or negative one would stall or reverse the motion."""
    return name.endswith(("speed_mm_s", "speed_deg_s")) or name == "force_cap_n"


def _decode(hint: Any, value: Any, where: str = "") -> Any:
    origin = typing.get_origin(hint)
    at = f"{where}: " if where else ""
    if hint in (float,):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise _FieldError(f"{at}expected a number, got {value!r}")
        if not math.isfinite(value):
            raise _FieldError(f"{at}{value!r} is not a finite number")
        return float(value)
    if hint in (int,):
        if isinstance(value, bool) or not isinstance(value, int):
            raise _FieldError(f"{at}expected an integer, got {value!r}")
        return value
    if hint is TiltAxis:
        if not isinstance(value, str):
            raise _FieldError(f"{at}expected a tilt axis name, got {value!r}")
        try:
            tilt_axis_deg(value)
        except ValueError as e:
            raise _FieldError(f"{at}{e}") from e
        return value
    if hint in (str,):
        if not isinstance(value, str):
            raise _FieldError(f"{at}expected a string, got {value!r}")
        return value
    if hint in (bool,):
        if not isinstance(value, bool):
            raise _FieldError(f"{at}expected true/false, got {value!r}")
        return value
    if origin is Literal:
        if value not in typing.get_args(hint):
            raise _FieldError(f"{at}{value!r} is not one of {typing.get_args(hint)}")
        return value
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise _FieldError(f"{at}expected a list, got {value!r}")
        args = typing.get_args(hint)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_decode(args[0], v, f"{where}[{i}]") for i, v in enumerate(value))
        if len(args) != len(value):
            raise _FieldError(f"{at}expected {len(args)} values, got {len(value)}")
        return tuple(_decode(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, value)))
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = typing.get_args(hint)
        if value is None and type(None) in args:
            return None
        for a in args:
            if a is not type(None):
                return _decode(a, value, where)
    if isinstance(hint, type) and hasattr(hint, "__dataclass_fields__"):
        if not isinstance(value, dict):
            raise _FieldError(f"{at}expected an object for {hint.__name__}, got {value!r}")
        hints = _hints(hint)
        kw = {}
        for f in fields(hint):
            if f.name in value:
                sub = f"{where}.{f.name}" if where else f.name
                kw[f.name] = _decode(hints[f.name], value[f.name], sub)
                if (_must_be_positive(f.name) and isinstance(kw[f.name], float)
                        and not kw[f.name] > 0):
                    raise _FieldError(f"{sub}: {kw[f.name]:g} is not > 0 (speeds and force caps "
                                      "must be positive)")
        return hint(**kw)
    raise TypeError(f"cannot decode {hint!r}")


__all__ = ["FORMAT_NAME", "FORMAT_VERSION", "Pose", "Cell", "Approach", "Tilt", "SlowDown",
           "SoftFloatOn", "SoftFloatOff", "Push", "YawAlign", "YawProbe", "RotateBack", "DepthCheck", "Retract",
           "Step", "STEP_TYPES", "ErrorBranch", "Stage", "AnalysisSummary", "Requirement", "Strategy",
           "TiltAxis", "TILT_AXIS_PATTERN", "tilt_axis_deg", "tilt_axis_name", "tilt_rotation"]
