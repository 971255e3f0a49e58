"""JSON program back-end: the Strategy IR as a versioned JSON document, and its JSON Schema.

The document is :meth:`arie_cli.ir.Strategy.to_json` (format name, format_version, units, the
analysis summary, the cell, stages, steps, error branch and the PairFeatures geometry). The
schema shipped in ``arie_cli/schemas/program.schema.json`` is generated from the IR dataclasses
by :func:`build_schema` (a test keeps the shipped file equal to it) and printed by
``arie schema``. :func:`read_program` validates and rebuilds a Strategy (lossless).
"""

from __future__ import annotations

import json
import typing
from dataclasses import MISSING, fields
from pathlib import Path
from typing import Literal

from arie_cli import ir
from arie_cli.errors import ProgramError
from arie_cli.options import DesignOptions

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "program.schema.json"
SCHEMA_ID = "https://arie.invalid/schemas/program.schema.json"


def emit_json(strategy: ir.Strategy, date: str | None = None) -> str:
    """The JSON program text (deterministic; ``date`` overrides the strategy's header date)."""
    if date is not None and date != strategy.date:
        import dataclasses

        strategy = dataclasses.replace(strategy, date=date)
    return strategy.to_json()


# --------------------------------------------------------------------------------------------
# Schema
# --------------------------------------------------------------------------------------------
_UNITS = {"_mm": "mm", "_deg": "deg", "_mm_s": "mm/s", "_deg_s": "deg/s", "_n": "N"}


def _unit(name: str) -> str | None:
    for suffix in ("_mm_s", "_deg_s", "_mm", "_deg", "_n"):
        if name.endswith(suffix):
            return _UNITS[suffix]
    return None


def _type_schema(hint) -> dict:
    origin = typing.get_origin(hint)
    if hint is float:
        return {"type": "number"}
    if hint is int:
        return {"type": "integer"}
    if hint is ir.TiltAxis:
        return {"type": "string", "pattern": ir.TILT_AXIS_PATTERN}
    if hint is str:
        return {"type": "string"}
    if hint is bool:
        return {"type": "boolean"}
    if origin is Literal:
        return {"enum": list(typing.get_args(hint))}
    if origin is tuple:
        args = typing.get_args(hint)
        if len(args) == 2 and args[1] is Ellipsis:
            return {"type": "array", "items": _type_schema(args[0])}
        return {"type": "array", "prefixItems": [_type_schema(a) for a in args], "items": False,
                "minItems": len(args)}
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        alts = [_type_schema(a) for a in args]
        if type(None) in typing.get_args(hint):
            alts.append({"type": "null"})
        return alts[0] if len(alts) == 1 else {"anyOf": alts}
    if isinstance(hint, type) and hasattr(hint, "__dataclass_fields__"):
        return {"$ref": f"#/$defs/{hint.__name__}"}
    raise TypeError(f"no schema for {hint!r}")


def _object_schema(cls: type) -> dict:
    hints = typing.get_type_hints(cls)
    props: dict = {}
    required: list[str] = []
    kind = getattr(cls, "kind", None)
    if isinstance(kind, str):
        props["kind"] = {"const": kind}
        required.append("kind")
    for f in fields(cls):
        s = dict(_type_schema(hints[f.name]))
        unit = _unit(f.name)
        if unit:
            s["description"] = f"unit: {unit}"
        props[f.name] = s
        if f.default is MISSING and f.default_factory is MISSING:  # type: ignore[misc]
            required.append(f.name)
    doc = (cls.__doc__ or "").strip().split("\n\n")[0]
    return {"type": "object", "description": " ".join(doc.split()), "properties": props,
            "required": required, "additionalProperties": False}


def build_schema() -> dict:
    """The JSON Schema (draft 2020-12) of a JSON program, derived from the IR dataclasses."""
    defs = {c.__name__: _object_schema(c) for c in
            (ir.Pose, ir.Cell, ir.Stage, ir.ErrorBranch, ir.AnalysisSummary, DesignOptions, ir.Requirement,
             *ir.STEP_TYPES.values())}
    step_refs = [{"$ref": f"#/$defs/{c.__name__}"} for c in ir.STEP_TYPES.values()]
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "title": "arie program",
        "description": "An ARIE insertion strategy (arie compile --targets json). Poses: the peg frame "
                       "O_p in the hole frame, mm, fixed-axis X-Y-Z angles W,P,R in deg "
                       "(Rot = Rz(R) Ry(P) Rx(W)). cell.hole_pose: the hole frame in the robot user frame.",
        "type": "object",
        "properties": {
            "format": {"const": ir.FORMAT_NAME},
            "format_version": {"const": ir.FORMAT_VERSION},
            "units": {"type": "object",
                      "properties": {"length": {"const": "mm"}, "angle": {"const": "deg"},
                                     "speed": {"const": "mm/s"}, "angular_speed": {"const": "deg/s"},
                                     "force": {"const": "N"}},
                      "required": ["length", "angle", "speed", "angular_speed", "force"],
                      "additionalProperties": False},
            "frames": {"type": "object", "additionalProperties": {"type": "string"}},
            "name": {"type": "string", "pattern": "^[A-Z_][A-Z0-9_]{0,7}$"},
            "comment": {"type": "string"},
            "date": {"type": "string"},
            "analysis": {"$ref": "#/$defs/AnalysisSummary"},
            "cell": {"$ref": "#/$defs/Cell"},
            "stages": {"type": "array", "items": {"$ref": "#/$defs/Stage"}, "minItems": 1},
            "steps": {"type": "array", "items": {"oneOf": step_refs}, "minItems": 1},
            "error": {"$ref": "#/$defs/ErrorBranch"},
            "pair": {"$ref": "#/$defs/PairFeatures"},
            "options": {"anyOf": [{"$ref": "#/$defs/DesignOptions"}, {"type": "null"}],
                        "description": "the design options the strategy was made for (null: not recorded)"},
            "requires": {"type": "array", "items": {"$ref": "#/$defs/Requirement"},
                         "description": "controller options, software and tools each back-end's program "
                                        "needs, with the source of each name (arie_cli.manifest)"},
        },
        "required": ["format", "format_version", "units", "name", "analysis", "cell", "stages", "steps",
                     "error", "pair"],
        "additionalProperties": False,
        "$defs": {**defs, **_feature_defs()},
    }


def _feature_defs() -> dict:
    num = {"type": "number"}
    point2 = {"type": "array", "items": num, "minItems": 2, "maxItems": 2}
    point3 = {"type": "array", "items": num, "minItems": 3, "maxItems": 3}
    matrix = {"type": "array", "items": {"type": "array", "items": num, "minItems": 4, "maxItems": 4},
              "minItems": 4, "maxItems": 4}
    kind = {"enum": ["round", "convex_polygon", "nonconvex"]}
    nnum = {"type": ["number", "null"]}
    return {
        "Section": {"type": "object", "description": "A cross-section (mm, part frame XY).",
                    "properties": {"kind": kind, "diameter_mm": nnum, "vertices": {"type": ["integer", "null"]},
                                   "circumradius_mm": nnum, "inradius_mm": nnum,
                                   "outline": {"type": "array", "items": point2}, "center_mm": point2},
                    "required": ["kind"]},
        "Layer": {"type": "object", "description": "A run of constant section (mm).",
                  "properties": {"section": {"$ref": "#/$defs/Section"}, "z_start_mm": num, "z_end_mm": num,
                                 "length_mm": num},
                  "required": ["section", "z_start_mm", "z_end_mm"]},
        "PegFeatures": {"type": "object", "description": "The peg in its own frame (mm).",
                        "properties": {"kind": kind, "layers": {"type": "array", "items": {"$ref": "#/$defs/Layer"},
                                                                "minItems": 1},
                                       "axis": point3, "insertion_end_mm": point3, "to_frame": matrix,
                                       "source": {"type": "string"}},
                        "required": ["kind", "layers", "axis", "insertion_end_mm", "to_frame"]},
        "HoleFeatures": {"type": "object", "description": "The hole in its own frame (mm).",
                         "properties": {"kind": kind, "section": {"$ref": "#/$defs/Section"},
                                        "layers": {"type": "array", "items": {"$ref": "#/$defs/Layer"}},
                                        "depth_mm": num, "through": {"type": "boolean"},
                                        "chamfer": {"anyOf": [{"type": "null"}, {
                                            "type": "object", "properties": {"width_mm": num, "depth_mm": num},
                                            "required": ["width_mm", "depth_mm"]}]},
                                        "top_outline": {"type": "array", "items": point2},
                                        "axis": point3, "mouth_center_mm": point3, "to_frame": matrix,
                                        "source": {"type": "string"}},
                         "required": ["kind", "section", "layers", "depth_mm", "through", "chamfer", "top_outline",
                                      "axis", "mouth_center_mm", "to_frame"]},
        "PairFeatures": {"type": "object", "description": "Peg and hole features (what the simulator rebuilds).",
                         "properties": {"peg": {"$ref": "#/$defs/PegFeatures"},
                                        "hole": {"$ref": "#/$defs/HoleFeatures"},
                                        "convex": {"type": "boolean"}, "clearance_mm": num,
                                        "notes": {"type": "array", "items": {"type": "string"}},
                                        "best_yaw_deg": num},
                         "required": ["peg", "hole", "convex", "clearance_mm"]},
    }


def schema_text() -> str:
    """The shipped schema file's text."""
    return SCHEMA_PATH.read_text(encoding="utf-8")


def load_schema() -> dict:
    return json.loads(schema_text())


def validate_program(doc: dict, path: str | None = None) -> None:
    """Raise ProgramError naming the first schema violation of ``doc``."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(load_schema())
    errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        where = "/".join(str(p) for p in e.absolute_path) or "(top level)"
        raise ProgramError(f"not a valid arie program at {where}: {e.message[:200]}", path)


def read_program(text: str, path: str | None = None) -> ir.Strategy:
    """Validate a JSON program against the schema and rebuild its Strategy."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise ProgramError(f"not JSON: {e.msg} at line {e.lineno}", path) from e
    if not isinstance(doc, dict):
        raise ProgramError("not an arie program (top level is not an object)", path)
    if doc.get("format") != ir.FORMAT_NAME or doc.get("format_version") != ir.FORMAT_VERSION:
        return ir.Strategy.from_dict(doc, path)   # raises the precise format/version error
    validate_program(doc, path)
    return ir.Strategy.from_dict(doc, path)


def write_schema_file() -> None:  # pragma: no cover - maintenance helper
    """Regenerate the shipped schema (run after changing the IR): python -m arie_cli.backends.json_program"""
    SCHEMA_PATH.write_text(json.dumps(build_schema(), indent=2, sort_keys=True) + "\n", encoding="utf-8")


if __name__ == "__main__":  # pragma: no cover
    write_schema_file()
