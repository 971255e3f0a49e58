"""Classify one planar cross-section: round, convex polygon or non-convex.

Works on the raw rings of a slice (see :mod:`.slicing`) and on the fitted surface patches
spanning it (:mod:`.patches`). A slice of a tessellated cylinder holds points on the true
circle (where it crosses edges on the surface) and points on chords between them.

* round: the ring follows the fitted circle of one cylinder patch (within the fit tolerance
  outside, the chord error inside), whatever the segment count; failing that (no patch), no
  corner and every point within the chord sagitta of one circle;
* corner: a vertex of the ring, simplified within the collinearity tolerance (a length above
  the vertex noise), turning by more than ``tol.CORNER_MIN_TURN_DEG``;
* convex polygon: corners, and no point farther inside the convex hull than the convexity
  tolerance (a length above the noise); its outline is the corners when the sides are straight;
* non-convex: a point farther inside the hull, holes or several pieces."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point, Polygon
from shapely.geometry.polygon import orient

from arie_cli import tolerances as tol
from arie_cli.rows import norms


@dataclass(frozen=True)
class Shape2D:
    """A classified section. ``ring``: (k, 2) CCW outline in the slice's XY (mm), corners only
    for a straight-sided polygon; ``raw``: (n, 2) every slice point (CCW)."""

    kind: str
    ring: np.ndarray
    raw: np.ndarray
    n_corners: int
    straight: bool                 # a polygon whose sides are straight between its corners
    area: float
    centroid: tuple[float, float]
    pieces: int = 1
    holes: int = 0
    circle: object = None          # round: the fitted cylinder circle it follows (or None)

    def size(self) -> float:
        """A scalar size for comparing sections (mm): sqrt(area)."""
        return math.sqrt(max(self.area, 0.0))


def turning_angles(ring: np.ndarray) -> np.ndarray:
    """Signed turn (rad) at each vertex of a closed ring (k, 2); positive = left (CCW)."""
    prev = ring - np.roll(ring, 1, axis=0)
    nxt = np.roll(ring, -1, axis=0) - ring
    cross = prev[:, 0] * nxt[:, 1] - prev[:, 1] * nxt[:, 0]
    dot = (prev * nxt).sum(axis=1)
    return np.arctan2(cross, dot)


def _dedupe(ring: np.ndarray) -> np.ndarray:
    step = norms(ring - np.roll(ring, 1, axis=0))
    return ring[step > 1e-12]


def outline_points(poly: Polygon) -> np.ndarray:
    """Every point (n, 2) of the exterior of ``poly``, counter-clockwise, without the closing
    point or repeats: the ``raw`` of :func:`classify_polygon`."""
    return _raw(orient(poly, sign=1.0))


def _raw(ccw: Polygon) -> np.ndarray:
    return _dedupe(np.asarray(ccw.exterior.coords)[:-1])


def _positions_in(pts: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """For every point of ``pts`` (n, 2), the index of the ring vertex with exactly its
    coordinates (the last one if the ring repeats it), or -1. The coordinate pairs are sorted
    as complex numbers (numpy orders them by real, then imaginary part) and each point is found
    by binary search (a dict of 10^4 tuples took 0.1 s a call)."""
    def key(a):
        a = np.asarray(a, dtype=np.float64)
        k = np.empty(len(a), dtype=np.complex128)
        k.real = a[:, 0] + 0.0                               # + 0.0: -0.0 == 0.0, as a dict has it
        k.imag = a[:, 1] + 0.0
        return k

    if len(ring) == 0 or len(pts) == 0:
        return np.full(len(pts), -1, dtype=np.int64)
    rk, pk = key(ring), key(pts)
    order = np.argsort(rk, kind="stable")
    sk = rk[order]
    j = np.searchsorted(sk, pk, side="right") - 1           # the last equal one, as a dict keeps
    jj = np.maximum(j, 0)
    hit = (j >= 0) & (sk[jj] == pk)
    return np.where(hit, order[jj], -1).astype(np.int64)


def _max_distance_to_ring(pts: np.ndarray, ring: np.ndarray, at_most: float | None = None) -> float:
    """The largest distance of ``pts`` (n, 2) from the closed polyline through ``ring`` (m, 2),
    mm; with ``at_most``, any value above it may be returned as soon as the answer is known to
    exceed it. Points that are vertices of the ring are at 0; each other point is first measured
    against the segment between the ring vertices before and after it in ``pts`` order (an
    upper bound: a hull's vertices keep the ring's order, so that segment is a hull edge), and only
    the points that bound leaves above ``at_most`` are measured against every segment. Shapely's
    point-by-point distance to an 8000-vertex hull took 1.6 s a ring."""
    ring = np.asarray(ring, dtype=float)
    pts = np.asarray(pts, dtype=float)
    pos = _positions_in(pts, ring)
    rest = np.flatnonzero(pos < 0)
    if len(rest) == 0:
        return 0.0
    a = ring
    d = np.roll(ring, -1, axis=0) - a
    dd = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)

    bound = np.full(len(pts), np.inf)
    onv = np.flatnonzero(pos >= 0)
    if len(onv):
        # the ring vertices met last before and first after each point (cyclically, in pts
        # order): the segment between them bridges the point (either orientation of the ring)
        j = np.searchsorted(onv, rest, side="right")
        p0, p1 = pts[onv[j - 1]], pts[onv[j % len(onv)]]
        e = p1 - p0
        ee = np.maximum(np.einsum("ij,ij->i", e, e), 1e-300)
        q = pts[rest]
        t = np.clip(np.einsum("ij,ij->i", q - p0, e) / ee, 0.0, 1.0)
        bound[rest] = np.hypot(p0[:, 0] + t * e[:, 0] - q[:, 0], p0[:, 1] + t * e[:, 1] - q[:, 1])
    worst_known = 0.0
    todo = rest
    if at_most is not None:
        ok = bound[rest] <= at_most
        worst_known = float(bound[rest][ok].max()) if ok.any() else 0.0
        todo = rest[~ok]
        if len(todo) == 0:
            return worst_known
    worst = worst_known
    step = max(1, 2_000_000 // len(a))
    for k in range(0, len(todo), step):
        q = pts[todo[k:k + step]]
        t = np.clip(((q[:, None, 0] - a[None, :, 0]) * d[None, :, 0]
                     + (q[:, None, 1] - a[None, :, 1]) * d[None, :, 1]) / dd[None, :], 0.0, 1.0)
        dx = a[None, :, 0] + t * d[None, :, 0] - q[:, None, 0]
        dy = a[None, :, 1] + t * d[None, :, 1] - q[:, None, 1]
        worst = max(worst, float(np.sqrt(dx * dx + dy * dy).min(axis=1).max()))
        if at_most is not None and worst > at_most:
            return worst
    return worst


def classify_polygon(poly: Polygon, *, n_pieces: int = 1, circles=(),
                     noise_mm: float = 0.0, fit_tol_mm: float | None = None) -> Shape2D:
    """Classify the exterior of ``poly`` (holes make it non-convex).

    ``circles``: the fitted circles (:class:`~arie_cli.features.profile.Circle`) of cylinder
    patches spanning the slice: a ring that follows one of them all round (every point within
    the fit tolerance outside it and its chord error inside) is that cylinder's section,
    ``round`` whatever its segment count. ``noise_mm``: the vertex noise, which sets the
    collinearity and convexity tolerances (lengths, never angles).
    """
    poly = orient(poly, sign=1.0)
    raw = _raw(poly)
    holes = len(poly.interiors)
    c = poly.centroid
    centroid = (float(c.x), float(c.y))
    ftol = max(tol.FIT_MIN_MM, tol.FIT_NOISE_FACTOR * noise_mm) if fit_tol_mm is None else fit_tol_mm
    if holes == 0 and n_pieces == 1:
        for circ in circles:
            d = np.hypot(raw[:, 0] - circ.cx, raw[:, 1] - circ.cy) - circ.r
            if d.max() <= ftol and d.min() >= -(circ.chord_mm + ftol) and \
                    poly.contains(Point(circ.cx, circ.cy)):
                return Shape2D("round", raw, raw, 0, False, float(poly.area), centroid,
                               circle=circ)
    lin_tol = max(tol.COLLINEAR_MM, tol.COLLINEAR_NOISE_FACTOR * noise_mm)
    work = raw
    if lin_tol > tol.COLLINEAR_MM and len(raw) > 4:
        simp = Polygon(raw).simplify(lin_tol, preserve_topology=True)
        if simp.geom_type == "Polygon" and not simp.is_empty:
            work = _dedupe(np.asarray(orient(simp, 1.0).exterior.coords)[:-1])
    turns = turning_angles(work)
    corner = np.abs(turns) > math.radians(tol.CORNER_MIN_TURN_DEG)
    hull = poly.convex_hull
    conv_tol = max(tol.CONVEX_HULL_MM, tol.CONVEX_NOISE_FACTOR * noise_mm)
    inside = _max_distance_to_ring(raw, np.asarray(hull.exterior.coords)[:-1], at_most=conv_tol) \
        if hull.geom_type == "Polygon" else math.inf
    n_corners = int(corner.sum())
    convex = inside <= conv_tol and holes == 0 and n_pieces == 1
    if n_corners == 0 and convex:
        ctr, r = circle_from_points(raw)
        rad = norms(raw - ctr)
        max_turn = float(np.abs(turning_angles(raw)).max())
        if rad.max() - rad.min() <= 2.0 * rad.max() * (1.0 - math.cos(max_turn)) + 2e-5:
            return Shape2D("round", raw, raw, 0, False, float(poly.area), centroid)
    straight = False
    ring = work
    if n_corners >= 3:
        corners = work[corner]
        cp = Polygon(corners) if len(corners) >= 3 else Polygon()
        ca = cp.area
        if abs(ca - poly.area) <= 1e-6 * max(poly.area, 1e-12) + 1e-9 or (
                cp.is_valid and not cp.is_empty and
                _max_distance_to_ring(raw, np.asarray(cp.exterior.coords)[:-1], at_most=2.0 * lin_tol)
                <= 2.0 * lin_tol):
            straight, ring = True, corners
            if lin_tol > tol.COLLINEAR_MM:
                ring = _fitted_corners(raw, corners, lin_tol)
    kind = "convex_polygon" if convex else "nonconvex"
    if not straight:
        ring = _simplify(work, lin_tol)
        n_corners = len(ring) if kind == "convex_polygon" else n_corners
    return Shape2D(kind, ring, raw, n_corners, straight, float(poly.area), centroid,
                   n_pieces, holes)


def _fitted_corners(raw: np.ndarray, corners: np.ndarray, lin_tol: float) -> np.ndarray:
    """Corners of a straight-sided noisy ring as the intersections of its sides, each side a
    least-squares line through the ring points along it (away from its ends)."""
    k = len(corners)
    lines = []
    for i in range(k):
        a, b = corners[i], corners[(i + 1) % k]
        ab = b - a
        ln = float(np.linalg.norm(ab))
        if ln <= 0:
            return corners
        t = (raw - a) @ ab / (ln * ln)
        off = np.abs((raw - a) @ np.array([-ab[1], ab[0]]) / ln)
        margin = min(0.25, 10.0 * lin_tol / ln)
        pts = raw[(t > margin) & (t < 1.0 - margin) & (off <= 3.0 * lin_tol)]
        if len(pts) < 2:
            return corners
        c = pts.mean(axis=0)
        d = np.linalg.svd(pts - c)[2][0]
        lines.append((c, d))
    out = []
    for i in range(k):
        (c1, d1), (c2, d2) = lines[i - 1], lines[i]
        m = np.array([d1, -d2]).T
        if abs(np.linalg.det(m)) < 1e-9:
            return corners
        s1, _ = np.linalg.solve(m, c2 - c1)
        out.append(c1 + s1 * d1)
    out = np.array(out)
    if float(np.abs(out - corners).max()) > 10.0 * lin_tol:
        return corners
    return out


def _simplify(raw: np.ndarray, lin_tol: float = tol.COLLINEAR_MM) -> np.ndarray:
    """Drop points within ``lin_tol`` (mm) of the line through their neighbours."""
    ring = raw
    for _ in range(8):
        if len(ring) <= 3:
            break
        prev, nxt = np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0)
        base = nxt - prev
        ln = np.linalg.norm(base, axis=1)
        cross = np.abs(base[:, 0] * (ring[:, 1] - prev[:, 1]) - base[:, 1] * (ring[:, 0] - prev[:, 0]))
        dist = np.where(ln > 0, cross / np.maximum(ln, 1e-300), 0.0)
        drop = dist < lin_tol
        drop &= ~np.roll(drop, 1)          # never drop two neighbours in one pass
        if not drop.any():
            break
        ring = ring[~drop]
    return ring


def circle_from_points(pts: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre (2,) and radius of the circle through points (n, 2) that lie ON it (mm).

    Algebraic (Kasa) fit for the centre, then the radius of the farthest point: tessellation
    vertices lie on the true circle, so r_max is exact while a least-squares radius is biased.
    When every point is on the circle within ``tol.ROUND_ON_CIRCLE_MM`` (float32 noise of STL
    and STEP coordinates) their mean radius is returned instead.
    """
    p = np.asarray(pts, dtype=np.float64)
    m = p.mean(axis=0)
    q = p - m
    a = np.column_stack([2.0 * q, np.ones(len(q))])
    b = (q ** 2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    ctr = m + sol[:2]
    rad = norms(p - ctr)
    if rad.max() - rad.min() <= tol.ROUND_ON_CIRCLE_MM:
        return ctr, float(rad.mean())     # all on the circle: the mean removes float32 noise
    return ctr, float(rad.max())


def polygon_dims(ring: np.ndarray, center=(0.0, 0.0)) -> tuple[float, float]:
    """Circumradius and inradius (mm) of a polygon ring (k, 2) about ``center``."""
    c = np.asarray(center, dtype=np.float64)
    circum = float(np.linalg.norm(ring - c, axis=1).max())
    a, b = ring, np.roll(ring, -1, axis=0)
    ab = b - a
    t = np.clip(((c - a) * ab).sum(axis=1) / np.maximum((ab ** 2).sum(axis=1), 1e-300), 0.0, 1.0)
    foot = a + t[:, None] * ab
    inr = float(np.linalg.norm(foot - c, axis=1).min())
    return circum, inr
