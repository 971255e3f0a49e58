"""Pair features: convexity and clearance of the peg's insertion layer in the hole's mouth.

Clearance (mm), peg and hole coaxial:

* round in round: diametral, D - d;
* round peg in a polygon / non-convex bore: 2 (distance from the axis to the bore's outline - r);
* polygon peg in a round bore: 2 (R - circumradius);
* polygon peg in a polygon / non-convex bore: 2 x the smallest gap between the outlines at the
  best yaw of the peg about its axis (searched over a full turn, then refined).

A peg that cannot enter (clearance <= 0 at every yaw) is a :class:`GeometryError` "interference".
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from shapely.geometry import Point, Polygon
from shapely import affinity

from arie_cli import tolerances as tol
from arie_cli.errors import GeometryError
from arie_cli.features.guard import names_file
from arie_cli.features.layers import start_at_x
from arie_cli.features.model import HoleFeatures, PairFeatures, PegFeatures, Section


def describe(sec: Section) -> str:
    """Short human description of a section ("round d 9.750 mm", "4-gon R 5.000 mm")."""
    if sec.kind == "round":
        return f"round d {sec.diameter_mm:.4f} mm"
    if sec.kind == "convex_polygon":
        return f"{sec.vertices}-gon circumradius {sec.circumradius_mm:.4f} mm"
    return f"non-convex, circumradius {sec.circumradius_mm:.4f} mm"


def _gap_convex(peg_pts: np.ndarray, hole_ring: np.ndarray, yaws: np.ndarray) -> np.ndarray:
    """Smallest signed gap (mm, > 0 inside) of rotated peg corners to a convex CCW hole ring."""
    a = hole_ring
    b = np.roll(hole_ring, -1, axis=0)
    e = b - a
    n = np.stack([e[:, 1], -e[:, 0]], axis=1) / np.linalg.norm(e, axis=1)[:, None]  # outward
    h = (n * a).sum(axis=1)                                                         # (s,)
    c, s = np.cos(yaws), np.sin(yaws)
    px = c[:, None] * peg_pts[None, :, 0] - s[:, None] * peg_pts[None, :, 1]
    py = s[:, None] * peg_pts[None, :, 0] + c[:, None] * peg_pts[None, :, 1]
    proj = px[:, :, None] * n[None, None, :, 0] + py[:, :, None] * n[None, None, :, 1]
    return (h[None, None, :] - proj).min(axis=(1, 2))


def _gap_general(peg: Polygon, hole: Polygon, yaw: float) -> float:
    p = affinity.rotate(peg, yaw, origin=(0, 0), use_radians=True)
    if hole.contains(p):
        return float(hole.exterior.distance(p))
    return -float(p.difference(hole).area) - 1e-9


def _gaps_general(peg_pts: np.ndarray, peg: Polygon, hole: Polygon, yaws: np.ndarray, f) -> np.ndarray:
    """``f`` (:func:`_gap_general`) at every yaw, evaluated in full only where it can matter.

    Where the peg fits at some yaw (a gap >= 0), only the fitting yaws decide the maximum and the
    ties within 1e-7 of it; every other yaw has f < -1e-9. A yaw can fit only if every peg vertex
    is in the mouth -- tested for all yaws at once (numpy rotation, one vectorised point-in-polygon
    against the mouth grown by 1e-9 mm, so rounding cannot drop a fitting yaw). The rest get
    -inf when the fitting yaws give a gap of at least 1e-7; otherwise (no fit, or a fit too
    tight to separate from the misses) every yaw is evaluated, as before. A non-convex mouth
    took 4,873 shapely differences (0.8 s of the keyed shaft's compile) before.
    """
    import shapely

    c, s = np.cos(yaws), np.sin(yaws)
    grown = hole.buffer(1e-9)
    shapely.prepare(grown)
    # outermost vertices first: most yaws are ruled out by the first few
    order = np.argsort(-np.hypot(peg_pts[:, 0], peg_pts[:, 1]), kind="stable")
    cand = np.arange(len(yaws))
    for k in range(0, len(order), 8):
        if not len(cand):
            break
        v = peg_pts[order[k:k + 8]]
        cc, ss = c[cand, None], s[cand, None]
        px = cc * v[None, :, 0] - ss * v[None, :, 1]
        py = ss * v[None, :, 0] + cc * v[None, :, 1]
        cand = cand[shapely.intersects_xy(grown, px.ravel(), py.ravel()).reshape(px.shape).all(axis=1)]
    gaps = np.full(len(yaws), -np.inf)
    if len(cand):
        gaps[cand] = [f(y) for y in yaws[cand]]
        if gaps[cand].max() >= 1e-7:
            return gaps
    return np.array([f(y) for y in yaws])


def _side_alignments(peg: np.ndarray, hole: np.ndarray, limit: int = 64) -> np.ndarray:
    """Yaws (rad, in [0, 2 pi)) turning a side of ``peg`` (k, 2) parallel to a side of
    ``hole`` (both CCW rings; only the ``limit`` longest sides of each are used)."""
    def angles(ring):
        e = np.roll(ring, -1, axis=0) - ring
        ln = np.linalg.norm(e, axis=1)
        keep = np.argsort(-ln, kind="stable")[:limit]
        return np.arctan2(e[keep, 1], e[keep, 0])

    a = np.sort(np.round(np.mod((angles(hole)[None, :] - angles(peg)[:, None]).ravel(), 2.0 * math.pi), 12))
    return a[np.r_[True, a[1:] != a[:-1]]] if len(a) else a      # np.unique, without numpy.ma


def section_clearance(peg: Section, hole: Section) -> tuple[float, float]:
    """(clearance_mm, best_yaw_deg) of peg section in hole section, coaxial. See module doc."""
    if peg.kind == "round" and hole.kind == "round":
        return hole.diameter_mm - peg.diameter_mm, 0.0
    if peg.kind == "round":
        ring = Polygon(hole.outline)
        return 2.0 * (ring.exterior.distance(Point(0, 0)) - peg.diameter_mm / 2.0), 0.0
    if hole.kind == "round":
        return 2.0 * (hole.diameter_mm / 2.0 - peg.circumradius_mm), 0.0
    pegp = np.asarray(peg.outline, dtype=np.float64)
    holep = np.asarray(hole.outline, dtype=np.float64)
    # samples over a full turn plus every yaw that makes a peg side parallel to a bore side
    # (the best fit of straight-sided outlines is usually there, in a window narrower than
    # any affordable sampling step)
    yaws = np.concatenate([np.linspace(0.0, 2.0 * math.pi, tol.CLEARANCE_YAW_SAMPLES,
                                       endpoint=False), _side_alignments(pegp, holep)])
    if hole.kind == "convex_polygon":
        def f(y):
            return float(_gap_convex(pegp, holep, np.array([y]))[0])
        gaps = _gap_convex(pegp, holep, yaws)
    else:
        pp, hp = Polygon(pegp), Polygon(holep)

        def f(y):
            return _gap_general(pp, hp, y)
        gaps = _gaps_general(pegp, pp, hp, yaws, f)
    # of equal maxima (symmetric shapes) take the yaw nearest 0
    wrapped = np.abs((yaws + math.pi) % (2.0 * math.pi) - math.pi)
    best_gap = float(gaps.max())
    cand = np.nonzero(gaps >= best_gap - 1e-7)[0]
    i = int(cand[np.argmin(wrapped[cand])])
    step = 2 * math.pi / tol.CLEARANCE_YAW_SAMPLES
    lo, hi = yaws[i] - step, yaws[i] + step
    g = (math.sqrt(5) - 1) / 2
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = f(x1), f(x2)
    for _ in range(60):
        if f1 > f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = f(x1)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = f(x2)
    best_y, best = (x1, f1) if f1 > f2 else (x2, f2)
    if gaps[i] > best:
        best_y, best = yaws[i], float(gaps[i])
    yaw_deg = round((math.degrees(best_y) + 180.0) % 360.0 - 180.0, 6)
    return 2.0 * best, 0.0 if yaw_deg == 0 else yaw_deg


def yaw_peg_frame(peg: PegFeatures, yaw_deg: float) -> PegFeatures:
    """The same peg with its frame turned about Z_p: coordinates in the new frame are the old
    ones rotated by ``yaw_deg`` (CCW) -- outlines, section centres and ``to_frame``."""
    a = math.radians(yaw_deg)
    c, s = math.cos(a), math.sin(a)
    rot = np.array([[c, -s], [s, c]])

    def turn(p):
        q = rot @ np.asarray(p, dtype=np.float64)
        return (float(q[0]), float(q[1]))

    layers = []
    for layer in peg.layers:
        sec = layer.section
        ring = np.array([turn(p) for p in sec.outline]).reshape(-1, 2)
        outline = tuple(map(tuple, start_at_x(ring).tolist())) if len(ring) else ()
        sec = replace(sec, outline=outline, center_mm=turn(sec.center_mm))
        layers.append(replace(layer, section=sec))
    m = np.asarray(peg.to_frame, dtype=np.float64)
    rz = np.eye(4)
    rz[:2, :2] = rot
    m = rz @ m
    return replace(peg, layers=tuple(layers),
                   to_frame=tuple(tuple(float(x) for x in row) for row in m))


def _peg_source(peg, *_args, peg_path=None, **_kwargs):
    return peg_path or peg.source


@names_file(_peg_source)
def pair_features(peg: PegFeatures, hole: HoleFeatures, *, notes: list[str] | None = None,
                  peg_path: str | None = None) -> PairFeatures:
    """Combine peg and hole; raise :class:`GeometryError` on interference (naming the peg)."""
    notes = [] if notes is None else list(notes)
    ins = peg.layers[0].section
    clearance, yaw = section_clearance(ins, hole.section)
    if not clearance > 0.0:
        raise GeometryError(
            f"interference: the peg's insertion layer ({describe(ins)}) cannot enter the hole's "
            f"mouth ({describe(hole.section)}); clearance {clearance:+.4f} mm",
            peg_path or peg.source)
    if ins.kind != "round" and hole.section.kind != "round" and yaw != 0.0:
        peg = yaw_peg_frame(peg, yaw)
        notes.append(f"pair: peg frame turned by {yaw:.3f} deg about Z_p so that the peg fits "
                     "the hole best at yaw 0")
        yaw = 0.0
    for k, layer in enumerate(peg.layers[1:], start=2):
        c, _ = section_clearance(layer.section, hole.section)
        if c <= 0.0:
            notes.append(f"pair: peg layer {k} ({describe(layer.section)}) does not fit the "
                         "mouth: it stops on the hole's top face")
            break
    chord = max(peg.chord_mm, hole.chord_mm)
    if chord > tol.CHORD_WARN_FRACTION * 0.5 * clearance:
        notes.append(f"pair: the mesh's chord error (sagitta) of up to {chord:.4f} mm is "
                     f"comparable with the radial clearance {0.5 * clearance:.4f} mm: the "
                     "round features were fitted to the vertices, a finer STL is safer")
    convex = all(l.section.kind != "nonconvex" for l in peg.layers) and \
        all(l.section.kind != "nonconvex" for l in hole.layers)
    return PairFeatures(peg=peg, hole=hole, convex=convex, clearance_mm=float(clearance),
                        notes=tuple(notes), best_yaw_deg=float(yaw))
