"""The cell file (``--cell cell.toml``): robot-cell parameters of a compiled program.

Flat keys named like :class:`arie_cli.ir.Cell` fields (units in the names) plus a
``[hole_pose]`` table. Every key is optional; the defaults are the ``Cell`` defaults and are
documented in README.md ("arie compile and the cell file"). Unknown keys, wrong types and
out-of-range values are one-line InputErrors naming the file and the key.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

from arie_cli import ir, tolerances as tol
from arie_cli.errors import InputError

_POSE_KEYS = ("x_mm", "y_mm", "z_mm", "w_deg", "p_deg", "r_deg")
_CONFIG = re.compile(r"^[NF] [UD] [TB], -?\d+, -?\d+, -?\d+$")
_NAME = re.compile(r"^[A-Z_][A-Z0-9_]{0,7}$")

# (min, max) for numeric keys; None = unbounded on that side
_RANGES: dict[str, tuple[float | None, float | None]] = {
    "user_frame": (0, tol.TP_MAX_UFRAME), "tool_frame": (1, tol.TP_MAX_UTOOL), "group": (1, 5),
    "approach_height_mm": (1.0, 2000.0), "safe_distance_mm": (tol.SAFE_DISTANCE_MIN_MM, 500.0),
    "approach_speed_mm_s": (1.0, 2000.0), "safe_speed_mm_s": (1.0, 2000.0), "push_speed_mm_s": (0.1, 2000.0),
    "rotate_speed_deg_s": (0.1, 360.0), "retract_speed_mm_s": (1.0, 2000.0), "force_cap_n": (0.1, 10000.0),
    "softfloat_condition": (1, 10), "softfloat_yaw_condition": (1, 10), "tool_z_along_j6": (-1, 1),
    "contact_di": (0, 9999), "register_first": (1, tol.TP_MAX_REGISTER),
    "register_last": (1, tol.TP_MAX_REGISTER), "pr_first": (1, tol.TP_MAX_POSITION_REGISTER),
    "pr_last": (1, tol.TP_MAX_POSITION_REGISTER), "label_first": (1, tol.TP_MAX_LABEL),
    "label_last": (1, tol.TP_MAX_LABEL), "depth_tolerance_mm": (0.001, 100.0), "error_retract_mm": (1.0, 1000.0),
}


def cell_from_dict(d: dict, path: str | Path | None = None) -> ir.Cell:
    """Validate a parsed cell table and build the Cell."""
    fields = {f.name: f for f in dataclasses.fields(ir.Cell)}
    kw: dict = {}
    for key, value in d.items():
        if key not in fields:
            raise InputError(f"unknown cell key {key!r} (known: {', '.join(sorted(fields))})", path)
        default = getattr(ir.Cell(), key)
        if key == "hole_pose":
            if not isinstance(value, dict):
                raise InputError("hole_pose must be a table with x_mm, y_mm, z_mm, w_deg, p_deg, r_deg", path)
            bad = sorted(set(value) - set(_POSE_KEYS))
            if bad:
                raise InputError(f"unknown hole_pose key {bad[0]!r} (known: {', '.join(_POSE_KEYS)})", path)
            vals = {}
            for k, v in value.items():
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise InputError(f"hole_pose.{k} must be a finite number, got {v!r}", path)
                vals[k] = float(v)
            kw[key] = ir.Pose(**vals)
            continue
        if isinstance(default, bool) or isinstance(value, bool):
            raise InputError(f"cell key {key} must be a {type(default).__name__}, got {value!r}", path)
        if isinstance(default, int):
            if not isinstance(value, int):
                raise InputError(f"cell key {key} must be an integer, got {value!r}", path)
        elif isinstance(default, float):
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise InputError(f"cell key {key} must be a number, got {value!r}", path)
            value = float(value)
        elif isinstance(default, str):
            if not isinstance(value, str):
                raise InputError(f"cell key {key} must be a string, got {value!r}", path)
        if key in _RANGES:
            lo, hi = _RANGES[key]
            if (lo is not None and value < lo) or (hi is not None and value > hi):
                raise InputError(f"cell key {key} = {value!r} is outside {lo}..{hi}", path)
        if key == "config" and not _CONFIG.match(value):
            raise InputError(f"cell key config {value!r} is not like 'N U T, 0, 0, 0'", path)
        if key == "release_program" and value and not _NAME.match(value):
            raise InputError(f"cell key release_program {value!r} is not a TP program name "
                             f"(A-Z0-9_, at most 8, not starting with a digit)", path)
        kw[key] = value
    cell = ir.Cell(**kw)
    for what in ("register", "pr", "label"):
        first, last = getattr(cell, f"{what}_first"), getattr(cell, f"{what}_last")
        if first > last:
            raise InputError(f"cell: {what}_first {first} is after {what}_last {last}", path)
    if cell.register_last - cell.register_first + 1 < 3:
        raise InputError("cell: the register range must hold at least 3 registers", path)
    if cell.label_last - cell.label_first + 1 < 1 or cell.pr_last - cell.pr_first + 1 < 1:
        raise InputError("cell: the label and position-register ranges must hold at least 1 entry", path)
    if cell.tool_z_along_j6 not in (-1, 1):
        raise InputError(f"cell: tool_z_along_j6 must be -1 or +1, not {cell.tool_z_along_j6}", path)
    return cell


def load_cell(path: str | Path | None) -> ir.Cell:
    """Read a cell TOML file (None: the default cell)."""
    if path is None:
        return ir.Cell()
    import tomllib

    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as e:
        raise InputError(f"cannot read cell file: {e.strerror or e}", p) from e
    try:
        d = tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise InputError("cell file is not UTF-8 text", p) from e
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"not valid TOML: {str(e).splitlines()[0]}", p) from e
    return cell_from_dict(d, p)


def default_cell_toml() -> str:
    """A cell file with every key at its default (documentation and tests)."""
    c = ir.Cell()
    lines = ["# arie cell file: every key with its default"]
    for f in dataclasses.fields(ir.Cell):
        if f.name == "hole_pose":
            continue
        v = getattr(c, f.name)
        lines.append(f'{f.name} = "{v}"' if isinstance(v, str) else f"{f.name} = {v}")
    lines.append("")
    lines.append("[hole_pose]  # the hole frame in the user frame (mm, deg; Rz(R) Ry(P) Rx(W))")
    for k in _POSE_KEYS:
        lines.append(f"{k} = {getattr(c.hole_pose, k)}")
    return "\n".join(lines) + "\n"
