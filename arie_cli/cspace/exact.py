"""Exact primitives for the height map z*(x, y) of the constrained region.

z*(x, y) is the lowest height of O_p (hole frame, mm) on the vertical line (x, y) at which the
peg, held at a fixed orientation, does not penetrate the hole part. A peg descending vertically
first meets the hole part where its lower envelope B meets the hole's upper envelope T, so

    z*(q) = sup_u [ T(u) - B(u - q) ],   q = (x, y)

with T(u) the top of the hole material on the vertical at u and B(v) the lowest point of the
tilted peg on the vertical at offset v from O_p. T is made of faces (flat faces, chamfer cones
or planes -- all with convex height functions) bounded by closed curves at constant height
(rims, chamfer edges, step edges). The supremum is attained either on a face's boundary curve
(term A: ``h - min_{c in curve} B(c - q)``) or, by convexity, at an extreme point of the peg
over a face's interior (term B: ``T(p + q) - p_z`` for peg corners / end circles ``p``).
Round features are used with their exact radii (no tessellation); polygons with their corners.

Everything is vectorised over query points; curve minima are found by sampling followed by a
golden-section refinement of the best bracket(s) (exact for the convex pieces of the peg).

Objects (all mm, radians inside):

* :class:`PegModel` -- convex pieces of the peg (``Cylinder`` or ``Prism``) in the peg frame;
  :meth:`PegModel.posed(R)` gives a :class:`PosedPeg` with ``lower(vx, vy) -> B`` (arrays).
* :class:`HoleModel` -- curves ``(Curve, height)`` and faces of the hole's upper envelope.
* :func:`rotation(tilt_axis, tilt_rad, yaw_rad) -> (3, 3)` peg frame -> hole frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from arie_cli.errors import GeometryError, UnsupportedError
from arie_cli.features.model import HoleFeatures, PegFeatures, Section
from arie_cli.cspace.pieces import is_convex, offset_convex, signed_area, convex_partition

GOLD = (math.sqrt(5.0) - 1.0) / 2.0


def rotation(tilt_axis: str, tilt_rad: float, yaw_rad: float = 0.0) -> np.ndarray:
    """(3, 3) rotation peg frame -> hole frame: tilt about X_h, Y_h or the horizontal axis
    "h<deg>" (:data:`arie_cli.ir.TiltAxis`) after yaw about Z_p."""
    c, s = math.cos(tilt_rad), math.sin(tilt_rad)
    if tilt_axis == "x":
        rt = np.array([[1, 0, 0], [0, c, -s], [0, s, c]], dtype=float)
    elif tilt_axis == "y":
        rt = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]], dtype=float)
    else:
        from arie_cli.ir import tilt_rotation   # the one reading of an axis name

        rt = np.array(tilt_rotation(tilt_axis, tilt_rad), dtype=float)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]], dtype=float)
    return rt @ rz


def wrap_unit(s) -> np.ndarray:
    """``np.mod(s, 1.0)`` bit for bit, as ``s - floor(s)`` (a tenth of its cost): the remainder
    of x by 1 is x - trunc(x) exactly, plus 1 (one rounding) for a negative x, and that sum is
    the exact x - floor(x) rounded once; for |x| >= 2^52 both are +0.0, as they are for -0.0.
    tests/test_cspace_fastpaths.py checks it against np.mod on random and special values."""
    s = np.asarray(s, dtype=float)
    return s - np.floor(s)


# ---------------------------------------------------------------------------------- curves --
@dataclass(frozen=True)
class Curve:
    """A closed curve in a horizontal plane: a circle (``radius``) or a CCW polygon (``poly``)."""

    center: tuple[float, float] = (0.0, 0.0)
    radius: float | None = None
    poly: np.ndarray | None = None       # (k, 2) CCW

    @cached_property
    def _geom(self):
        p = self.poly
        q = np.roll(p, -1, axis=0)
        seg = np.linalg.norm(q - p, axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)]) / seg.sum()
        convex = is_convex(p)
        e = q - p
        n = np.column_stack([e[:, 1], -e[:, 0]]) / seg[:, None]
        off = np.einsum("ij,ij->i", n, p)
        return q, seg, cum, convex, n, off

    def corners_param(self) -> np.ndarray:
        """Parameters in [0, 1) of the polygon's corners (empty for a circle)."""
        if self.poly is None:
            return np.zeros(0)
        return self._geom[2][:-1].copy()

    def point(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points at parameters ``s`` (any shape; periodic with period 1) -> (x, y) arrays."""
        s = wrap_unit(s)
        if self.poly is None:
            a = 2.0 * math.pi * s
            return self.center[0] + self.radius * np.cos(a), self.center[1] + self.radius * np.sin(a)
        cum, dcum, px, py, dx, dy = self._segments
        i = np.minimum(np.searchsorted(cum, s, side="right") - 1, len(px) - 1)   # s >= cum[0]
        t = s - cum.take(i)                  # ndarray.take: np.take without its wrapper
        t /= dcum.take(i)
        x = dx.take(i)
        x *= t
        x += px.take(i)
        y = dy.take(i)
        y *= t
        y += py.take(i)
        return x, y

    @cached_property
    def _segments(self):
        """Per edge: start parameter, parameter length, start point and edge vector (x, y)."""
        p = self.poly
        q, _, cum = self._geom[:3]
        return (cum, cum[1:] - cum[:-1], p[:, 0].copy(), p[:, 1].copy(), q[:, 0] - p[:, 0],
                q[:, 1] - p[:, 1])

    @cached_property
    def cache(self) -> dict:
        """Per-curve memo of what the height map derives from the curve alone (its samples)."""
        return {}

    def dist_out(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Outward distance (negative inside): radial for circles, max edge offset for convex
        polygons (the mitred offset); for non-convex ones only its sign is meaningful."""
        if self.poly is None:
            return np.hypot(x - self.center[0], y - self.center[1]) - self.radius
        _, _, _, convex, n, off = self._geom
        if convex:
            out = x * n[0, 0] + y * n[0, 1] - off[0]
            for k in range(1, len(off)):
                out = np.maximum(out, x * n[k, 0] + y * n[k, 1] - off[k])
            return out
        if "prepared" not in self.cache:
            self.cache["prepared"] = _prepared_polygon(self.poly)
        inside = _points_in_polygon(x, y, self.cache["prepared"], self._sure_discs)
        return np.where(inside, -1.0, 1.0)

    def ring_bounds(self) -> tuple[float, float]:
        """(r_in, r_out): the polygon lies between these distances from ``center`` -- r_in below
        its nearest point, r_out above its farthest corner, each by a margin (1e-9 relative and
        absolute) that covers their rounding. Memoised on the curve."""
        key = ("ring_bounds",)
        if key not in self.cache:
            p = self.poly
            c = np.asarray(self.center, dtype=float)
            e = np.roll(p, -1, axis=0) - p
            t = np.clip(np.einsum("ij,ij->i", c - p, e) / np.einsum("ij,ij->i", e, e), 0.0, 1.0)
            r_in = float(np.hypot(*(p + t[:, None] * e - c).T).min())
            r_out = float(np.hypot(*(p - c).T).max())
            self.cache[key] = (r_in * (1.0 - 1e-9) - 1e-9, r_out * (1.0 + 1e-9) + 1e-9)
        return self.cache[key]

    @cached_property
    def _sure_discs(self) -> tuple[float, float, float, float]:
        """(cx, cy, r_in, r_out) for the point-in-polygon test: a point nearer ``center`` than
        r_in is inside (0 when the centre is not inside: then no such disc), one farther than
        r_out outside (:meth:`ring_bounds`: no point of the boundary is between them and the
        centre, resp. beyond them). Only the points between go to shapely."""
        r_in, r_out = self.ring_bounds()
        cx, cy = (float(v) for v in self.center)
        centre_in = bool(_points_in_polygon(np.array([cx]), np.array([cy]), self.cache["prepared"])[0])
        return cx, cy, (r_in if centre_in and r_in > 0.0 else 0.0), r_out

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return self.dist_out(x, y) <= 0.0

    def offset(self, w: float) -> "Curve":
        if self.poly is None:
            return Curve(self.center, self.radius + w, None)
        if not is_convex(self.poly):
            # a mitred offset of a non-convex outline is easy; the chamfer's bevels then meet in
            # slanted ridges at the re-entrant corners, and the kernel has no term for a hole
            # edge that is not at one height (z* would miss those contacts)
            raise UnsupportedError("the mouth chamfer of a non-convex bore is not modelled by the analysis "
                                   "(its bevels meet in slanted ridges at the re-entrant corners, which the "
                                   "contact kernel has no term for): no strategy for this pair")
        return Curve(self.center, None, offset_convex(self.poly, w))

    @property
    def rmax(self) -> float:
        if self.poly is None:
            return math.hypot(*self.center) + self.radius
        return float(np.hypot(self.poly[:, 0], self.poly[:, 1]).max())


def _prepared_polygon(p: np.ndarray):
    """A shapely polygon of the ring ``p``, prepared for many point tests."""
    import shapely
    from shapely.geometry import Polygon

    poly = Polygon(p)
    shapely.prepare(poly)
    return poly


def _points_in_polygon(x: np.ndarray, y: np.ndarray, poly, discs=None) -> np.ndarray:
    """Point-in-polygon for arrays of points (shapely's vectorised test on a prepared polygon;
    boundary counts in). ``discs`` = (cx, cy, r_in, r_out): the points strictly nearer (cx, cy)
    than r_in are inside and those strictly farther than r_out outside without shapely (the
    caller vouches for both discs, :meth:`Curve._sure_discs`); the same answers, cheaper where
    most points are far from the boundary (a height map's corners over the top face)."""
    import shapely

    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    shape = x.shape
    if discs is None:
        return shapely.intersects_xy(poly, x.ravel(), y.ravel()).reshape(shape)
    cx, cy, r_in, r_out = discs
    x, y = x.ravel(), y.ravel()
    d = np.hypot(x - cx, y - cy)
    out = d < r_in
    ask = np.flatnonzero(~(out | (d > r_out)))
    if len(ask):
        out[ask] = shapely.intersects_xy(poly, x[ask], y[ask])
    return out.reshape(shape)


def _full(a: np.ndarray, shape: tuple) -> np.ndarray:
    """``a`` broadcast to ``shape`` (itself when it has that shape already)."""
    return a if a.shape == shape else np.broadcast_to(a, shape)


def _increasing(y: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(y, x) of a monotone chain with strictly increasing y (flat steps nudged by 1e-12)."""
    y = np.array(y, dtype=float)
    for k in range(1, len(y)):
        if y[k] <= y[k - 1]:
            y[k] = y[k - 1] + 1e-12
    return y, np.asarray(x, dtype=float)


def section_curve(section: Section) -> Curve:
    """Exact curve of a section: a circle for round sections, the outline otherwise."""
    if section.kind == "round":
        if not section.diameter_mm or section.diameter_mm <= 0:
            raise GeometryError("round section without a positive diameter")
        return Curve(tuple(section.center_mm), section.diameter_mm / 2.0, None)
    p = np.asarray(section.outline, dtype=float)
    if p.ndim != 2 or len(p) < 3:
        raise GeometryError(f"{section.kind} section needs an outline of at least 3 points")
    return Curve(tuple(section.center_mm), None, p if signed_area(p) > 0 else p[::-1])


# ------------------------------------------------------------------------------------ hole --
@dataclass(frozen=True)
class Face:
    """An upward face of the hole part: flat at ``height`` inside ``outer`` (None: unbounded)
    and outside ``inner`` (None: no hole); or a chamfer (``chamfer_of`` = its inner curve)."""

    height: float
    outer: Curve | None = None
    inner: Curve | None = None
    chamfer_of: Curve | None = None
    chamfer_w: float = 0.0
    chamfer_d: float = 0.0

    def value(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """T(u) on this face, -inf outside it."""
        if self.chamfer_of is not None:
            d = self.chamfer_of.dist_out(x, y)
            ok = (d >= 0.0) & (d <= self.chamfer_w)
            return np.where(ok, -self.chamfer_d + self.chamfer_d / self.chamfer_w * d, -np.inf)
        ok = np.ones(np.shape(x), dtype=bool)
        if self.outer is not None:
            ok &= self.outer.contains(x, y)
        if self.inner is not None:
            ok &= ~self.inner.contains(x, y)
        return np.where(ok, self.height, -np.inf)


@dataclass(frozen=True)
class HoleModel:
    """Upper envelope of the hole part: boundary ``curves`` [(Curve, height)] and ``faces``."""

    curves: tuple[tuple[Curve, float], ...]
    faces: tuple[Face, ...]
    mouth: Curve               # outer edge of the mouth at height 0 (chamfer's outer edge)
    bore: Curve                # the bore just below the mouth (and chamfer)
    rim_height: float          # height of the bore's upper edge (-chamfer depth, or 0)

    @classmethod
    def from_features(cls, hole: HoleFeatures) -> "HoleModel":
        layers = list(hole.layers)
        if not layers:
            from arie_cli.features.model import Layer
            layers = [Layer(hole.section, 0.0, -hole.depth_mm)]
        curves_k = [section_curve(l.section) for l in layers]
        depth = hole.depth_mm if hole.depth_mm > 0 else abs(layers[-1].z_end_mm)
        ch = hole.chamfer
        curves: list[tuple[Curve, float]] = []
        faces: list[Face] = []
        c0 = curves_k[0]
        if ch and ch.width_mm > 0 and ch.depth_mm > 0:
            try:
                mouth = c0.offset(ch.width_mm)
            except UnsupportedError as e:
                raise UnsupportedError(e.problem, hole.source or None) from None
            curves += [(mouth, 0.0), (c0, -ch.depth_mm)]
            faces.append(Face(0.0, None, mouth))
            faces.append(Face(0.0, chamfer_of=c0, chamfer_w=ch.width_mm, chamfer_d=ch.depth_mm))
            rim = -ch.depth_mm
        else:
            mouth = c0
            curves.append((c0, 0.0))
            faces.append(Face(0.0, None, c0))
            rim = 0.0
        for k in range(len(layers) - 1):
            z = min(layers[k].z_end_mm, 0.0)
            curves += [(curves_k[k], z), (curves_k[k + 1], z)]
            faces.append(Face(z, curves_k[k], curves_k[k + 1]))
        if not hole.through:
            curves.append((curves_k[-1], -depth))
            faces.append(Face(-depth, curves_k[-1], None))
        return cls(tuple(curves), tuple(faces), mouth, c0, rim)


# ------------------------------------------------------------------------------------- peg --
@dataclass(frozen=True)
class PegPiece:
    """A convex piece of the peg, peg frame (mm): a cylinder (``radius``) or a prism (``poly``)."""

    z0: float
    z1: float
    center: tuple[float, float] = (0.0, 0.0)
    radius: float | None = None
    poly: np.ndarray | None = None
    layer: int = 0


@dataclass(frozen=True)
class PegModel:
    pieces: tuple[PegPiece, ...]

    @classmethod
    def from_features(cls, peg: PegFeatures, layers: int | None = None) -> "PegModel":
        """Pieces of the first ``layers`` layers (all when None), from the insertion end up."""
        out = []
        for k, layer in enumerate(peg.layers[:layers]):
            z0, z1 = sorted((layer.z_start_mm, layer.z_end_mm))
            s = layer.section
            if s.kind == "round":
                out.append(PegPiece(z0, z1, tuple(s.center_mm), s.diameter_mm / 2.0, None, k))
                continue
            c = section_curve(s)
            try:
                polys = [c.poly] if is_convex(c.poly) else convex_partition(c.poly)
            except GeometryError as e:          # name the file
                raise GeometryError(f"peg layer {k + 1}: {e.problem}", peg.source or None) from e
            out += [PegPiece(z0, z1, tuple(s.center_mm), None, p, k) for p in polys]
        if not out:
            raise GeometryError("peg has no layers")
        return cls(tuple(out))

    def posed(self, rot: np.ndarray) -> "PosedPeg":
        return PosedPeg(self, np.asarray(rot, dtype=float))


class PosedPeg:
    """The peg at a fixed orientation ``rot`` (peg -> hole frame), O_p at the origin."""

    def __init__(self, model: PegModel, rot: np.ndarray):
        self.model, self.rot = model, rot
        self.ex, self.ey, self.d = rot[0, :], rot[1, :], rot[2, :]   # peg coords of X_h, Y_h, Z_h
        self._prep = []
        for pc in model.pieces:
            if pc.radius is None:
                self._prep.append(self._chains(pc.poly))
            else:
                self._prep.append(None)
        self.extreme = self._extreme_points()

    def lower(self, vx: np.ndarray, vy: np.ndarray) -> np.ndarray:
        """B(v): lowest height (relative to O_p) of the peg on the vertical at offset (vx, vy);
        +inf where the vertical misses the peg. Arrays of any (common) shape."""
        vx = np.asarray(vx, dtype=float)
        vy = np.asarray(vy, dtype=float)
        return self.lower_sep(vx, vy, 0.0, 0.0)

    def lower_sep(self, sx, sy, qx, qy, pieces=None) -> np.ndarray:
        """B(s - q) for broadcastable (sx, sy) and (qx, qy): the linear parts are formed on
        each operand before broadcasting (cheap for samples x queries), once for all pieces.
        ``pieces``: indices of the pieces to include (all when None)."""
        d = self.d
        ex, ey = self.ex, self.ey
        sx, sy, qx, qy = (np.asarray(a, dtype=float) for a in (sx, sy, qx, qy))
        shape = np.broadcast_shapes(sx.shape, sy.shape, qx.shape, qy.shape)
        best = np.full(shape, np.inf)
        az = (sx * ex[2] + sy * ey[2]) - (qx * ex[2] + qy * ey[2])
        s0, s1 = sx * ex[0] + sy * ey[0], sx * ex[1] + sy * ey[1]     # peg X, Y of s (its line)
        q0, q1 = qx * ex[0] + qy * ey[0], qx * ex[1] + qy * ey[1]
        qb = x0 = y0 = None
        slabs = {}
        d2 = d[2]
        a2 = d[0] ** 2 + d[1] ** 2
        for k in (range(len(self._prep)) if pieces is None else pieces):
            pc, prep = self.model.pieces[k], self._prep[k]
            if pc.radius is not None:
                # in place where a temporary is no longer needed (same operations, same bits)
                sc0 = s0 - pc.center[0]
                sc1 = s1 - pc.center[1]
                wx = np.subtract(sc0, q0)
                wy = np.subtract(sc1, q1)
                lo = np.subtract(pc.z0, az)
                lo /= d2
                hi = np.subtract(pc.z1, az)
                hi /= d2
                w2 = np.multiply(wx, wx)
                w2 += np.multiply(wy, wy, out=wy)
                if a2 < 1e-18:
                    lo[w2 > pc.radius ** 2] = np.inf
                else:
                    if qb is None:
                        qb = q0 * d[0] + q1 * d[1]
                    b = np.subtract(sc0 * d[0] + sc1 * d[1], qb)
                    if b.shape != shape:
                        b = np.broadcast_to(b, shape)
                    w2 -= pc.radius ** 2
                    w2 *= -a2
                    w2 += np.multiply(b, b, out=wx)   # discriminant
                    with np.errstate(invalid="ignore"):
                        sq = np.sqrt(w2, out=w2)      # nan where the line misses
                    l1 = np.add(b, sq, out=wx)
                    l1 /= -a2
                    np.maximum(lo, l1, out=lo)        # nan propagates
                    np.subtract(sq, b, out=sq)
                    sq /= a2
                    np.minimum(hi, sq, out=hi)
                hi += 1e-12
                with np.errstate(invalid="ignore"):
                    hit = np.less_equal(lo, hi, out=np.empty(shape, dtype=bool))
                np.minimum(best, lo, out=best, where=hit)
            else:
                e1, e2, dn, (ya, xa), (yb, xb), ymin, ymax = prep
                # the vertical line projects to a line along e1 in the peg's XY plane: its chord
                # through the convex polygon at height y' = a . e2 (two monotone chains); e1, e2
                # and so the line's (x', y') are the same for every prism
                if x0 is None:
                    c1 = (ex[0] * e1[0] + ex[1] * e1[1], ey[0] * e1[0] + ey[1] * e1[1])
                    c2 = (ex[0] * e2[0] + ex[1] * e2[1], ey[0] * e2[0] + ey[1] * e2[1])
                    x0 = _full((sx * c1[0] + sy * c1[1]) - (qx * c1[0] + qy * c1[1]), shape)
                    y0 = _full((sx * c2[0] + sy * c2[1]) - (qx * c2[0] + qy * c2[1]), shape)
                xl = np.interp(y0, ya, xa)
                xr = np.interp(y0, yb, xb)
                t = np.minimum(xl, xr)
                xr = np.maximum(xl, xr, out=xr)
                xl = t
                ok = np.greater_equal(y0, ymin - 1e-12)
                ok &= y0 <= ymax + 1e-12
                if (pc.z0, pc.z1) not in slabs:
                    slabs[pc.z0, pc.z1] = (_full((pc.z0 - az) / d2, shape),
                                           _full((pc.z1 - az) / d2, shape))
                lo, hi = slabs[pc.z0, pc.z1]
                if dn > 1e-12:
                    xl -= x0
                    xl /= dn
                    lo = np.maximum(lo, xl, out=xl)
                    xr -= x0
                    xr /= dn
                    hi = np.minimum(hi, xr, out=xr)
                    hi += 1e-12
                else:
                    ok &= (x0 >= xl - 1e-12) & (x0 <= xr + 1e-12)
                    hi = hi + 1e-12
                ok &= lo <= hi
                np.minimum(best, lo, out=best, where=ok)
        return best

    def _chains(self, poly: np.ndarray):
        """Monotone chains of a convex polygon in the frame (e1, e2) with e1 along the
        projection of Z_h on the peg's XY plane: x' as functions of y' (for np.interp)."""
        dxy = self.d[:2]
        dn = float(np.hypot(*dxy))
        e1 = dxy / dn if dn > 1e-12 else np.array([1.0, 0.0])
        e2 = np.array([-e1[1], e1[0]])
        px, py = poly @ e1, poly @ e2
        n = len(poly)
        i0, i1 = int(np.argmin(py)), int(np.argmax(py))
        ia = [(i0 + k) % n for k in range((i1 - i0) % n + 1)]         # CCW from min to max
        ib = [(i1 + k) % n for k in range((i0 - i1) % n + 1)][::-1]   # CW from min to max
        ya, xa = py[ia], px[ia]
        yb, xb = py[ib], px[ib]
        return (e1, e2, dn, _increasing(ya, xa), _increasing(yb, xb),
                float(py.min()), float(py.max()))

    def _extreme_points(self):
        """[(kind, data)]: ('pts', (m, 3) hole-frame offsets of prism corners) and
        ('circle', (centre (3,), u (3,), w (3,), r)) for the cylinders' end circles."""
        pts, circles = [], []
        R = self.rot
        for pc in self.model.pieces:
            if pc.radius is None:
                for z in (pc.z0, pc.z1):
                    q = np.column_stack([pc.poly, np.full(len(pc.poly), z)])
                    pts.append(q @ R.T)
            else:
                for z in (pc.z0, pc.z1):
                    c = R @ np.array([pc.center[0], pc.center[1], z])
                    circles.append((c, R[:, 0], R[:, 1], pc.radius))
        return (np.vstack(pts) if pts else np.zeros((0, 3))), circles

    def lowest_point(self) -> np.ndarray:
        """(3,) offset of the lowest point L_p from O_p, hole frame (mm)."""
        best = None
        pts, circles = self.extreme
        if len(pts):
            best = pts[np.argmin(pts[:, 2])]
        for c, u, w, r in circles:
            g = np.array([u[2], w[2]])
            n = np.linalg.norm(g)
            q = c - r * (g[0] * u + g[1] * w) / n if n > 1e-15 else c
            if best is None or q[2] < best[2] - 1e-12:
                best = q
        return best
