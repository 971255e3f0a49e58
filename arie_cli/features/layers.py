"""From classified intervals to layers and exact :class:`Section` objects (shared by peg/hole).

A layer is a run of consecutive constant (non-tapered) intervals whose sections agree within
``tol.LAYER_SAME_MM``. Exact round diameters come from the mesh vertices of the layer's lateral
faces (they lie on the true cylinder), snapped to an exact B-rep cylinder of a STEP file when one
matches; polygon dimensions come from the slice's corners.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon

from arie_cli import tolerances as tol
from arie_cli.features.model import Section
from arie_cli.features.sections import (Shape2D, circle_from_points, classify_polygon,
                                         outline_points, polygon_dims, turning_angles)


@dataclass
class Run:
    """Consecutive intervals (local heights ``z0 < z1``, mm) with one section ``shape``."""

    z0: float
    z1: float
    shape: Shape2D
    poly: Polygon
    tapered: bool
    best_len: float = 0.0          # length of the interval whose section is kept

    @property
    def length(self) -> float:
        return self.z1 - self.z0


def same_section(a: Shape2D, b: Shape2D) -> bool:
    """True when two sections are the same layer (kind, corners, size within tolerance)."""
    if a.kind != b.kind:
        return False
    if a.kind != "round" and a.straight and b.straight and a.n_corners != b.n_corners:
        return False
    if a.circle is not None and b.circle is not None:
        return a.circle.patch == b.circle.patch or abs(a.circle.r - b.circle.r) <= tol.LAYER_SAME_MM
    per = max(a.size(), b.size(), 1e-9)
    return abs(a.area - b.area) <= 4.0 * per * tol.LAYER_SAME_MM


def classify_in(profile, poly: Polygon, z: float, n_pieces: int = 1) -> Shape2D:
    """Classify a slice polygon of ``profile`` at height ``z`` against the cylinder patches
    spanning it, with the body's noise tolerances (``profile`` None: the shape alone)."""
    if profile is None:
        return classify_polygon(poly, n_pieces=n_pieces)
    surf = profile.surface
    return classify_polygon(poly, n_pieces=n_pieces, circles=profile.circles_at(z),
                            noise_mm=surf.noise_mm, fit_tol_mm=surf.fit_tol_mm)


def group_runs(items: list[tuple], profile=None) -> list[Run]:
    """Group (z0, z1, tapered, polygon[, pieces]) items, in order, into runs of one section
    each (a section in several pieces is non-convex; its largest piece is kept). ``profile``:
    the profile the slices come from (its fitted cylinders make rings round)."""
    runs: list[Run] = []
    for item in items:
        z0, z1, tapered, poly = item[:4]
        shape = classify_in(profile, poly, 0.5 * (z0 + z1), item[4] if len(item) > 4 else 1)
        if runs and not tapered and not runs[-1].tapered and same_section(runs[-1].shape, shape):
            r = runs[-1]
            if (z1 - z0) > r.best_len:          # keep the section of the longest interval
                r.shape, r.poly, r.best_len = shape, poly, z1 - z0
            r.z0, r.z1 = min(r.z0, z0), max(r.z1, z1)
        elif runs and tapered and runs[-1].tapered:
            r = runs[-1]
            r.z0, r.z1 = min(r.z0, z0), max(r.z1, z1)
        else:
            runs.append(Run(z0, z1, shape, poly, tapered, z1 - z0))
    return runs


def round_radius(profile, z0: float, z1: float, *, outward: bool, center,
                 brep_radii: list[float], near: Shape2D | None = None
                 ) -> tuple[np.ndarray, float, bool]:
    """Exact centre (2,) and radius (mm) of a round layer between local heights z0 < z1.

    Uses the vertices of lateral faces (on the true cylinder) -- only those within 1 % of the
    slice ``near`` (the layer's section), so that other holes or bosses at the same height
    (bolt holes around a bore) do not count. Returns (centre, radius, snapped) where
    ``snapped`` says the radius was replaced by a matching exact B-rep radius.
    """
    if near is not None and near.circle is not None:
        circ = profile.circle(near.circle.patch)
        return np.array([circ.cx, circ.cy]), _snap(circ.r, brep_radii)[0], \
            _snap(circ.r, brep_radii)[1]
    pts = profile.lateral_vertices(z0, z1, outward=outward, center=center)
    if near is not None and len(pts):
        c0, r0 = circle_from_points(near.raw)
        rho = np.linalg.norm(pts - c0, axis=1)
        pts = pts[np.abs(rho - r0) <= max(1e-2, 1e-2 * r0)]
    if len(pts) < 3:
        return np.asarray(center, dtype=np.float64), float("nan"), False
    ctr, r = circle_from_points(pts)
    best = None
    for rb in brep_radii:
        if abs(rb - r) <= tol.BREP_SNAP_MM and (best is None or abs(rb - r) < abs(best - r)):
            best = rb
    if best is not None:
        return ctr, float(best), True
    return ctr, r, False


def _snap(r: float, brep_radii: list[float]) -> tuple[float, bool]:
    """The exact B-rep radius nearest ``r`` within ``tol.BREP_SNAP_MM`` (else ``r``)."""
    best = None
    for rb in brep_radii:
        if abs(rb - r) <= tol.BREP_SNAP_MM and (best is None or abs(rb - r) < abs(best - r)):
            best = rb
    return (float(best), True) if best is not None else (float(r), False)


def make_section(shape: Shape2D, *, radius: float | None = None,
                 center=(0.0, 0.0)) -> Section:
    """A :class:`Section` in the part frame from a classified shape (ring already in the frame)."""
    c = (float(center[0]), float(center[1]))
    if shape.kind == "round":
        r = float(radius) if radius is not None and math.isfinite(radius) else \
            float(np.linalg.norm(shape.raw - np.asarray(c), axis=1).max())
        return Section("round", diameter_mm=2.0 * r, center_mm=c)
    ring = start_at_x(shape.ring)
    circum, inr = polygon_dims(ring, (0.0, 0.0))
    outline = tuple(map(tuple, np.asarray(ring, dtype=np.float64).tolist()))
    if shape.kind == "convex_polygon":
        return Section("convex_polygon", vertices=int(len(ring)), circumradius_mm=circum,
                       inradius_mm=inr, outline=outline, center_mm=c)
    return Section("nonconvex", vertices=int(shape.n_corners), circumradius_mm=circum,
                   inradius_mm=inr, outline=outline, center_mm=c)


def start_at_x(ring: np.ndarray) -> np.ndarray:
    """Roll a CCW ring (k, 2) so that it starts at the vertex nearest the +X direction
    (polar angle closest to 0 going CCW), a pose-independent start."""
    ang = np.mod(np.arctan2(ring[:, 1], ring[:, 0]) + 1e-9, 2.0 * np.pi)
    return np.roll(ring, -int(np.argmin(ang)), axis=0)


def radial_measure(poly: Polygon, kind: str, center=(0.0, 0.0)) -> float:
    """Size of a section used for chamfer widths (mm): radius for round sections, inradius for
    polygons, equivalent radius sqrt(area / pi) otherwise."""
    c = np.asarray(center, dtype=np.float64)
    if kind == "round":
        # the farthest outline point: no classification needed (it was half the chamfer's cost)
        return float(np.linalg.norm(outline_points(poly) - c, axis=1).max())
    shape = classify_polygon(poly)
    if kind == "convex_polygon" and shape.straight:
        return polygon_dims(shape.ring, c)[1]
    return math.sqrt(poly.area / math.pi)


def brep_radii_along(brep, axis: np.ndarray, point: np.ndarray) -> list[float]:
    """Radii (mm) of exact B-rep cylinders coaxial with the line (``point``, ``axis``)."""
    out = []
    for b in brep or []:
        if b.half_angle_rad:
            continue
        ax = np.asarray(b.axis, dtype=np.float64)
        ax /= np.linalg.norm(ax)
        if abs(float(ax @ axis)) < 1.0 - 1e-6:
            continue
        d = np.asarray(b.origin_mm) - point
        off = np.linalg.norm(d - (d @ axis) * axis)
        if off < 1e-2:
            out.append(b.radius_mm)
    return out


def corner_direction(ring: np.ndarray, center) -> np.ndarray | None:
    """Unit 2-vector from ``center`` to the corner farthest from it (None if degenerate)."""
    d = ring - np.asarray(center)
    rr = np.linalg.norm(d, axis=1)
    i = int(np.argmax(rr))
    if rr[i] <= 0:
        return None
    return d[i] / rr[i]


def section_centre(shape: Shape2D, poly: Polygon) -> np.ndarray:
    """Centre (2,) of a non-round section, mm.

    * a convex polygon: its area centroid;
    * a section whose curved part is one circular arc (a keyed shaft, a D, a keyway bore): the
      arc's centre, i.e. the shaft's axis;
    * other non-convex sections: the centre of the minimum rotated rectangle (unchanged by a
      uniform offset of the outline, so a peg and its hole with uniform clearance agree).
    """
    arc = _arc_centre(shape.raw)
    if arc is not None and shape.kind != "round":
        return arc
    if shape.kind == "nonconvex":
        c = poly.minimum_rotated_rectangle.centroid
    else:
        c = poly.centroid
    return np.array([float(c.x), float(c.y)])


def _arc_centre(raw: np.ndarray) -> np.ndarray | None:
    """Centre (2,) of the circle through the ring's arc vertices (those turning by a small,
    non-zero angle), if there are enough of them and they lie on one circle; else None."""
    turns = np.abs(turning_angles(raw))
    arc = (turns < math.radians(tol.CORNER_MIN_TURN_DEG)) & (turns > 1e-4)
    if int(arc.sum()) < 8:
        return None
    pts = raw[arc]
    ctr, r = circle_from_points(pts)
    rad = np.linalg.norm(pts - ctr, axis=1)
    if rad.max() - rad.min() > 1e-3 * r + tol.ROUND_ON_CIRCLE_MM:
        return None
    return ctr


def run_section(profile, run, brep_radii, *, outward: bool) -> Section:
    """The exact :class:`Section` of one run of constant shape: a round run's radius from the
    mesh vertices of its lateral faces (snapped to a B-rep radius nearby), a polygon's or a
    non-convex ring's outline about its centre. ``outward``: the surface faces away from the
    axis (a peg) or toward it (a bore)."""
    if run.shape.kind == "round":
        c, rad, _ = round_radius(profile, run.z0, run.z1, outward=outward, center=(0.0, 0.0),
                                 brep_radii=brep_radii, near=run.shape)
        return make_section(run.shape, radius=rad, center=c)
    return make_section(run.shape, center=section_centre(run.shape, run.poly))
