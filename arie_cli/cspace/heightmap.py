"""z*(x, y): the height map of the constrained region at a fixed orientation.

Public:

* :class:`Orientation(tilt_axis="x", tilt_deg=0.0, yaw_deg=0.0)` -- degrees at the interface.
* :class:`Scene` -- a hole model and a posed peg; ``Scene.from_pair(pair, orientation,
  layers=None)``; ``scene.zstar(qx, qy, fine=False) -> array`` (hole frame, mm; -inf where the
  peg falls past everything).
* :func:`heightmap(pair_or_scene, orientation, xs, ys) -> (len(ys), len(xs)) array` --
  z*[i, j] at (xs[j], ys[i]), mm.

See :mod:`arie_cli.cspace.exact` for the formula. ``fine=True`` samples each curve densely and
refines several candidate minima (used for the stable point: exact to ~1e-9 mm); the default
refines the best bracket only (height maps, basins).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from arie_cli.cspace.exact import GOLD, Curve, HoleModel, PegModel, PosedPeg, rotation
from arie_cli.features.model import PairFeatures
from arie_cli.tolerances import CSPACE_GOLDEN_ITERS, CSPACE_RIM_SAMPLES

_CHUNK_ELEMS = 1_500_000      # samples x points per block (bounds the temporaries' memory)
_CACHE_ELEMS = 60_000          # samples x points per lower_sep call of the sampling (in cache)


@dataclass(frozen=True)
class Orientation:
    """Peg orientation in the hole frame: tilt about X_h or Y_h (deg) after yaw about Z_p (deg),
    and the robot's orientation error ``error_deg`` = (dw, dp, dr) about the peg's own axes,
    applied as the simulator applies it: Rot = R(tilt, yaw) @ Rz(dr) Ry(dp) Rx(dw)."""

    tilt_axis: str = "x"
    tilt_deg: float = 0.0
    yaw_deg: float = 0.0
    error_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def matrix(self) -> np.ndarray:
        r = rotation(self.tilt_axis, math.radians(self.tilt_deg), math.radians(self.yaw_deg))
        if not any(self.error_deg):
            return r
        w, p, z = (math.radians(float(a)) for a in self.error_deg)
        rx = np.array([[1, 0, 0], [0, math.cos(w), -math.sin(w)], [0, math.sin(w), math.cos(w)]])
        ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
        rz = np.array([[math.cos(z), -math.sin(z), 0], [math.sin(z), math.cos(z), 0], [0, 0, 1]])
        return r @ rz @ ry @ rx

    @property
    def axis_tilt_deg(self) -> float:
        """The angle between the peg axis Z_p and Z_h (deg): the tilt, the error included."""
        return math.degrees(math.acos(max(-1.0, min(1.0, float(self.matrix()[2, 2])))))


class Scene:
    """A hole model and the peg at one orientation; evaluates z* exactly."""

    def __init__(self, hole: HoleModel, peg: PegModel, orientation: Orientation):
        self.hole, self.peg_model, self.orientation = hole, peg, orientation
        rot = orientation.matrix()
        self.peg: PosedPeg = peg.posed(rot)
        kmax = max([f.chamfer_d / f.chamfer_w for f in hole.faces if f.chamfer_of is not None],
                   default=0.0)
        # the peg axis' tilt from Z_h, the orientation error included (from the matrix itself)
        axis_tilt = math.acos(max(-1.0, min(1.0, float(rot[2][2]))))
        self._use_top_circles = kmax * math.tan(axis_tilt) >= 1.0

    @classmethod
    def from_pair(cls, pair: PairFeatures, orientation: Orientation,
                  layers: int | None = None) -> "Scene":
        return cls(HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg, layers),
                   orientation)

    def with_orientation(self, orientation: Orientation) -> "Scene":
        return Scene(self.hole, self.peg_model, orientation)

    # -------------------------------------------------------------------------- z* --------
    def zstar(self, qx, qy, fine: bool = False) -> np.ndarray:
        """z* at query points (arrays of one shape), hole frame, mm.

        A term is evaluated only at the query points where it can exceed the terms already
        taken: B is never below the lowest point of the peg (of a piece), so a curve at height h
        cannot lift z* above h - z_low, nor a peg point p above the face's top minus p_z; the
        flat faces' terms of the lowest corners come first, so that a peg resting on a face
        skips the curves there. The skipped terms cannot change the maximum. A piece left out
        of a curve's samples can change which sampled minima the coarse search refines (its
        two best): on the tested sets a few grid values rose, towards the brute-force value."""
        qx = np.asarray(qx, dtype=float)
        qy = np.asarray(qy, dtype=float)
        shape = np.broadcast(qx, qy).shape
        qx, qy = np.broadcast_to(qx, shape).ravel(), np.broadcast_to(qy, shape).ravel()
        out = np.full(qx.shape, -np.inf)
        self._lowest_terms(qx, qy, out)
        zlow = self._piece_low.min()
        for curve, h in sorted(self.hole.curves, key=lambda ch: -ch[1]):
            sel = _where(h - zlow > out)
            if sel is None:
                out = np.maximum(out, h - self._curve_min(curve, qx, qy, fine, h - out))
            elif len(sel):
                term = h - self._curve_min(curve, qx[sel], qy[sel], fine, h - out[sel])
                out[sel] = np.maximum(out[sel], term)
        self._extreme_terms(qx, qy, fine, out)
        return out.reshape(shape)

    @cached_property
    def _piece_low(self) -> np.ndarray:
        """Lowest height of each peg piece relative to O_p (hole frame, mm): B >= it. Formed
        as the extreme terms form a corner's or an end circle's lowest point (the same bits),
        so that a peg resting on a face by that point bounds the curve terms by exactly z*."""
        rot = self.peg.rot
        low = []
        for pc in self.peg_model.pieces:
            if pc.radius is None:
                low.append(min(float((np.column_stack([pc.poly, np.full(len(pc.poly), z)])
                                      @ rot.T)[:, 2].min()) for z in (pc.z0, pc.z1)))
            else:
                low.append(min(float(_circle_low(rot @ np.array([pc.center[0], pc.center[1], z]),
                                                 rot[:, 0], rot[:, 1], pc.radius)[2])
                               for z in (pc.z0, pc.z1)))
        return np.array(low)

    def _lowest_terms(self, qx: np.ndarray, qy: np.ndarray, out: np.ndarray) -> None:
        """out = max(out, the flat faces' terms of the peg's lowest corners and end circles'
        lowest points), in place: a first lower bound of z* (the same terms as in
        :meth:`_extreme_terms`, which takes them again), so that a peg resting on a face
        prunes the curve terms there."""
        pts, circles = self.peg.extreme
        first = [pts[np.argsort(pts[:, 2], kind="stable")[:_FIRST_CORNERS]]] if len(pts) else []
        for idx, (c, u, w, r) in enumerate(circles):
            if idx % 2 == 0 or self._use_top_circles:
                first.append(_circle_low(c, u, w, r)[None, :])
        if not first:
            return
        pu = np.vstack(first)
        for f in self.hole.faces:
            if f.chamfer_of is None:
                v = f.value(pu[:, 0, None] + qx[None, :], pu[:, 1, None] + qy[None, :])
                np.maximum(out, (v - pu[:, 2, None]).max(axis=0), out=out)

    def _samples(self, curve: Curve, fine: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, x, y): the curve's sample parameters and points (memoised on the curve)."""
        key = ("samples", fine)
        if key in curve.cache:
            return curve.cache[key]
        if curve.poly is None:
            k = 256 if fine else CSPACE_RIM_SAMPLES
            s = np.arange(k) / k
        else:
            corners = curve.corners_param()
            many = len(corners) > 24              # a ring with tessellated arcs: corners suffice
            per = (2 if many else 24) if fine else (1 if many else 6)
            nxt = np.append(corners[1:], 1.0)
            span = nxt - corners                  # each edge's share of the perimeter
            if many:
                # ... for its short edges; a long edge among them (a keyway's side) is sampled
                # at the mean spacing of the others, so that a contact along it is bracketed
                # (the vertical may meet the peg along a part of the edge shorter than it)
                n_e = np.maximum(per, np.ceil(span * len(corners) * per - 1e-9)).astype(int)
            else:
                n_e = np.full(len(corners), per)
            extra = [c + (n - c) * np.arange(1, k) / k for c, n, k in zip(corners, nxt, n_e)]
            s = np.sort(np.concatenate([corners] + extra))
        cx, cy = curve.point(s)
        curve.cache[key] = (s, cx, cy)
        return s, cx, cy

    def _curve_min(self, curve: Curve, qx: np.ndarray, qy: np.ndarray, fine: bool,
                   cap: np.ndarray | None = None) -> np.ndarray:
        """min over the curve of B(c - q) for every query point q (exact where it is below
        ``cap``, the value under which it matters). A piece is evaluated only at the points q
        where its shadow (a disc bounds it) can meet the curve moved by -q, where its lowest
        point is below the cap and below the best sample of the lower pieces; elsewhere it
        adds nothing to the minimum (a point no piece reaches keeps +inf)."""
        out = np.full(qx.shape, np.inf)
        reach = self._reach(curve, qx, qy)                    # (pieces, points)
        live = np.nonzero(reach.any(axis=0))[0]
        if not len(live):
            return out
        s, cx, cy = self._samples(curve, fine)
        qx, qy, reach = qx[live], qy[live], reach[:, live]
        cap = None if cap is None else cap[live]
        res = np.empty(len(live))
        step = max(1, _CHUNK_ELEMS // len(s))
        low = self._piece_low
        order = [int(k) for k in np.argsort(low, kind="stable")]
        for a in range(0, len(qx), step):
            px, py = qx[a:a + step], qy[a:a + step]
            vals = np.full((len(s), len(px)), np.inf)
            use: list[tuple[list[int], np.ndarray | None]] = []   # (pieces, their columns)
            for k in order:
                cols = reach[k, a:a + step].copy()
                if cap is not None:
                    cols &= low[k] < cap[a:a + step]    # else h - B <= h - low_k <= out
                if use:
                    # the pieces are in order of their lowest point; one whose lowest point is
                    # above every point's best sample so far is left out for the whole block
                    bound = vals.min(axis=0)
                    if cap is not None:
                        bound = np.minimum(bound, cap[a:a + step])
                    if low[k] >= bound.max():
                        break
                if not cols.any():
                    continue
                idx = None if cols.all() else np.nonzero(cols)[0]
                kx, ky = (px, py) if idx is None else (px[idx], py[idx])
                # the samples the piece can reach from some of these points: within its shadow
                # disc's radius of the box its centre spans over them
                cen, rad = self._shadows[0][k], self._shadows[1][k]
                gx = np.maximum(np.maximum(cen[0] + kx.min() - cx, cx - cen[0] - kx.max()), 0.0)
                gy = np.maximum(np.maximum(cen[1] + ky.min() - cy, cy - cen[1] - ky.max()), 0.0)
                rows = gx * gx + gy * gy <= rad * rad
                # ... and within the piece's capsule (its shadow lies within rho of its projected
                # axis) moved by the box's centre, widened by the box's half-diagonal
                e0, e1, rho = self._capsules[k]
                hx, hy = 0.5 * (kx.max() - kx.min()), 0.5 * (ky.max() - ky.min())
                ox, oy = e0[0] + 0.5 * (kx.max() + kx.min()), e0[1] + 0.5 * (ky.max() + ky.min())
                rows &= _seg_dist(cx - ox, cy - oy, e1[0] - e0[0], e1[1] - e0[1]) <= \
                    rho + math.hypot(hx, hy) + _BOUND_SLACK * (1.0 + rho)
                rows = np.nonzero(rows)[0]
                # in blocks of rows that keep the temporaries in cache (same values)
                nb = max(1, _CACHE_ELEMS // len(kx))
                for r0 in range(0, len(rows), nb):
                    rb = rows[r0:r0 + nb]
                    v = self.peg.lower_sep(cx[rb, None], cy[rb, None], kx[None, :], ky[None, :],
                                           [k])
                    sub = rb if idx is None else np.ix_(rb, idx)
                    vals[sub] = np.minimum(vals[sub], v)
                if idx is None and use and use[-1][1] is None:
                    use[-1][0].append(k)              # all columns: one call for them
                else:
                    use.append(([k], idx))

            def f(t, px=px, py=py, use=use):
                x, y = curve.point(t)
                if len(use) == 1 and use[0][1] is None:
                    return self.peg.lower_sep(x, y, px, py, use[0][0])
                v = np.full(np.shape(t), np.inf)
                for pieces, idx in use:
                    if idx is None:
                        _min_into(v, None, self.peg.lower_sep(x, y, px, py, pieces))
                    else:
                        _min_into(v, idx, self.peg.lower_sep(x[..., idx], y[..., idx], px[idx],
                                                             py[idx], pieces))
                return v
            if not fine:
                # both candidates' brackets searched in one pass (rows of (2, points) arrays:
                # f is elementwise, so each search takes the same steps as alone, in half the
                # calls); the minimum over both rows is the minimum of the two searches
                j = np.stack(_candidates(vals, 2))
                lo = s[(j - 1) % len(s)] - (j == 0)
                hi = s[(j + 1) % len(s)] + (j == len(s) - 1)
                res[a:a + step] = _golden_min(f, lo, hi, vals.min(axis=0)).min(axis=0)
            else:
                res[a:a + step] = _zoom_min(f, s, vals, 4)
        out[live] = res
        return out

    @cached_property
    def _shadows(self) -> tuple[np.ndarray, np.ndarray]:
        """Discs (centres (pieces, 2) relative to O_p, radii) holding each piece's vertical
        shadow: a vertical line outside a piece's disc misses the piece."""
        rot = self.peg.rot
        centres, radii = [], []
        for pc in self.peg_model.pieces:
            if pc.radius is None:
                v = np.vstack([np.column_stack([pc.poly, np.full(len(pc.poly), z)])
                               for z in (pc.z0, pc.z1)]) @ rot[:2].T
                c = v.mean(axis=0)
                r = float(np.hypot(*(v - c).T).max())
            else:
                e = np.array([[pc.center[0], pc.center[1], z] for z in (pc.z0, pc.z1)]) @ rot[:2].T
                c = e.mean(axis=0)
                r = 0.5 * float(np.hypot(*(e[1] - e[0]))) + pc.radius
            centres.append(c)
            radii.append(r * (1.0 + 1e-9) + 1e-6)
        return np.array(centres), np.array(radii)

    @cached_property
    def _capsules(self) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """Per piece (projected axis ends relative to O_p (2,), radius): the piece's vertical
        shadow lies within the radius of that segment (a cylinder: its end centres and radius;
        a prism: its corners' mean at either end and their largest distance from it)."""
        rot = self.peg.rot
        out = []
        for pc in self.peg_model.pieces:
            if pc.radius is None:
                c = pc.poly.mean(axis=0)
                rho = float(np.hypot(*(pc.poly - c).T).max())
            else:
                c, rho = np.asarray(pc.center, dtype=float), float(pc.radius)
            e = np.array([[c[0], c[1], z] for z in (pc.z0, pc.z1)]) @ rot[:2].T
            out.append((e[0], e[1], rho * (1.0 + 1e-9) + 1e-6))
        return out

    def _reach(self, curve: Curve, qx: np.ndarray, qy: np.ndarray) -> np.ndarray:
        """(pieces, points) bool: may piece k meet the curve moved by -q (its shadow disc comes
        within its radius of the curve)? False only where it certainly does not."""
        centres, radii = self._shadows
        px = centres[:, 0, None] + qx[None, :]
        py = centres[:, 1, None] + qy[None, :]
        rad = radii[:, None]
        if curve.poly is None:
            d = np.hypot(px - curve.center[0], py - curve.center[1])
            out = np.abs(d - curve.radius) <= rad
            # a piece's shadow lies within its capsule's radius of its projected axis: the
            # circle meets the capsule only if its radius is between the axis' nearest
            # distance from the centre minus that radius and its farthest plus it
            for k, (e0, e1, r) in enumerate(self._capsules):
                ax, ay = e0[0] + qx - curve.center[0], e0[1] + qy - curve.center[1]
                bx, by = e1[0] + qx - curve.center[0], e1[1] + qy - curve.center[1]
                dmin = _seg_dist(-ax, -ay, e1[0] - e0[0], e1[1] - e0[1])
                dmax = np.maximum(np.hypot(ax, ay), np.hypot(bx, by))
                out[k] &= (dmin - r <= curve.radius) & (curve.radius <= dmax + r)
            return out
        if curve._geom[3]:                     # convex: |mitred offset| <= the distance
            return np.abs(curve.dist_out(px, py)) <= rad
        r_in, r_out = curve.ring_bounds()
        d = np.hypot(px - curve.center[0], py - curve.center[1])
        return (d <= r_out + rad) & (d >= r_in - rad)

    def _extreme_terms(self, qx: np.ndarray, qy: np.ndarray, fine: bool,
                       out: np.ndarray) -> None:
        """out = max(out, max over peg corners / end circles over face interiors of
        T(p + q) - p_z), in place; a point is tried only at the query points where it can
        exceed ``out`` (T is at most the face's top there)."""
        pts, circles = self.peg.extreme
        faces = self.hole.faces
        tops = [_face_top(f) for f in faces]
        if len(pts):
            step = max(1, _CHUNK_ELEMS // len(pts))
            for a in range(0, len(qx), step):             # all corners at once, per block
                ob = out[a:a + step]
                for f, top in zip(faces, tops):
                    # the (corner, point) pairs where the corner can exceed out (the others
                    # give at most out there: leaving them out does not change the maximum)
                    pair = top - pts[:, 2, None] + _BOUND_SLACK > ob[None, :]
                    n_pair = int(np.count_nonzero(pair))
                    if not n_pair:
                        continue
                    if n_pair > pair.size // 2:           # most pairs: the dense product
                        use = pair.any(axis=1)
                        pu = pts[use]
                        px = pu[:, 0, None] + qx[None, a:a + step]
                        py = pu[:, 1, None] + qy[None, a:a + step]
                        v = (f.value(px, py) - pu[:, 2, None]).max(axis=0)
                        np.maximum(ob, v, out=ob)
                    else:
                        ci, qi = np.nonzero(pair)
                        v = f.value(pts[ci, 0] + qx[a + qi], pts[ci, 1] + qy[a + qi]) - pts[ci, 2]
                        np.maximum.at(ob, qi, v)
        for idx, (c, u, w, r) in enumerate(circles):
            if idx % 2 == 1 and not self._use_top_circles:
                continue                      # a top end circle can never be the first contact
            low = _circle_low(c, u, w, r)
            for f, top in zip(faces, tops):
                keep = top - low[2] + _BOUND_SLACK > out
                if f.chamfer_of is not None:
                    # the circle's points are within r (horizontally) of its centre and the
                    # offset distance is 1-Lipschitz: T on them is at most the chamfer's height
                    # at the centre's distance + r, and -inf if that distance is beyond the
                    # chamfer's band by more than r
                    dc = f.chamfer_of.dist_out(c[0] + qx, c[1] + qy)
                    k_ch = f.chamfer_d / f.chamfer_w
                    t_max = np.minimum(top, -f.chamfer_d + k_ch * (dc + r))
                    keep &= (dc + r + _BOUND_SLACK >= 0.0) & (dc - r - _BOUND_SLACK <= f.chamfer_w)
                    keep &= t_max - low[2] + _BOUND_SLACK * (1.0 + k_ch) > out
                sel = _where(keep)
                if sel is None:
                    sx, sy = qx, qy
                elif not len(sel):
                    continue
                else:
                    sx, sy = qx[sel], qy[sel]
                if f.chamfer_of is None:      # flat face: the circle's lowest point, if over it
                    v = f.value(low[0] + sx, low[1] + sy) - low[2]
                else:
                    v = -self._circle_face_min(f, c, u, w, r, sx, sy, fine)
                if sel is None:
                    np.maximum(out, v, out=out)
                else:
                    out[sel] = np.maximum(out[sel], v)

    @staticmethod
    def _circle_face_min(f, c, u, w, r, qx, qy, fine: bool) -> np.ndarray:
        """min over the end circle (c, u, w, r) of -(T(p + q) - p_z) on chamfer face f."""
        k = 256 if fine else 48
        phi = 2 * math.pi * np.arange(k) / k

        def g_of(t):
            ct, st = np.cos(t), np.sin(t)
            px = c[0] + r * (ct * u[0] + st * w[0])
            py = c[1] + r * (ct * u[1] + st * w[1])
            pz = c[2] + r * (ct * u[2] + st * w[2])
            return -(f.value(px + qx, py + qy) - pz)
        vals = g_of(phi[:, None])                  # (k, points) in one pass
        j = np.argmin(vals, axis=0)
        d = 2 * math.pi / k
        return _golden_min(g_of, phi[j] - d, phi[j] + d, vals[j, np.arange(len(qx))])


_BOUND_SLACK = 1e-9           # mm: the bounds above are exact; this covers their rounding
_FIRST_CORNERS = 8            # the lowest corners tried first (a first lower bound of z*)


def _seg_dist(px, py, ux: float, uy: float) -> np.ndarray:
    """Distance from the points (px, py) to the segment from the origin to (ux, uy)."""
    uu = ux * ux + uy * uy
    t = np.clip((px * ux + py * uy) / uu, 0.0, 1.0) if uu > 0 else 0.0
    return np.hypot(px - t * ux, py - t * uy)


def _circle_low(c: np.ndarray, u: np.ndarray, w: np.ndarray, r: float) -> np.ndarray:
    """Lowest point (3,) of the circle c + r (cos t u + sin t w)."""
    g = np.array([u[2], w[2]])
    n = np.linalg.norm(g)
    return c - r * (g[0] * u + g[1] * w) / n if n > 1e-15 else c


def _min_into(dst: np.ndarray, idx: np.ndarray | None, v: np.ndarray) -> None:
    """dst = min(dst, v) on the columns ``idx`` of dst's last axis (all when None)."""
    if idx is None:
        np.minimum(dst, v, out=dst)
    else:
        dst[..., idx] = np.minimum(dst[..., idx], v)


def _where(mask: np.ndarray) -> np.ndarray | None:
    """Indices where ``mask`` holds, None when it holds everywhere."""
    if mask.all():
        return None
    return np.nonzero(mask)[0]


def _face_top(f) -> float:
    """The largest height T reaches on face ``f`` (mm)."""
    if f.chamfer_of is not None:
        return -f.chamfer_d + f.chamfer_d / f.chamfer_w * f.chamfer_w
    return f.height


def _candidates(vals: np.ndarray, n: int) -> list[np.ndarray]:
    """Indices (per column) of the n smallest local minima of each column (periodic)."""
    if n == 1:
        return [np.argmin(vals, axis=0)]
    order = _smallest(_local_minima(vals), n)
    return [order[i] for i in range(len(order))]


def _local_minima(vals: np.ndarray) -> np.ndarray:
    """``vals`` (samples x points) where a sample is a local minimum of its column (periodic:
    the first and last samples are neighbours; ties count as minima), +inf elsewhere. The same
    comparisons as against ``np.roll(vals, +-1, axis=0)``, on slices (no rolled copies)."""
    n = vals.shape[0]
    if n < 3:
        prev, nxt = np.roll(vals, 1, axis=0), np.roll(vals, -1, axis=0)
        return np.where((vals <= prev) & (vals <= nxt), vals, np.inf)
    keep = np.empty(vals.shape, dtype=bool)
    np.less_equal(vals[1:-1], vals[:-2], out=keep[1:-1])
    keep[1:-1] &= vals[1:-1] <= vals[2:]
    keep[0] = (vals[0] <= vals[-1]) & (vals[0] <= vals[1])
    keep[-1] = (vals[-1] <= vals[-2]) & (vals[-1] <= vals[0])
    out = np.full(vals.shape, np.inf)
    np.copyto(out, vals, where=keep)
    return out


def _smallest(masked: np.ndarray, n: int) -> np.ndarray:
    """(n, columns) row indices of each column's n smallest values, ties to the lower index
    (the set a stable argsort's first n rows hold, in increasing index order; the callers
    use the set only). A partition and a cumulative count instead of a full sort."""
    rows = masked.shape[0]
    if n >= rows:
        return np.argsort(masked, axis=0, kind="stable")[:n]
    if n <= _SMALLEST_BY_ARGMIN:
        return _smallest_by_argmin(masked, n)
    kth = np.partition(masked, n - 1, axis=0)[n - 1]
    less = masked < kth
    eq = masked == kth
    sel = less | (eq & (np.cumsum(eq, axis=0) <= n - less.sum(axis=0)))
    return np.nonzero(sel.T)[1].reshape(masked.shape[1], n).T


_SMALLEST_BY_ARGMIN = 4       # _smallest: up to this many rows by repeated argmin


def _smallest_by_argmin(masked: np.ndarray, n: int) -> np.ndarray:
    """(n, columns): each column's n smallest values' row indices, ties to the lower index --
    the set of :func:`_smallest` (a stable argsort's first n rows), by n passes of argmin
    (which takes the first of equal values), each pass's row set to +inf for the next. Once a
    column's values left are all +inf, argmin may return a row already taken (set to +inf
    itself); the stable order goes on with the lowest row not taken, which is at most the
    pass number. Rows come in pick order (callers use the set only).

    The passes run on a transposed copy (a column a row): argmin along the last, contiguous
    axis, where along the first numpy copies the array on every call (the same indices)."""
    work = masked.T.copy()              # C order: each column of masked a contiguous row
    cols = np.arange(masked.shape[1])
    out = np.empty((n, masked.shape[1]), dtype=np.intp)
    for i in range(n):
        k = np.argmin(work, axis=1)
        if i:
            taken = (out[:i] == k[None, :]).any(axis=0)
            if taken.any():
                tc = np.nonzero(taken)[0]
                free = ~(np.arange(i + 1)[:, None, None] == out[None, :i, tc]).any(axis=1)
                k[tc] = np.argmax(free, axis=0)
        out[i] = k
        if i + 1 < n:
            work[cols, k] = np.inf
    return out


def _zoom_min(f, s: np.ndarray, vals: np.ndarray, ncand: int, levels: int = 5,
              m: int = 17) -> np.ndarray:
    """Refine the ``ncand`` best local minima of sampled ``vals`` (samples x points) of a
    periodic function f(t) (period 1, samples at ``s``) by repeated resampling of the bracket
    [t - dt, t + dt] around each candidate with ``m`` points (factor (m-1)/2 per level).
    A point with fewer finite sampled minima fills its slots with the first samples' brackets
    (the sort order): they catch a contact narrower than the sample spacing next to a
    polygon's first corner, so they stay."""
    n, g = vals.shape
    order = _smallest(_local_minima(vals), ncand)                        # (c, g)
    best = vals.min(axis=0)
    t = s[order]                                                          # (c, g)
    lo = s[(order - 1) % n] - (order == 0)
    hi = s[(order + 1) % n] + (order == n - 1)
    dt = np.maximum(t - lo, hi - t)
    u = np.linspace(-1.0, 1.0, m)[:, None, None]
    ci, gi = np.indices(t.shape)                  # gather each (candidate, point)'s best row
    for _ in range(levels):
        tt = t[None] + u * dt[None]                                       # (m, c, g)
        v = f(tt)
        k = np.argmin(v, axis=0)
        t = tt[k, ci, gi]
        best = np.minimum(best, v[k, ci, gi].min(axis=0))
        dt = dt * 2.0 / (m - 1)
    return best


def _golden_min(f, lo: np.ndarray, hi: np.ndarray, start: np.ndarray) -> np.ndarray:
    """Vectorised golden-section minimum of f on [lo, hi] (per element); never above start."""
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    c = b - GOLD * (b - a)
    d = a + GOLD * (b - a)
    fc, fd = f(c), f(d)
    best = np.minimum(start, np.minimum(fc, fd))
    for _ in range(CSPACE_GOLDEN_ITERS):
        left = fc < fd                        # minimum in [a, d]
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        g = GOLD * (b - a)
        new = np.where(left, b - g, a + g)    # the new inner point: c on the left, d on the right
        nc = np.where(left, new, d)
        nd = np.where(left, c, new)
        fnew = f(new)
        fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
        c, d = nc, nd
        best = np.minimum(best, fnew)
    return best


def heightmap(pair_or_scene, orientation: Orientation | None, xs, ys, *,
              layers: int | None = None, fine: bool = False) -> np.ndarray:
    """z* on the grid xs x ys (hole frame, mm): array (len(ys), len(xs)); row i is y = ys[i].

    ``pair_or_scene``: a :class:`PairFeatures` (with ``orientation``) or a :class:`Scene`
    (``orientation`` None keeps the scene's, otherwise the scene is re-posed).
    """
    if isinstance(pair_or_scene, Scene):
        scene = pair_or_scene if orientation is None else pair_or_scene.with_orientation(orientation)
    else:
        scene = Scene.from_pair(pair_or_scene, orientation or Orientation(), layers)
    gx, gy = np.meshgrid(np.asarray(xs, dtype=float), np.asarray(ys, dtype=float))
    return scene.zstar(gx, gy, fine=fine)
