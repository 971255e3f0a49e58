"""Smooth surface patches of a closed mesh and the primitive fitted to each.

The mesh is cut into patches along edges whose dihedral angle exceeds
``tol.PATCH_DIHEDRAL_DEG`` (the sharp edges of the part: a 26-segment circle turns 13.8 deg from
face to face and stays one patch; the sides of a square meet at 90 deg). Each patch is fitted,
on its *vertices* (they lie on the true surface; the faces are chords of it), with:

* a plane (``trimesh.points.plane_fit``: normal and offset);
* a cylinder: axis from the normals (the direction in which they do not vary), then axis,
  centre and radius by geometric least squares (Levenberg-Marquardt, ``features.lsq``);
* a cone (chamfers, tapers): the same with a radius varying linearly along the axis.

A fit is accepted when no vertex is farther than the fit tolerance from it: ``tol.FIT_MIN_MM``
or ``tol.FIT_NOISE_FACTOR`` times the vertex noise, whichever is larger. The noise is estimated
from the planar patches (the rms distance of their vertices from the fitted plane: float32
rounding for a CAD export, the scanner's or mesher's noise otherwise). A patch that fits none
is ``free``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from arie_cli import tolerances as tol
from arie_cli.features.lsq import levenberg_marquardt
from arie_cli.rows import norms

#: at most this many vertices of a patch enter a least-squares fit (an even stride over them)
FIT_SAMPLE = 6000


@dataclass
class Patch:
    """One smooth patch. ``kind``: ``plane``, ``cylinder``, ``cone`` or ``free``.

    ``faces``/``verts``: face and vertex indices; ``area`` mm^2; ``normal``: a plane's unit
    normal (pointing out of the material); ``axis``/``point``: a cylinder's or cone's axis (unit)
    and a point on it; ``radius`` (cylinder; a cone's radius at ``point``); ``slope``: a cone's
    d(radius)/d(axial position); ``max_dev``/``rms``: distances of the vertices from the fit
    (mm); ``chord_mm``: the largest sagitta of the patch's edges on a cylinder (0 otherwise).
    """

    index: int
    kind: str
    faces: np.ndarray
    verts: np.ndarray
    area: float
    normal: np.ndarray | None = None
    point: np.ndarray | None = None
    axis: np.ndarray | None = None
    radius: float = 0.0
    slope: float = 0.0
    max_dev: float = 0.0
    rms: float = 0.0
    chord_mm: float = 0.0
    exact_axis: bool = False      # the axis came from exactly coplanar normals (ruled mesh)


@dataclass
class Surface:
    """The patches of a body. ``labels`` (m,): patch of each face; ``noise_mm``: estimated
    vertex noise; ``fit_tol_mm``: the tolerance fits were accepted with."""

    labels: np.ndarray
    patches: list[Patch]
    noise_mm: float
    fit_tol_mm: float
    boundaries: list = None       # [(patch a, patch b, vertex ids)] of patches sharing edges


def surface_of(body) -> Surface:
    """The :class:`Surface` of a body (computed once, cached on the body)."""
    s = getattr(body, "_surface", None)
    if s is None:
        s = build_surface(body.vertices, body.faces, body.topology(), *body.face_normals_areas())
        body._surface = s
    return s


def segment(topology, normals: np.ndarray, angle_deg: float = None) -> tuple[int, np.ndarray]:
    """Connected components of faces joined across edges turning less than ``angle_deg``."""
    from arie_cli.ingest.topology import vertex_components

    angle_deg = tol.PATCH_DIHEDRAL_DEG if angle_deg is None else angle_deg
    adj = topology.face_adjacency()
    cos = np.einsum("ij,ij->i", normals[adj[:, 0]], normals[adj[:, 1]])
    return vertex_components(adj[cos > math.cos(math.radians(angle_deg))], len(normals))


def build_surface(vertices: np.ndarray, faces: np.ndarray, topology, normals: np.ndarray,
                  areas: np.ndarray) -> Surface:
    ncomp, labels = segment(topology, normals)
    raw = list(zip(_faces_per_label(labels, ncomp), _vertices_per_label(faces, labels, ncomp,
                                                                         len(vertices))))
    # pass 1: plane fits give the noise estimate
    planes = []
    for fidx, vidx in raw:
        planes.append(_plane(vertices[vidx], normals[fidx], areas[fidx]))   # (.., spread)
    devs = np.array([p[2] for p in planes])
    rms = np.array([p[3] for p in planes])
    nv = np.array([len(v) for _, v in raw], dtype=np.float64)
    planar = devs <= tol.FIT_MAX_NOISE_MM * tol.FIT_NOISE_FACTOR
    if planar.any():
        w = nv[planar]
        r = rms[planar]
        o = np.argsort(r)
        cw = np.cumsum(w[o])
        noise = float(r[o][np.searchsorted(cw, 0.5 * cw[-1])])
    else:
        noise = 0.0
    fit_tol = max(tol.FIT_MIN_MM, tol.FIT_NOISE_FACTOR * noise)
    patches = []
    labels = labels.copy()
    edges = _Edges(vertices, topology)
    for (fidx, vidx), pl in zip(raw, planes):
        c = len(patches)
        area = float(areas[fidx].sum())
        centre, normal, dev, prms, spread = pl
        if dev <= fit_tol:
            patches.append(Patch(c, "plane", fidx, vidx, area, normal=normal, point=centre,
                                 max_dev=dev, rms=prms))
            labels[fidx] = c
            continue
        p = _curved(c, fidx, vidx, area, vertices, faces, normals, areas, fit_tol, edges,
                    spread=spread)
        if p.kind == "free":
            # a cylinder joined tangentially to a free-form surface (a rounded nose, a
            # fillet): split off the faces that lie on one cylinder
            strict = max(tol.FIT_NOISE_FACTOR * noise, 0.2 * tol.FIT_MIN_MM)
            part = _cylinder_part(fidx, vertices, faces, normals, areas, (strict,), 0.01) or \
                _cylinder_part(fidx, vertices, faces, normals, areas, (fit_tol, strict), 0.1)
            if part is not None:
                cyl_f, rest_f = part
                cv = np.unique(faces[cyl_f].reshape(-1))
                q = _curved(c, cyl_f, cv, float(areas[cyl_f].sum()), vertices, faces, normals,
                            areas, fit_tol, edges)
                if q.kind == "cylinder":
                    patches.append(q)
                    labels[cyl_f] = c
                    c += 1
                    fidx, vidx = rest_f, np.unique(faces[rest_f].reshape(-1))
                    p = Patch(c, "free", fidx, vidx, float(areas[fidx].sum()))
        patches.append(p)
        labels[fidx] = c
    return Surface(labels, patches, noise, fit_tol, _boundaries(topology, labels))


def _faces_per_label(labels: np.ndarray, ncomp: int) -> list[np.ndarray]:
    """Face indices (ascending) of every label 0..ncomp-1: one stable sort for all."""
    from arie_cli.ingest.topology import stable_order

    order, sl = stable_order(labels)
    bounds = np.searchsorted(sl, np.arange(ncomp + 1))
    return [order[bounds[c]:bounds[c + 1]] for c in range(ncomp)]


def _vertices_per_label(faces: np.ndarray, labels: np.ndarray, ncomp: int,
                        n_vertices: int) -> list[np.ndarray]:
    """Vertex indices (ascending, unique) of the faces of every label 0..ncomp-1: the unique
    (label, vertex) keys of all face corners, one sort for all patches (``np.unique`` per patch
    costs a pass over each patch and a hash table each)."""
    key = (labels.astype(np.int64) * np.int64(n_vertices))[:, None] + faces
    key = np.sort(key.reshape(-1))
    keep = np.empty(len(key), dtype=bool)
    keep[0] = True
    np.not_equal(key[1:], key[:-1], out=keep[1:])
    key = key[keep]
    bounds = np.searchsorted(key, np.arange(ncomp + 1, dtype=np.int64) * np.int64(n_vertices))
    return [key[bounds[c]:bounds[c + 1]] - np.int64(c) * np.int64(n_vertices)
            for c in range(ncomp)]


def _cylinder_part(fidx, vertices, faces, normals, areas, tols, max_sin):
    """(faces on one cylinder, the other faces) of a patch that fits no primitive, or None.

    Faces are kept whose vertices lie within ``tols[0]``, then (refitted) ``tols[1]`` (mm),
    of the cylinder fitted to the faces kept before (the first guess: the faces whose normal is
    within ``max_sin`` of perpendicular to the patch's normal axis)."""
    fn, fa = normals[fidx], areas[fidx]
    ax, _, _ = _normal_axis(fn, fa)
    sel = np.abs(fn @ ax) < max_sin
    if sel.sum() < 6 or sel.all():
        return None
    for it in range(4):
        fit_tol = tols[min(it, len(tols) - 1)]
        vidx = np.unique(faces[fidx[sel]].reshape(-1))
        pts = vertices[_sample(vidx)]
        u, v = _frame(ax)
        p0 = pts.mean(axis=0)
        q = pts - p0
        ctr, r = circle_fit(np.column_stack([q @ u, q @ v]))

        def res(x):
            a = ax + x[0] * u + x[1] * v
            a = a / np.linalg.norm(a)
            d = q - (x[2] * u + x[3] * v)
            return norms(d - (d @ a)[:, None] * a) - x[4]

        x = levenberg_marquardt(res, np.array([0.0, 0.0, ctr[0], ctr[1], r]))
        a = ax + x[0] * u + x[1] * v
        a = a / np.linalg.norm(a)
        o = p0 + x[2] * u + x[3] * v
        tri = vertices[faces[fidx]] - o
        dist = np.linalg.norm(tri - (tri @ a)[..., None] * a, axis=2) - x[4]
        new = (np.abs(dist) <= fit_tol).all(axis=1) & (np.abs(fn @ a) < max_sin)
        if new.sum() < 6 or new.all():
            return None
        if np.array_equal(new, sel) and it >= len(tols) - 1:
            break
        sel, ax = new, a
    return fidx[sel], fidx[~sel]


def _boundaries(topology, labels: np.ndarray) -> list[tuple[int, int, np.ndarray]]:
    """(patch a, patch b, vertex ids) of every pair of patches that share edges."""
    eid, pairs = topology.edge_face_pairs()          # edges with two faces, their faces
    la, lb = labels[pairs[:, 0]], labels[pairs[:, 1]]
    cut = la != lb
    if not cut.any():
        return []
    e = eid[cut]
    pa, pb = np.minimum(la[cut], lb[cut]), np.maximum(la[cut], lb[cut])
    key = pa.astype(np.int64) * (int(labels.max()) + 1) + pb
    o = np.argsort(key, kind="stable")
    key, e, pa, pb = key[o], e[o], pa[o], pb[o]
    starts = np.concatenate([[0], np.nonzero(np.diff(key))[0] + 1])
    group = np.cumsum(np.diff(key, prepend=key[0]) != 0)       # pair index of every edge
    nv = np.int64(int(topology.edges.max()) + 1)
    vk = np.sort((group[:, None] * nv + topology.edges[e]).reshape(-1))
    keep = np.empty(len(vk), dtype=bool)
    keep[0] = True
    np.not_equal(vk[1:], vk[:-1], out=keep[1:])
    vk = vk[keep]
    bounds = np.searchsorted(vk, np.arange(len(starts) + 1, dtype=np.int64) * nv)
    return [(int(pa[lo]), int(pb[lo]), vk[bounds[g]:bounds[g + 1]] - np.int64(g) * nv)
            for g, lo in enumerate(starts)]


def _plane(pts: np.ndarray, fn: np.ndarray, fa: np.ndarray):
    """(centroid, unit normal out of the material, max distance, rms distance, the faces'
    :func:`_normal_spread` -- None for fewer than 3 points -- which a curved fit reuses)."""
    if len(pts) < 3:
        return pts.mean(axis=0), fn[0], math.inf, math.inf, None
    c, n = plane_fit(pts)
    n = np.asarray(n, dtype=np.float64)
    mean, spread = stats = _normal_spread(fn, fa)
    if float(mean @ n) < 0:
        n = -n
    nrm = float(np.linalg.norm(mean))
    if float(np.linalg.eigvalsh(spread)[-1]) < 1e-8 and nrm > 0.5:
        n = mean / nrm              # every face has this normal (a CAD export): keep it exact
    d = (pts - c) @ n
    return (np.asarray(c, dtype=np.float64), n, float(np.abs(d).max()),
            float(np.sqrt((d * d).mean())), stats)


def _normal_spread(fn: np.ndarray, fa: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Area-weighted mean (3,) of face normals ``fn`` (k, 3) with areas ``fa`` (k,), and the
    weighted spread (3, 3) of the normals about it (the plane test and the normal axis of a
    curved patch both read it: computed once a patch)."""
    wa = float(fa.sum())
    mean = (fa[:, None] * fn).sum(axis=0) / wa
    return mean, weighted_outer_sum(fa, fn - mean) / wa


def weighted_outer_sum(w: np.ndarray, x: np.ndarray, chunk: int = 1 << 16) -> np.ndarray:
    """sum_i w_i x_i x_i^T (3, 3) of weights (k,) and vectors (k, 3), bit for bit
    ``(w[:, None, None] * x[:, :, None] * x[:, None, :]).sum(axis=0)``: every entry is the
    product (w_i x_ia) x_ib summed over i in order, one after the other (numpy's axis-0 sum of
    such an array adds its rows so). The exact sums matter: the axis of an exactly ruled patch
    is an eigenvector of this matrix, and a matrix product would change its last bits (the
    golden programs carry them). The nine products are laid out as rows (9, k) and summed with
    ``np.add.accumulate`` along them -- a running sum, sequential by definition -- in chunks
    that carry the sum on (no (k, 3, 3) temporaries): twice as fast as the axis-0 sum."""
    k = len(w)
    if k == 0:
        return np.zeros((3, 3))
    xt = np.asarray(x, dtype=np.float64).T
    acc = None
    buf = np.empty((9, min(k, chunk)))
    wa = np.empty(min(k, chunk))
    for lo in range(0, k, chunk):
        hi = min(k, lo + chunk)
        p = buf[:, :hi - lo]
        for a in range(3):
            np.multiply(w[lo:hi], xt[a, lo:hi], out=wa[:hi - lo])
            for b in range(3):
                np.multiply(wa[:hi - lo], xt[b, lo:hi], out=p[3 * a + b])
        if acc is not None:
            p[:, 0] += acc                      # the running sum goes on from the last chunk
        np.add.accumulate(p, axis=1, out=p)
        acc = p[:, -1].copy()
    return acc.reshape(3, 3)


def plane_fit(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centroid and unit normal of the least-squares plane through points (n, 3): the
    computation of ``trimesh.points.plane_fit``, step for step (the same bits), without
    importing trimesh for it (0.85 s of a cold ``arie analyze`` on an STL, which needs
    nothing else from trimesh)."""
    points = np.asanyarray(points, dtype=np.float64)
    c = points.mean(axis=0)
    x = points - c[None, :]
    m = np.dot(x.T, x)
    return c, np.linalg.svd(m)[0][..., -1]


def _normal_axis(fn: np.ndarray, fa: np.ndarray, spread=None) -> tuple[np.ndarray, bool, float]:
    """Axis (unit) in which the area-weighted normals do not vary, whether they are exactly
    coplanar (a ruled tessellation), and the mean normal component along it. ``spread``: the
    faces' :func:`_normal_spread` if already computed."""
    mean, cov = _normal_spread(fn, fa) if spread is None else spread
    evals, evecs = np.linalg.eigh(cov)
    ax = evecs[:, 0]
    exact = bool(evals[0] < 1e-6 * evals[-1] + 1e-12 and evals[1] > 1e-4 * evals[-1])
    return ax, exact, float(mean @ ax)


def _sample(idx: np.ndarray) -> np.ndarray:
    if len(idx) <= FIT_SAMPLE:
        return idx
    step = int(math.ceil(len(idx) / FIT_SAMPLE))
    return idx[::step]


def _frame(ax: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    h = np.array([1.0, 0, 0]) if abs(ax[0]) < 0.9 else np.array([0, 1.0, 0])
    u = h - (h @ ax) * ax
    u /= np.linalg.norm(u)
    return u, np.cross(ax, u)


def circle_fit(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Centre (2,) and radius of the circle nearest points (n, 2) in the geometric least-squares
    sense (algebraic Kasa fit refined by Levenberg-Marquardt)."""
    p = np.asarray(xy, dtype=np.float64)
    m = p.mean(axis=0)
    q = p - m
    a = np.column_stack([2.0 * q, np.ones(len(q))])
    b = (q ** 2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    c0 = sol[:2]
    r0 = float(np.sqrt(max(sol[2] + c0 @ c0, 0.0)))

    def res(x):
        return np.hypot(q[:, 0] - x[0], q[:, 1] - x[1]) - x[2]

    def jac(x):
        d = np.hypot(q[:, 0] - x[0], q[:, 1] - x[1])
        d = np.where(d > 0, d, 1e-300)
        return np.column_stack([(x[0] - q[:, 0]) / d, (x[1] - q[:, 1]) / d, -np.ones(len(q))])

    if len(p) >= 3 and r0 > 0:
        x = levenberg_marquardt(res, np.array([c0[0], c0[1], r0]), jac=jac,
                                xtol=1e-15, ftol=1e-15, gtol=1e-15)
        return m + x[:2], float(abs(x[2]))
    return m + c0, r0


def _curved(c, fidx, vidx, area, vertices, faces, normals, areas, fit_tol,
            edges=None, spread=None) -> Patch:
    fn, fa = normals[fidx], areas[fidx]
    if len(vidx) < 6:
        return Patch(c, "free", fidx, vidx, area)
    ax0, exact, along = _normal_axis(fn, fa, spread)
    pts_all = vertices[vidx]
    pts = vertices[_sample(vidx)]
    p0 = pts.mean(axis=0)
    u, v = _frame(ax0)
    q = pts - p0
    cone = abs(along) > tol.CONE_MIN_SIN
    xy = np.column_stack([q @ u, q @ v])
    t = q @ ax0
    ctr, r = circle_fit(xy)
    if cone:
        rho = np.hypot(xy[:, 0] - ctr[0], xy[:, 1] - ctr[1])
        k, r = np.polyfit(t, rho, 1)
        x0 = np.array([0.0, 0.0, ctr[0], ctr[1], r, k])
    else:
        x0 = np.array([0.0, 0.0, ctr[0], ctr[1], r])

    def unpack(x):
        a = ax0 + x[0] * u + x[1] * v
        a = a / np.linalg.norm(a)
        return a, p0 + x[2] * u + x[3] * v

    def res(x, pp=q + p0):
        a, o = unpack(x)
        d = pp - o
        ta = d @ a
        dist = norms(d - ta[:, None] * a)
        if cone:
            return (dist - (x[4] + x[5] * ta)) / math.sqrt(1.0 + x[5] * x[5])
        return dist - x[4]

    if exact and not cone:
        x = x0                      # exactly coplanar normals: the axis is exact already
    else:
        x = levenberg_marquardt(res, x0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
    a, o = unpack(x)
    if exact and not cone:
        a = ax0
    full = res(x, pts_all) if not (exact and not cone) else None
    if full is None:
        d = pts_all - o
        ta = d @ a
        full = norms(d - ta[:, None] * a) - x[4]
    dev = float(np.abs(full).max())
    rms = float(np.sqrt((full * full).mean()))
    if dev > fit_tol:
        return Patch(c, "free", fidx, vidx, area, max_dev=dev, rms=rms)
    if cone:
        # the point on the axis nearest the patch's middle, its radius there
        d = pts_all - o
        tm = float((d @ a).mean())
        o = o + tm * a
        rad = float(x[4] + x[5] * tm)
        return Patch(c, "cone", fidx, vidx, area, point=o, axis=a, radius=rad,
                     slope=float(x[5]), max_dev=dev, rms=rms, exact_axis=exact)
    rad = float(abs(x[4]))
    # sagitta of the longest chord across the axis
    lp = edges.longest_across(fidx, a) if edges is not None else \
        _longest_across(vertices, faces[fidx], a)
    chord = rad - math.sqrt(max(rad * rad - lp * lp / 4.0, 0.0))
    return Patch(c, "cylinder", fidx, vidx, area, point=o, axis=a, radius=rad, max_dev=dev,
                 rms=rms, chord_mm=chord, exact_axis=exact)


def _longest_across(vertices: np.ndarray, faces: np.ndarray, a: np.ndarray) -> float:
    """Largest length (mm) of a face edge projected on the plane normal to the unit ``a``,
    over the three edges of every face, in chunks of faces (no (3m, 3) temporaries for a fine
    mesh; each edge's value computed as a whole-patch pass would, bit for bit)."""
    best = 0.0
    step = 1 << 17
    for lo in range(0, len(faces), step):
        f = faces[lo:lo + step]
        e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        dv = vertices[e[:, 1]] - vertices[e[:, 0]]
        perp = dv - (dv @ a)[:, None] * a
        best = max(best, float(norms(perp).max()))
    return best


def _perp_norms(dv: np.ndarray, a: np.ndarray) -> np.ndarray:
    perp = dv - (dv @ a)[:, None] * a
    return norms(perp)


class _Edges:
    """The unique edges of a body as vectors (computed on first use) for the chord lengths of
    its cylinder patches. A patch's longest edge across its axis ``a`` is found with a cheap
    estimate of every edge's squared length across it, ``|dv|^2 - (dv . a)^2``, which is within
    a few rounding errors of ``|dv|^2`` of the projected length's square: only the edges whose
    estimate is within a generous margin of the largest are projected. So the winner is always
    among them and the result is the value :func:`_longest_across` gives, bit for bit (an
    edge's two directions project to the same length); on a fine ruled cylinder, whose edges
    along the axis are all of one length, that is a few edges instead of all of them."""

    #: the margin, in units of eps * the largest |dv|^2 of the patch: the estimate and the
    #: projection's square each err by under 25 of them, so the margin is ample (and still a
    #: hair, 2e-13 of a long edge's square)
    MARGIN_EPS = 1024.0

    def __init__(self, vertices: np.ndarray, topology):
        self._v, self._topo = vertices, topology
        self._dv = self._len2 = None

    def longest_across(self, fidx: np.ndarray, a: np.ndarray) -> float:
        if self._dv is None:
            e = self._topo.edges
            self._dv = self._v[e[:, 1]] - self._v[e[:, 0]]
            self._len2 = np.einsum("ij,ij->i", self._dv, self._dv)
        ids = self._topo.face_edges[fidx].reshape(-1)
        if len(ids) == 0:
            return 0.0
        l2 = self._len2[ids]
        along = (self._dv @ a)[ids]
        est = l2 - along * along
        margin = self.MARGIN_EPS * float(np.finfo(np.float64).eps) * float(l2.max())
        cand = ids[est >= float(est.max()) - margin]
        return float(_perp_norms(self._dv[cand], a).max())
