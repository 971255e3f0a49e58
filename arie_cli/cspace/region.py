"""The ARIE test in R^3 (x, y, z) at one fixed orientation.

:func:`test_region(scene, *, friction, grid_n=CSPACE_GRID_N, window_mm=None, layer=0)
-> RegionTest`

1. z* on a grid centred where L_p is above the hole axis (hole frame, mm).
2. Stable point: the grid minimum refined on the exact z* (``fine=True``) by batched cutting
   planes (:func:`refine_min`); strictness (z* rises in every direction 5 um away). A jump
   (z* rising as much 0.5 um away as 5 um away) means a vertical C-wall; if the lower end of
   the stage's layer is then wholly below the rim, the peg has fallen into the bore and
   wedges (two-point contact) -- not an ARIE; otherwise the peg is held at the mouth with
   other parts against the bore walls (polygon corners, lower layers of a stepped shaft).
3. Basin: steepest descent on the grid (8 neighbours); with friction mu a start moves only
   where it slides (:func:`slides`: the slope exceeds mu on a smooth slope, by more in a
   valley where two contacts squeeze the peg). Sinks within 2.5 cells of the stable point
   count as reaching it.
4. Capture radius: the largest radius about the hole axis such that every start of L_p inside
   it is in the basin; the grid estimate is refined along 72 rays where the first failing
   cell is a stuck start: frictionless, by intersecting the ray with the mouth curve (a stuck
   start rests on the top face: Theorem 1); with friction, by bisection on "can move"
   (z* drops by more than mu x 10 um within 10 um).

:func:`refine_min(scene, x0, scale, xtol)` -- the exact local minimum of z* near x0 (also the
local push of the rotate-back schedule: it accepts only descending steps).
:func:`box_lp_min(c, gx, gy)` -- its cutting-plane LP, solved exactly in numpy.
:func:`end_below_rim(scene, layer, z)` -- the peg counts as inserted past ``layer``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from arie_cli.cspace.heightmap import Scene
from arie_cli.tolerances import (
    CSPACE_COARSE_XTOL_MM, CSPACE_FLAT_SLOPE, CSPACE_GRID_MARGIN, CSPACE_GRID_N, CSPACE_REFINE_XTOL_MM,
    CSPACE_ROTATE_BACK_XTOL_MM,
    CSPACE_STRICT_RISE_MM, CSPACE_WEDGE_JUMP_MM,
)

_DIRS16 = np.array([[math.cos(a), math.sin(a)] for a in np.arange(16) * math.pi / 8])
_STRICT_PROBE_MM = 5e-3


@dataclass(frozen=True)
class HeightGrid:
    """z*[i, j] at (xs[j], ys[i]) (mm) and the basin mask (True: descends to the stable point)."""

    xs: np.ndarray
    ys: np.ndarray
    z: np.ndarray
    basin: np.ndarray


@dataclass(frozen=True)
class RegionTest:
    exists: bool
    reason: str
    stable_point_mm: tuple[float, float, float] | None     # O_p, hole frame
    lowest_point_depth_mm: float | None                     # depth of L_p below the mouth plane
    capture_radius_mm: float | None                         # about the hole axis, of L_p
    lowest_offset_mm: tuple[float, float, float]            # L_p - O_p, hole frame
    grid: HeightGrid | None
    # None: the capture radius is about the hole axis, for L_p (the paper's). Otherwise the
    # O_p (x, y) the capture disc is about (a non-convex mouth, ``capture="basin"``)
    capture_centre_mm: tuple[float, float] | None = None


def fine_z(scene: Scene, pts: np.ndarray) -> np.ndarray:
    pts = np.atleast_2d(pts)
    return scene.zstar(pts[:, 0], pts[:, 1], fine=True)


def refine_min(scene: Scene, x0: np.ndarray, scale: float, xtol: float = CSPACE_REFINE_XTOL_MM,
               planes: bool = True) -> tuple[np.ndarray, float]:
    """Local minimum of the exact z* near ``x0`` (a vertex of the C-surface).

    Batched cutting planes in a shrinking trust region: each iteration evaluates z* (fine) at
    33 points of a disk of radius rho about the current point and at their +x/+y neighbours
    (one vectorised call), takes each point's plane (value, finite-difference gradient) and
    solves the LP  min t  s.t.  t >= z_k + g_k . (x - p_k),  |x - q|_inf <= rho
    (:func:`box_lp_min`). The step is accepted if z* decreases; rho shrinks to twice the step
    (or by 4 if rejected) until it is below ``xtol``.

    ``planes=False``: the same trust-region search on the 33 points alone (no gradients, no
    LP; a third of the evaluations per iteration) -- for the callers that need a descent to a
    local minimum to ``xtol`` but not the vertex to 1e-7 mm: the rotate-back's local push and
    the depth of the yaw sweep. On the part library the planes' point wins about one
    iteration in six; the pattern alone reaches the same minima within ``xtol``."""
    q = np.asarray(x0, dtype=float)
    zq = float(fine_z(scene, q)[0])
    rho = float(scale)
    ring = _REFINE_RING
    for _ in range(40):
        if rho < xtol:
            break
        pts = q + rho * ring
        n = len(pts)
        if planes:
            eps = max(1e-3 * rho, 2e-6)
            z = fine_z(scene, np.vstack([pts, pts + [eps, 0.0], pts + [0.0, eps]]))
            with np.errstate(invalid="ignore"):      # inf - inf where no probe touches: nan, not ok
                zk, gx, gy = z[:n], (z[n:2 * n] - z[:n]) / eps, (z[2 * n:] - z[:n]) / eps
            ok = np.isfinite(zk) & np.isfinite(gx) & np.isfinite(gy)
        else:
            zk = fine_z(scene, pts)
            ok = np.isfinite(zk)
        k0 = int(np.argmin(np.where(ok, zk, np.inf)))
        cand, zc = pts[k0], zk[k0]
        if planes and ok.sum() >= 3:
            # in u = (x - q) / rho on [-1, 1]^2 the plane of sample k (p_k = q + rho ring_k) is
            # z_k - rho g_k . ring_k + rho g_k . u
            gxo, gyo = gx[ok], gy[ok]
            c = zk[ok] - rho * (gxo * ring[ok, 0] + gyo * ring[ok, 1])
            u, _ = box_lp_min(c, rho * gxo, rho * gyo)
            xl = q + rho * u
            zl = float(fine_z(scene, xl)[0])
            if zl < zc:
                cand, zc = xl, zl
        if zc < zq - 1e-13:
            step = float(np.hypot(*(cand - q)))
            q, zq = np.asarray(cand, dtype=float), float(zc)
            rho = max(min(rho, 2.0 * step), rho / 8.0)
        else:
            rho /= 4.0
    return q, zq


def pushed_aside(scene: Scene, q: np.ndarray, z: float, reach_mm: float = 0.5) -> np.ndarray:
    """Where a turn leaves a peg that was at O_p (x, y, z) = (``q``, ``z``) before it, x and y
    floating: the nearest point of the region (x, y, z* >= z) to it, i.e. the peg pushed out of
    the material the turn moved it into -- sideways by a bore wall, up by the top face or the rim,
    whichever is the shorter way (a quasi-static contact takes the least displacement). Searched
    on 32 directions at radii from 1 um to ``reach_mm``, then refined about the best; returns
    O_p (x, y) (``q`` itself where the turn moved nothing into the material)."""
    q = np.asarray(q, dtype=float)
    z0 = float(fine_z(scene, q)[0])
    if not z0 > z + 1e-9:
        return q
    best, cost = q, (z0 - z) ** 2
    dirs = np.array([[math.cos(a), math.sin(a)] for a in np.arange(32) * math.pi / 16])
    radii = reach_mm * 0.5 ** np.arange(12)[::-1]
    pts = (q[None, None, :] + radii[:, None, None] * dirs[None, :, :]).reshape(-1, 2)
    zz = fine_z(scene, pts)
    c = np.sum((pts - q) ** 2, axis=1) + np.maximum(zz - z, 0.0) ** 2
    k = int(np.argmin(c))
    if c[k] < cost:
        best, cost = pts[k], float(c[k])
    rho = float(np.hypot(*(best - q))) / 2.0 or 1e-3
    for _ in range(30):                  # pattern search on the same cost about the best
        if rho < CSPACE_ROTATE_BACK_XTOL_MM:
            break
        cand = best + rho * _DIRS16
        zc = fine_z(scene, cand)
        cc = np.sum((cand - q) ** 2, axis=1) + np.maximum(zc - z, 0.0) ** 2
        k = int(np.argmin(cc))
        if cc[k] < cost:
            best, cost = cand[k], float(cc[k])
        else:
            rho /= 2.0
    return best


def descend(scene: Scene, x0: np.ndarray, friction: float, step_mm: float = 0.02,
            xtol: float = CSPACE_ROTATE_BACK_XTOL_MM, max_moves: int = 400) -> tuple[np.ndarray, float, float, bool]:
    """Where a peg pushed straight down from O_p (x, y) = ``x0`` comes to rest (x and y floating,
    Coulomb friction ``friction``): a quasi-static walk down the exact z*. Each move probes z* in
    16 directions at radius rho and goes to the lowest probe if the peg slides there
    (:func:`slides`: the descent slope against the rises square to it, as the basin test of
    :func:`test_region` uses); otherwise rho halves, down to ``xtol``.

    Returns (O_p xy, z*, path, held): ``path`` is the length of the walk (mm, 0 when the peg
    never slid); ``held`` is True when the walk ended held by friction (z* still falls within
    ``xtol`` but too gently to slide), False at a local minimum of z* to ``xtol`` (a flat floor
    counts as one). With ``friction`` 0 the walk is the way of steepest descent.
    Unlike a straight segment from x0 to the local minimum, the walk follows the way the peg
    goes: a rotate-back step can lift the peg onto a ridge it then leaves sideways."""
    q = np.asarray(x0, dtype=float)
    zq = float(fine_z(scene, q)[0])
    rho, path, held = float(step_mm), 0.0, False
    for _ in range(max_moves):
        if rho < xtol or not math.isfinite(zq):
            break
        zp = fine_z(scene, q + rho * _DIRS16)
        k = int(np.argmin(zp))
        if not zp[k] < zq - 1e-12:
            rho, held = rho / 2.0, False
            continue
        descent = (zq - zp[k]) / rho
        left, right = (zp[(k + 4) % 16] - zq) / rho, (zp[(k - 4) % 16] - zq) / rho
        if not bool(slides(np.array([descent]), np.array([left]), np.array([right]), friction)[0]):
            rho, held = rho / 2.0, True
            continue
        q, zq, path = q + rho * _DIRS16[k], float(zp[k]), path + rho
    return q, zq, path, held


_REFINE_RING = np.vstack([[0.0, 0.0], _DIRS16, 0.5 * _DIRS16[::2], 0.25 * _DIRS16[::2]])
_CORNERS = np.array([[-1.0, -1.0], [1.0, -1.0], [-1.0, 1.0], [1.0, 1.0]])
_LP_SETS: dict[int, tuple[np.ndarray, ...]] = {}


def _lp_index_sets(n: int) -> tuple[np.ndarray, ...]:
    got = _LP_SETS.get(n)
    if got is None:
        pi, pj = np.triu_indices(n, 1)
        tri = np.array(list(itertools.combinations(range(n), 3)), dtype=np.intp).reshape(-1, 3)
        got = _LP_SETS[n] = (pi, pj, tri[:, 0], tri[:, 1], tri[:, 2])
    return got


def _envelope(c: np.ndarray, gx: np.ndarray, gy: np.ndarray, u: np.ndarray) -> np.ndarray:
    return (c[None, :] + gx[None, :] * u[:, 0, None] + gy[None, :] * u[:, 1, None]).max(axis=1)


def box_lp_min(c, gx, gy) -> tuple[np.ndarray, float]:
    """``(u, t)``: the minimum t of f(u) = max_k (c_k + gx_k u_x + gy_k u_y) over the box
    |u|_inf <= 1 and a point u where it is attained -- the LP  min t  s.t.  t >= c_k + g_k . u,
    solved exactly (no scipy on the analysis path).

    f is convex and piecewise linear, so its minimum over the box is attained at a vertex of
    the arrangement: where three planes are equal, where two are equal on an edge of the box,
    or at a corner. Every such point is a candidate and f is evaluated at the candidates in
    one vectorised pass (three-plane points only where the three planes' common value is below
    the best corner / edge value: only those can improve). Ties keep the first candidate in a
    fixed order (corners, edges, three-plane points), so the result is deterministic."""
    c = np.asarray(c, dtype=float)
    gx = np.asarray(gx, dtype=float)
    gy = np.asarray(gy, dtype=float)
    pi, pj, ta, tb, tc = _lp_index_sets(len(c))
    dc, dx, dy = c[pj] - c[pi], gx[pj] - gx[pi], gy[pj] - gy[pi]
    cand = [_CORNERS]
    with np.errstate(divide="ignore", invalid="ignore"):     # parallel planes: inf / nan, dropped
        for s in (-1.0, 1.0):
            cand.append(np.column_stack([np.full(len(dc), s), -(dc + dx * s) / dy]))   # on u_x = s
            cand.append(np.column_stack([-(dc + dy * s) / dx, np.full(len(dc), s)]))   # on u_y = s
        u = np.vstack(cand)
        u = np.clip(u[(np.abs(u) <= 1.0 + 1e-9).all(axis=1)], -1.0, 1.0)
        val = _envelope(c, gx, gy, u)
        k = int(np.argmin(val))
        best_u, best = u[k], float(val[k])
        # three planes equal: (g_b - g_a) . u = c_a - c_b and (g_c - g_a) . u = c_a - c_c
        a1, b1, r1 = gx[tb] - gx[ta], gy[tb] - gy[ta], c[ta] - c[tb]
        a2, b2, r2 = gx[tc] - gx[ta], gy[tc] - gy[ta], c[ta] - c[tc]
        det = a1 * b2 - a2 * b1
        ux, uy = (r1 * b2 - r2 * b1) / det, (a1 * r2 - a2 * r1) / det
        t = c[ta] + gx[ta] * ux + gy[ta] * uy
        keep = (np.abs(ux) <= 1.0 + 1e-9) & (np.abs(uy) <= 1.0 + 1e-9) & (t < best)
    if keep.any():
        u3 = np.clip(np.column_stack([ux[keep], uy[keep]]), -1.0, 1.0)
        v3 = _envelope(c, gx, gy, u3)
        k = int(np.argmin(v3))
        if v3[k] < best:
            best_u, best = u3[k], float(v3[k])
    return best_u, best


def end_below_rim(scene: Scene, layer: int, z: float) -> bool:
    """True when the whole lower end face of peg ``layer`` is below the bore's rim with O_p at
    height ``z`` (the peg counts as inserted past that layer's shoulder)."""
    if not math.isfinite(z):
        return True
    rot = scene.peg.rot
    top = -np.inf
    for p in scene.peg_model.pieces:
        if p.layer != layer:
            continue
        if p.radius is None:
            q = np.column_stack([p.poly, np.full(len(p.poly), p.z0)]) @ rot.T
            top = max(top, float(q[:, 2].max()))
        else:
            c = rot @ np.array([p.center[0], p.center[1], p.z0])
            top = max(top, float(c[2] + p.radius * math.hypot(rot[2, 0], rot[2, 1])))
    return z + top < scene.hole.rim_height - 1e-9


def _grid_basin(z: np.ndarray, h: float, friction: float, target: tuple[int, int]
                ) -> tuple[np.ndarray, np.ndarray]:
    """Steepest-descent basin on the grid: (cells whose descent ends within 2.5 cells of
    ``target``, stuck cells). A cell moves when its descent slope exceeds mu; the slope is the
    larger of the steepest one-sided neighbour difference and the norm of the min-norm point of
    {g : g . u_k <= d_k} (the sub-differential seen by the 8 one-sided differences d_k), which
    recovers the slope along a crease that no grid direction follows."""
    ny, nx = z.shape
    zz = np.where(np.isfinite(z), z, -1e300)
    idx = np.arange(nx * ny).reshape(ny, nx)
    best_slope = np.zeros_like(z)
    ptr = idx.copy()
    ring = np.zeros((8,) + z.shape)            # descent slope toward each neighbour, by angle
    pad = np.pad(zz, 1, constant_values=np.inf)
    pidx = np.pad(idx, 1, constant_values=-1)
    dirs, dks = [], []
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == 0 and dj == 0:
                continue
            dist = h * math.hypot(di, dj)
            nb = pad[1 + di:1 + di + ny, 1 + dj:1 + dj + nx]
            slope = (zz - nb) / dist
            better = slope > best_slope
            k8 = int(round(math.atan2(di, dj) / (math.pi / 4))) % 8
            ring[k8] = np.where(np.isfinite(nb), slope, -np.inf)
            best_slope = np.where(better, slope, best_slope)
            ptr = np.where(better, pidx[1 + di:1 + di + ny, 1 + dj:1 + dj + nx], ptr)
            dirs.append((dj / math.hypot(di, dj), di / math.hypot(di, dj)))
            dks.append(np.where(np.isfinite(nb), -slope, 1e300))
    if friction > CSPACE_FLAT_SLOPE:
        best_slope = np.maximum(best_slope, _minnorm_slope(np.array(dirs), np.array(dks)))
    k = np.argmax(ring, axis=0)                # the steepest way down; its two normals:
    left = np.take_along_axis(ring, ((k + 2) % 8)[None], axis=0)[0]
    right = np.take_along_axis(ring, ((k - 2) % 8)[None], axis=0)[0]
    stuck = ~slides(best_slope, -left, -right, friction)
    ptr = np.where(stuck, idx, ptr).ravel()
    for _ in range(int(math.ceil(math.log2(nx * ny))) + 2):
        ptr = ptr[ptr]
    si, sj = np.divmod(ptr, nx)
    near = np.hypot(si - target[0], sj - target[1]) <= 2.5
    return near.reshape(ny, nx) & np.isfinite(z), stuck


def _grid_sink(z: np.ndarray, start: tuple[int, int]) -> tuple[int, int]:
    """The grid cell where steepest descent (8 neighbours, frictionless) from ``start`` ends."""
    ny, nx = z.shape
    i, j = start
    for _ in range(z.size):
        best, bi, bj = 0.0, i, j
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, b = i + di, j + dj
                if (di or dj) and 0 <= a < ny and 0 <= b < nx and np.isfinite(z[a, b]):
                    s = (z[i, j] - z[a, b]) / math.hypot(di, dj)
                    if s > best:
                        best, bi, bj = s, a, b
        if (bi, bj) == (i, j):
            break
        i, j = bi, bj
    return i, j


def slides(descent, rise_left, rise_right, friction: float) -> np.ndarray:
    """Does a peg pushed straight down slide where z* falls at slope ``descent`` along the way
    down and rises at slopes ``rise_left`` / ``rise_right`` square to it on either side?

    On a smooth slope (neither side rises) this is descent > mu. In a valley (a crease of z*,
    two contacts: a tilted round end on the rim at both chord ends) the two contact normals
    squeeze the peg. Sliding along the floor at slope s between walls rising at b1 and b2 (the
    walls' gradients g_i have |g_i|^2 = s^2 + b_i^2), the normal forces sum to
    F (a n_1 + (1 - a) n_2) / (1 + s^2), n_i = sqrt(1 + |g_i|^2), a = b2 / (b1 + b2), so the
    peg slides only if s sqrt(1 + s^2) > mu (a n_1 + (1 - a) n_2). A vertical wall (b1 -> oo)
    adds its share b2 and no more. Measured on the 11.94/12.00 pair at 19.2 deg: floor 0.29,
    walls 2.8, i.e. an effective friction 2.7 mu (the simulator sticks there too)."""
    s = np.asarray(descent, dtype=float)
    b1 = np.clip(np.nan_to_num(np.asarray(rise_left, dtype=float), posinf=1e6, neginf=0.0), 0.0, 1e6)
    b2 = np.clip(np.nan_to_num(np.asarray(rise_right, dtype=float), posinf=1e6, neginf=0.0), 0.0, 1e6)
    if friction <= CSPACE_FLAT_SLOPE:
        return s > CSPACE_FLAT_SLOPE
    tot = b1 + b2
    valley = (b1 > 0) & (b2 > 0)
    a = np.where(valley, b2 / np.where(tot > 0, tot, 1.0), 0.0)
    n1 = np.sqrt(1.0 + s ** 2 + b1 ** 2)
    n2 = np.sqrt(1.0 + s ** 2 + b2 ** 2)
    w = np.where(valley, a * n1 + (1.0 - a) * n2, np.sqrt(1.0 + s ** 2))
    return (s > CSPACE_FLAT_SLOPE) & (s * np.sqrt(1.0 + s ** 2) > friction * w)


def _minnorm_slope(u: np.ndarray, d: np.ndarray) -> np.ndarray:
    """|min-norm point| of P = {g : g . u_k <= d_k} per cell (0 if 0 in P or P empty).
    u: (8, 2) unit directions; d: (8, ny, nx) one-sided directional derivatives.
    Only the cells where 0 is not in P (some way down: off the flat top face) are searched,
    each on its own (the same values as over the whole grid)."""
    tol = 1e-9
    zero_in = (d >= -tol).all(axis=0)
    out = np.zeros(d.shape[1:])
    act = np.flatnonzero(~zero_in)
    if not len(act):
        return out
    d = d.reshape(len(d), -1)[:, act]                   # (8, cells searched)
    best = np.full(len(act), np.inf)

    def feasible(gx, gy):
        return ((u[:, 0, None] * gx[None] + u[:, 1, None] * gy[None]) <= d + tol).all(axis=0)
    for k in range(len(u)):
        gx, gy = d[k] * u[k, 0], d[k] * u[k, 1]
        ok = feasible(gx, gy) & (d[k] < 1e299)
        best = np.where(ok, np.minimum(best, np.abs(d[k])), best)
    for k in range(len(u)):
        for m in range(k + 1, len(u)):
            det = u[k, 0] * u[m, 1] - u[k, 1] * u[m, 0]
            if abs(det) < 1e-9:
                continue
            gx = (d[k] * u[m, 1] - d[m] * u[k, 1]) / det
            gy = (u[k, 0] * d[m] - u[m, 0] * d[k]) / det
            ok = feasible(gx, gy) & (d[k] < 1e299) & (d[m] < 1e299)
            best = np.where(ok, np.minimum(best, np.hypot(gx, gy)), best)
    out.ravel()[act] = np.where(np.isfinite(best), best, 0.0)
    return out


def test_region(scene: Scene, *, friction: float, grid_n: int = CSPACE_GRID_N,
                window_mm: float | None = None, layer: int = 0, coarse: bool = False,
                capture: str = "axis") -> RegionTest:
    """Decide whether the R^3 region at the scene's orientation is an ARIE (see module doc).
    ``layer``: the peg layer whose lower end must be held at the mouth (the stage).
    ``coarse``: the stable point to CSPACE_COARSE_XTOL_MM instead of the vertex to
    CSPACE_REFINE_XTOL_MM (a third of the cost; the worst-case analysis over the orientation
    errors reports the spread of the stable point, not a pose a program moves to).

    ``capture``: "axis" -- the paper's: the starts are L_p about the hole axis (Theorem 1: for a
    convex pair every L_p inside the mouth descends), the basin's widest disc only where that
    start sticks. "basin" -- a non-convex pair: Omega has several local minima (an arm or a key
    in another arm's slot, or in the round part of the bore), so the stable point is the one
    the aligned peg (O_p over the hole axis, where the rotate-back must end) descends to
    (:func:`_grid_sink`); and with L_p inside the mouth another corner of the peg may rest on
    the top face between the mouth's arms, so the capture is the larger of the disc about the
    axis and the basin's widest disc (:func:`inscribed_disc`), whose centre the result names
    (``capture_centre_mm``)."""
    if capture not in ("axis", "basin"):
        raise ValueError(f"capture must be 'axis' or 'basin', not {capture!r}")
    low = scene.peg.lowest_point()
    lo_off = (float(low[0]), float(low[1]), float(low[2]))
    hw = window_mm if window_mm is not None else scene.hole.mouth.rmax * (1.0 + CSPACE_GRID_MARGIN)
    cx, cy = -low[0], -low[1]
    xs = cx + np.linspace(-hw, hw, grid_n)
    ys = cy + np.linspace(-hw, hw, grid_n)
    h = xs[1] - xs[0]
    gx, gy = np.meshgrid(xs, ys)
    z = scene.zstar(gx, gy)
    empty = HeightGrid(xs, ys, z, np.zeros_like(z, dtype=bool))

    def fail(reason, sp=None, depth=None, grid=empty):
        return RegionTest(False, reason, sp, depth, None, lo_off, grid)

    if np.isneginf(z).any():
        frac = max(float(np.isneginf(z).mean()), 1.0 / z.size)
        return fail(f"the peg falls through the bore from {100 * frac:.2g} % of the starts "
                    "(no contact below them): no stable point at this orientation")
    i, j = np.unravel_index(int(np.argmin(z)), z.shape)
    if z[i, j] >= np.max(z) - CSPACE_STRICT_RISE_MM:
        return fail("z* is flat over the whole window: the peg rests on the top face")
    if capture == "basin":
        # a non-convex pair has several local minima (an arm or a key in another arm's slot or
        # in the round part of the bore); the one that matters is where the aligned peg (O_p
        # over the hole axis, where the rotate-back must end) descends to
        i, j = _grid_sink(z, (int(np.argmin(np.abs(ys))), int(np.argmin(np.abs(xs)))))
    x0 = np.array([xs[j], ys[i]])
    xtol = CSPACE_COARSE_XTOL_MM if coarse else CSPACE_REFINE_XTOL_MM
    q, zq = refine_min(scene, x0, 1.5 * h, xtol=xtol, planes=not coarse)
    sp = (float(q[0]), float(q[1]), float(zq))
    depth = -(zq + lo_off[2])
    if abs(q[0] - cx) > hw - 2 * h or abs(q[1] - cy) > hw - 2 * h:
        return fail("the lowest point of z* lies on the edge of the analysed window", sp, depth)
    with np.errstate(invalid="ignore"):          # zq = inf (no contact): inf - inf is nan
        ring = fine_z(scene, q + _STRICT_PROBE_MM * _DIRS16) - zq
    for _ in range(3):            # a lower probe: the refinement stopped at a corner; go on
        if ring.min() >= -1e-9:
            break
        q, zq = refine_min(scene, q + _STRICT_PROBE_MM * _DIRS16[int(np.argmin(ring))],
                           2.0 * _STRICT_PROBE_MM, xtol=xtol, planes=not coarse)
        with np.errstate(invalid="ignore"):
            ring = fine_z(scene, q + _STRICT_PROBE_MM * _DIRS16) - zq
    sp = (float(q[0]), float(q[1]), float(zq))
    depth = -(zq + lo_off[2])
    if ring.min() < -1e-9:
        return fail("no isolated minimum: z* keeps falling along a shallow valley floor "
                    f"({-ring.min() * 1e3:.4f} um lower {_STRICT_PROBE_MM * 1e3:.0f} um away)",
                    sp, depth)
    if ring.min() <= CSPACE_STRICT_RISE_MM:
        return fail(f"the minimum is not strict (z* rises only {ring.min() * 1e3:.4f} um "
                    f"{_STRICT_PROBE_MM * 1e3:.0f} um away): a flat or a valley floor", sp, depth)
    with np.errstate(invalid="ignore"):
        ring_near = fine_z(scene, q + 0.1 * _STRICT_PROBE_MM * _DIRS16) - zq
    against_wall = bool((ring_near > 0.5 * ring).any() and ring.max() > CSPACE_WEDGE_JUMP_MM)
    if against_wall and end_below_rim(scene, layer, zq):
        return fail("the insertion end falls past the rim and wedges against the bore wall "
                    "(two-point contact): tilt too small for a three-point contact", sp, depth)
    ti = int(round((q[1] - ys[0]) / h))
    tj = int(round((q[0] - xs[0]) / h))
    basin, stuck = _grid_basin(z, h, friction, (ti, tj))
    grid = HeightGrid(xs, ys, z, basin)
    if not basin[ti, tj]:
        return fail("the stable point is not reached from its own neighbourhood", sp, depth, grid)
    cap, capped = _capture_radius(scene, grid, stuck, lo_off, friction)
    about, centre = "the hole axis", None
    # The basin need not hold the hole axis: a polygon end face nearly as wide as the mouth rests
    # on the top face on two corners when L_p is over the axis (vertex contacts, Theorem 3: on a
    # face interior or a gentle run of the rim, no slope to slide down). The robot can then still
    # be aimed at the basin's largest inscribed disc (less the two cells the grid blurs;
    # cspace.plan.approach_xy aims there): that disc is the capture. A round end face over the
    # axis rests on the rim along its edge, the funnel itself: where friction holds it there the
    # tilt is too small for that friction and Algorithm 1 raises it (an off-axis disc was tried
    # for round pegs: at mu 0.2 and 0.4 it gave plans the simulator inserts 0 times of 6-10).
    polygon_end = not any(pc.radius is not None for pc in scene.peg_model.pieces if pc.layer == layer)
    # A non-convex pair ("basin": its pieces are prisms, a polygon end face) takes that disc
    # whenever it is the larger.
    r_in, (ax, ay) = inscribed_disc(grid) if (cap <= h and polygon_end) or capture == "basin" \
        else (0.0, (0.0, 0.0))
    if r_in > cap:
        cap, capped, centre = r_in, False, (float(ax), float(ay))
        about = f"L_p = ({ax + lo_off[0]:.3f}, {ay + lo_off[1]:.3f}) mm (the basin's widest part)"
    if cap <= h:
        why = (f"with friction mu = {friction:g} the push sticks: no start away from the stable "
               "point reaches it" if friction > 0 else "the basin does not contain the hole axis")
        return RegionTest(False, why, sp, depth, cap, lo_off, grid)
    kind = ("held at the mouth, other parts against the bore walls" if against_wall
            else "three-point contact")
    reason = (f"strict stable point ({kind}) reached from every start whose lowest "
              f"point lies within {cap:.3f} mm of {about}")
    if capped:
        reason += " (capture radius limited by the analysed window)"
    return RegionTest(True, reason, sp, depth, cap, lo_off, grid, centre)


def inscribed_disc(grid: HeightGrid) -> tuple[float, tuple[float, float]]:
    """The largest disc of O_p starts inside the basin of ``grid``: (radius, centre), mm, hole
    frame -- the radius less two grid cells (the grid blurs the basin's edge by a cell, and a
    disc's centre is a cell centre). The one rule for "where can the robot be aimed":
    :func:`arie_cli.cspace.plan.approach_xy` aims at a cell this radius is measured from."""
    from arie_cli.cspace.plan import distance_to_outside

    xs, ys = np.asarray(grid.xs), np.asarray(grid.ys)
    h = float(xs[1] - xs[0])
    if not grid.basin.any():
        return 0.0, (float(xs[0]), float(ys[0]))
    d = distance_to_outside(np.asarray(grid.basin, dtype=bool)) * h
    i, j = np.unravel_index(int(np.argmax(d)), d.shape)
    return max(0.0, float(d[i, j]) - 2.0 * h), (float(xs[j]), float(ys[i]))


def _capture_radius(scene: Scene, grid: HeightGrid, stuck: np.ndarray, lo_off, friction: float
                    ) -> tuple[float, bool]:
    """Largest radius about the hole axis such that every L_p start inside it is in the basin."""
    xs, ys, basin = grid.xs, grid.ys, grid.basin
    h = xs[1] - xs[0]
    n_dir = 72
    ang = 2 * math.pi * np.arange(n_dir) / n_dir
    rmax = min(xs[-1] + lo_off[0], -(xs[0] + lo_off[0]), ys[-1] + lo_off[1],
               -(ys[0] + lo_off[1])) - h
    rho = np.arange(0.0, rmax, h / 2)
    px = np.cos(ang)[:, None] * rho[None, :] - lo_off[0]      # O_p starts along each ray
    py = np.sin(ang)[:, None] * rho[None, :] - lo_off[1]
    jj = np.clip(np.rint((px - xs[0]) / h).astype(int), 0, len(xs) - 1)
    ii = np.clip(np.rint((py - ys[0]) / h).astype(int), 0, len(ys) - 1)
    inb = basin[ii, jj]
    first_bad = np.where(~inb.all(axis=1), np.argmin(inb, axis=1), len(rho))
    capped = bool((first_bad == len(rho)).any())
    r_in = np.where(first_bad > 0, rho[np.maximum(first_bad - 1, 0)], 0.0)
    r_out = np.where(first_bad < len(rho), rho[np.minimum(first_bad, len(rho) - 1)], rmax)
    # refine where the first failing cell is a stuck start: bisection on "can move"
    kk = np.minimum(first_bad, len(rho) - 1)
    st = stuck[ii[np.arange(n_dir), kk], jj[np.arange(n_dir), kk]] & (first_bad < len(rho))
    lo_r, hi_r = np.maximum(r_in - 2.0 * h, 0.0), r_out.copy()    # the grid blurs the edge by a cell
    sel = np.nonzero(st)[0]
    if friction <= CSPACE_FLAT_SLOPE:
        # frictionless: a stuck start rests on the top face, i.e. L_p is outside the mouth
        # (Theorem 1: the top of Omega is the mouth traced by L_p) -> intersect the ray with
        # the mouth curve exactly.
        mouth = scene.hole.mouth
        for _ in range(40):
            mid = 0.5 * (lo_r[sel] + hi_r[sel])
            inside = mouth.contains(np.cos(ang[sel]) * mid, np.sin(ang[sel]) * mid)
            lo_r[sel] = np.where(inside, mid, lo_r[sel])
            hi_r[sel] = np.where(inside, hi_r[sel], mid)
    else:
        eps = 1e-2
        for _ in range(10):
            # a ray whose bracket is a point (lo = hi: its first cell, the axis start, already
            # fails) keeps it whatever the probes say; when every ray's is, no step changes
            # anything and z* is not evaluated (a non-convex pair's error regions whose basin
            # misses the axis: 10 identical calls of 72 x 17 points each)
            if not len(sel) or bool((lo_r[sel] == hi_r[sel]).all()):
                break
            mid = 0.5 * (lo_r[sel] + hi_r[sel])
            qx = np.cos(ang[sel]) * mid - lo_off[0]
            qy = np.sin(ang[sel]) * mid - lo_off[1]
            # the start and its 16 probes in one call (z* is pointwise: the same values)
            zz = scene.zstar(np.concatenate([qx[:, None], qx[:, None] + eps * _DIRS16[None, :, 0]], axis=1),
                             np.concatenate([qy[:, None], qy[:, None] + eps * _DIRS16[None, :, 1]], axis=1))
            z0, zp = zz[:, 0], zz[:, 1:]
            kd = np.argmin(zp, axis=1)[:, None]                 # the way down; its normals
            zl = np.take_along_axis(zp, (kd + 4) % 16, axis=1)[:, 0]
            zr = np.take_along_axis(zp, (kd - 4) % 16, axis=1)[:, 0]
            moves = slides((z0 - zp.min(axis=1)) / eps, (zl - z0) / eps, (zr - z0) / eps, friction)
            lo_r[sel] = np.where(moves, mid, lo_r[sel])
            hi_r[sel] = np.where(moves, hi_r[sel], mid)
    edge = np.where(st, 0.5 * (lo_r + hi_r), 0.5 * (r_in + r_out))
    return float(edge.min()), capped
