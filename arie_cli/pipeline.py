"""The ingest + features stage as two calls: :func:`load_pair` and :func:`features_json`.

``load_pair(peg, hole=None)`` reads one file holding both bodies (the body with a hole is the
hole part) or two files, recognises both parts and returns a :class:`PairFeatures` in mm with
the paper's frames. Every failure is an :class:`arie_cli.errors.ArieError` naming the file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from arie_cli.errors import ArieError, GeometryError, InputError, input_hint, set_input_hint
from arie_cli.features.hole import find_bore, hole_features
from arie_cli.features.model import Layer, PairFeatures, Section
from arie_cli.features.pair import pair_features
from arie_cli.features.peg import PEG_END_CHOICES, UNIFORM_REASONS, peg_features
from arie_cli.ingest import check_plausible_size, largest_extent_mm, read_meshes

__all__ = ["load_pair", "features_json", "units_hint", "PEG_END_CHOICES", "JSON_SCHEMA_VERSION"]

JSON_SCHEMA_VERSION = 1


# STL coordinates carry no unit. Parts read as mm (no --units) that all fit in a 10 mm cube
# are far more often inches read as mm (a 9.75 mm shaft becomes 0.38 mm) than micro parts:
# every error about such a pair says so (a compile would only say "infeasible at 45 deg").
INCH_HINT_MAX_EXTENT_MM = 10.0


def _read(path, units, say, stl_default_mm: list[float] | None = None):
    say(f"reading {path}")
    bodies = read_meshes(path, units=units)
    is_stl = Path(path).suffix.lower() == ".stl"
    check_plausible_size(bodies, path, units if is_stl else "mm")
    if is_stl and units is None and stl_default_mm is not None:
        stl_default_mm.append(largest_extent_mm(bodies))
    return bodies


def units_hint(extents_mm: list[float]) -> str | None:
    """The hint for STL parts read as mm by default (largest extents ``extents_mm``) that look
    like inches: None unless everything fits in INCH_HINT_MAX_EXTENT_MM."""
    if not extents_mm:
        return None
    ext = max(extents_mm)
    if ext >= INCH_HINT_MAX_EXTENT_MM:
        return None
    return f"(the parts are {ext:.3g} mm across: if the STL is in inches, pass --units inch)"


def load_pair(peg_path: str | Path, hole_path: str | Path | None = None, *,
              units: str | None = None, peg_end: str | None = None,
              progress: Callable[[str], None] | None = None) -> PairFeatures:
    """Recognise a peg and a hole.

    ``peg_path``: the peg's file, or a file with both bodies when ``hole_path`` is None.
    ``units``: ``mm`` (default), ``inch`` or ``m`` for STL files (STEP carries its own units).
    ``peg_end``: None (automatic: the smaller end layer; for a uniform peg the end facing the
    hole when both are in one file, else the -Z end) or one of ``-z +z -x +x -y +y`` (the end
    whose outward direction points most that way, input coordinates) or ``small``/``large``.
    ``progress``: called with short messages as the stages run.

    STL read as mm by default whose parts all fit in ``INCH_HINT_MAX_EXTENT_MM`` set the input
    hint (:func:`arie_cli.errors.set_input_hint`): every error about this pair -- raised here,
    or later by the analysis (``cli.main`` appends it) -- suggests ``--units inch``.
    """
    set_input_hint(None)
    extents: list[float] = []
    try:
        return _load_pair(peg_path, hole_path, units=units, peg_end=peg_end, progress=progress,
                          extents=extents)
    except ArieError as e:
        hint = input_hint()
        if hint and hint not in e.problem:
            raise type(e)(f"{e.problem} {hint}", e.path) from e
        raise


def _load_pair(peg_path, hole_path, *, units, peg_end, progress, extents: list[float]) -> PairFeatures:
    say = progress or (lambda _msg: None)

    def read(path):
        bodies = _read(path, units, say, extents)
        set_input_hint(units_hint(extents))
        return bodies

    if peg_end is not None and peg_end not in PEG_END_CHOICES:
        raise InputError(f"unknown --peg-end {peg_end!r} (expected one of "
                         f"{', '.join(PEG_END_CHOICES)})", peg_path)
    notes: list[str] = []
    if hole_path is None:
        bodies = read(peg_path)
        if len(bodies) == 1:
            raise InputError("holds one body only: give the hole file as well, or put the peg "
                             "and the hole in one file", peg_path)
        if len(bodies) > 2:
            raise GeometryError(f"holds {len(bodies)} bodies; expected two (a peg and a hole)",
                                peg_path)
        say("finding the hole part")
        bores = [find_bore(b) for b in bodies]
        holed = [i for i, b in enumerate(bores) if b is not None]
        if not holed:
            raise GeometryError("no hole found in either body", peg_path)
        if len(holed) == 2:
            holed = _which_takes_the_other(bores)
            if len(holed) != 1:
                raise GeometryError("both bodies have a hole: cannot tell the peg from the hole",
                                    peg_path)
        h = holed[0]
        hole_body, peg_body, bore = bodies[h], bodies[1 - h], bores[h]
        say("recognising the hole")
        hole = hole_features(hole_body, toward=peg_body.vertices.mean(axis=0), notes=notes,
                             bore=bore)
        say("recognising the peg")
        toward = np.asarray(hole.mouth_center_mm)
        peg = peg_features(peg_body, peg_end=peg_end, toward=toward, notes=notes)
    else:
        peg_bodies = read(peg_path)
        hole_bodies = read(hole_path)
        for path, bs, what in ((peg_path, peg_bodies, "peg"), (hole_path, hole_bodies, "hole")):
            if len(bs) != 1:
                raise GeometryError(f"holds {len(bs)} bodies; expected one {what}", path)
        say("recognising the hole")
        bore = find_bore(hole_bodies[0])
        if bore is None:
            hint = ""
            if find_bore(peg_bodies[0]) is not None:
                hint = f" (but {peg_path} has one: give the peg first, then the hole)"
            raise GeometryError("no hole found in the hole part" + hint, hole_path)
        hole = hole_features(hole_bodies[0], notes=notes, bore=bore)
        say("recognising the peg")
        peg_body, toward = peg_bodies[0], None
        peg = peg_features(peg_body, peg_end=peg_end, notes=notes)
    try:
        return pair_features(peg, hole, notes=notes, peg_path=str(peg_path))
    except GeometryError as first:
        # a uniform peg with a chiral section (an L, an irregular triangle) fits a through
        # mouth only one way up: try the other end before calling it interference
        if peg_end is not None or not any(n.startswith("peg insertion end: " + r)
                                          for n in notes for r in UNIFORM_REASONS):
            raise
        notes = [n for n in notes if not n.startswith("peg insertion end:")]
        peg2 = peg_features(peg_body, peg_end=None, toward=toward, notes=notes, other_end=True)
        try:
            return pair_features(peg2, hole, notes=notes, peg_path=str(peg_path))
        except GeometryError:
            raise first from None


def _which_takes_the_other(bores) -> list[int]:
    """Both bodies have a bore (a tube peg and its hole part): the hole part is the one whose
    mouth is larger than the other body's smallest outer section."""
    from shapely.geometry import Polygon

    from arie_cli.features.slicing import polygons_of

    def smallest_outer(b) -> float:
        areas = [Polygon(polygons_of(iv.geom)[0].exterior).area
                 for iv in b.profile.intervals() if polygons_of(iv.geom)]
        return min(areas) if areas else float("inf")

    return [i for i in (0, 1) if bores[i].mouth_area() > smallest_outer(bores[1 - i])]


# --- JSON ---------------------------------------------------------------------------------

def _r(x: float | None, nd: int = 6):
    if x is None:
        return None
    v = round(float(x), nd)
    return 0.0 if v == 0 else v


def _vec(v, nd: int = 6) -> list[float]:
    return [_r(c, nd) for c in v]


def _outline(points, nd: int = 6) -> list[list[float]]:
    """``[_vec(p, nd) for p in points]`` in one pass over Python floats (an outline of a fine
    mesh has 10^4 points; numpy scalars made it 0.09 s of an analysis)."""
    if not len(points):
        return []
    flat = np.asarray(points, dtype=np.float64).reshape(-1, 2).reshape(-1).tolist()
    # round(c, nd) + 0.0 is _r's value: adding 0.0 turns -0.0 into 0.0 and leaves the rest
    rounded = iter([round(c, nd) + 0.0 for c in flat])
    return list(map(list, zip(rounded, rounded)))


def _section_json(sec: Section) -> dict:
    rnd = sec.kind == "round"
    return {
        "kind": sec.kind,
        "diameter_mm": _r(sec.diameter_mm) if rnd else None,
        "vertices": None if rnd else sec.vertices,
        "circumradius_mm": _r(sec.diameter_mm / 2.0) if rnd else _r(sec.circumradius_mm),
        "inradius_mm": _r(sec.diameter_mm / 2.0) if rnd else _r(sec.inradius_mm),
        "outline_mm": _outline(sec.outline),
    }


def _layer_json(layer: Layer) -> dict:
    d = _section_json(layer.section)
    d.update({"length_mm": _r(layer.length_mm), "z_start_mm": _r(layer.z_start_mm),
              "z_end_mm": _r(layer.z_end_mm)})
    return d


def features_json(pair: PairFeatures) -> dict:
    """The analysis document (see README, ``arie analyze``): plain JSON types, floats rounded to
    1e-6 mm (unit vectors to 1e-9), axis/insertion_end_mm/mouth_center_mm in input coordinates."""
    peg, hole = pair.peg, pair.hole
    hole_sec = _section_json(hole.section)
    hole_doc = {
        "kind": hole.kind,
        "diameter_mm": hole_sec["diameter_mm"],
        "vertices": hole_sec["vertices"],
        "circumradius_mm": hole_sec["circumradius_mm"],
        "inradius_mm": hole_sec["inradius_mm"],
        "outline_mm": hole_sec["outline_mm"],
        "depth_mm": _r(hole.depth_mm),
        "through": bool(hole.through),
        "chamfer_mm": _r(hole.chamfer_mm),
        "chamfer_depth_mm": _r(hole.chamfer.depth_mm if hole.chamfer else 0.0),
        "layers": [_layer_json(l) for l in hole.layers],
        "top_outline_mm": _outline(hole.top_outline),
        "axis": _vec(hole.axis, 9),
        "mouth_center_mm": _vec(hole.mouth_center_mm),
        "source": hole.source,
    }
    peg_doc = {
        "kind": peg.kind,
        "layers": [_layer_json(l) for l in peg.layers],
        "length_mm": _r(peg.length_mm),
        "axis": _vec(peg.axis, 9),
        "insertion_end_mm": _vec(peg.insertion_end_mm),
        "source": peg.source,
    }
    return {
        "schema_version": JSON_SCHEMA_VERSION,
        "units": "mm",
        "peg": peg_doc,
        "hole": hole_doc,
        "pair": {"convex": bool(pair.convex), "clearance_mm": _r(pair.clearance_mm),
                 "chord_error_mm": _r(max(peg.chord_mm, hole.chord_mm)),
                 "best_yaw_deg": _r(pair.best_yaw_deg), "notes": list(pair.notes)},
    }
