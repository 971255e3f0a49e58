"""The profile of a body along a candidate axis: intervals of constant or tapering section.

The body is put in a local frame (Z along the axis). The levels are the heights of its feature
boundaries, read from the fitted surface patches (:mod:`.patches`): the fitted height of every
planar patch perpendicular to the axis and the height of every ring where two patches meet at a
constant height (a cylinder's ends, a chamfer's edges), clustered within the fit tolerance. So
the number of levels is the number of features, not of vertex heights: a coarse, a fine and an
unstructured tessellation of one part have the same profile. Between two consecutive levels the
section is either constant or tapers (a cone or a slanted plane spans the interval); one slice
at the middle of each interval describes it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arie_cli import tolerances as tol
from arie_cli.rows import norms
from arie_cli.features.slicing import Slicer, Topology


@dataclass
class Interval:
    """Heights ``z0 < z1`` (mm, local frame), whether tapered, and the material section
    (shapely geometry) of the slice at the middle."""

    z0: float
    z1: float
    tapered: bool
    geom: object

    @property
    def mid(self) -> float:
        return 0.5 * (self.z0 + self.z1)

    @property
    def length(self) -> float:
        return self.z1 - self.z0


@dataclass(frozen=True)
class Circle:
    """A cylinder patch coaxial with the local Z: centre (cx, cy), radius (mm), the heights it
    spans, its chord error (sagitta, mm) and the patch index."""

    cx: float
    cy: float
    r: float
    z0: float
    z1: float
    chord_mm: float
    patch: int


class Profile:
    """Intervals of a body (``vertices`` (n, 3) local frame mm, ``faces`` (m, 3)).

    ``surface``: the body's :class:`~arie_cli.features.patches.Surface` (its patches give the
    levels, the tapers and the exact circles of round layers); ``rot`` (3, 3): the rotation
    from input to local coordinates the vertices were put through (patch directions are in
    input coordinates).
    """

    def __init__(self, vertices: np.ndarray, faces: np.ndarray, *,
                 topology: Topology | None = None, surface=None, rot=None):
        self._rot_cache = np.eye(3) if rot is None else np.asarray(rot, dtype=np.float64)
        self.slicer = Slicer(vertices, faces, topology)
        self.vertices = self.slicer.v
        self.faces = self.slicer.f
        if surface is None:
            from arie_cli.features.patches import build_surface

            tri = self.vertices[self.faces]
            n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
            ln = np.linalg.norm(n, axis=1)
            surface = build_surface(self.vertices, self.faces, self.slicer.topo,
                                    n / np.where(ln > 0, ln, 1.0)[:, None], 0.5 * ln)
        self.surface = surface
        self.tol_mm = max(tol.LEVEL_MERGE_MM, surface.fit_tol_mm)
        self._init_patches()
        self.levels = self._levels()
        self._intervals: list[Interval] | None = None

    def _init_faces(self) -> None:
        tri = self.vertices[self.faces]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        ln = np.linalg.norm(n, axis=1)
        self.face_area2 = ln
        self.face_normals = n / np.where(ln > 0, ln, 1.0)[:, None]
        self.face_zmin = tri[:, :, 2].min(axis=1)
        self.face_zmax = tri[:, :, 2].max(axis=1)

    def _init_patches(self) -> None:
        """Per patch in this frame: its role (``flat`` perpendicular plane, ``wall`` plane or
        cylinder parallel to Z, ``slanted`` otherwise), vertex height range, flat height."""
        z = self.vertices[:, 2]
        self._role, self._zr, self._flat_z, self._circles = [], [], {}, {}
        for p in self.surface.patches:
            zv = z[p.verts]
            self._zr.append((float(zv.min()), float(zv.max())))
            role = "slanted"
            if p.kind == "plane":
                nz = abs(float(self._dir(p.normal)[2]))
                if nz > 1.0 - tol.AXIS_PARALLEL_COS ** 2:
                    role = "flat"
                    self._flat_z[p.index] = float(zv.mean())
                elif nz < tol.AXIS_PARALLEL_COS:
                    role = "wall"
            elif p.kind == "cylinder":
                if abs(float(self._dir(p.axis)[2])) > 1.0 - tol.AXIS_PARALLEL_COS ** 2:
                    role = "wall"
            self._role.append(role)

    def _dir(self, v) -> np.ndarray:
        """A direction of the input frame in this local frame."""
        return self._rot @ np.asarray(v, dtype=np.float64)

    @property
    def _rot(self) -> np.ndarray:
        r = getattr(self, "_rot_cache", None)
        if r is None:
            r = np.eye(3)
        return r

    def _levels(self) -> np.ndarray:
        """Feature boundary heights (k,) ascending, mm."""
        z = self.vertices[:, 2]
        t = self.tol_mm
        cand: list[tuple[float, float, bool]] = []      # (height, weight, from a flat patch)
        for i, h in self._flat_z.items():
            cand.append((h, float(len(self.surface.patches[i].verts)), True))
        for a, b, verts in self.surface.boundaries or []:
            zs = np.sort(z[verts])
            br = np.nonzero(np.diff(zs) > 2.0 * t)[0] + 1
            for g in np.split(zs, br):
                if len(g) >= 2 and g[-1] - g[0] <= 2.0 * t:
                    cand.append((float(g.mean()), float(len(g)), False))
        cand.append((float(z.min()), 0.0, False))
        cand.append((float(z.max()), 0.0, False))
        cand.sort()
        levels, flat_levels = [], []
        group: list[tuple[float, float, bool]] = []

        def close(g):
            flats = [c for c in g if c[2]]
            use = flats or [c for c in g if c[1] > 0] or g
            w = np.array([max(c[1], 1.0) for c in use])
            levels.append(float(np.dot(w, [c[0] for c in use]) / w.sum()))
            flat_levels.append(bool(flats))

        for c in cand:
            if group and c[0] - group[-1][0] > t:
                close(group)
                group = []
            group.append(c)
        close(group)
        self._is_flat_level = np.array(flat_levels, dtype=bool)
        out = np.array(levels)
        # a level within LEVEL_MERGE_MM of a cluster of vertex heights (every vertex of an end
        # face or a ring at one height: CAD exports) takes that cluster's mean, bit for bit the
        # height the vertices give
        vl = self.slicer.levels()
        j = np.clip(np.searchsorted(vl, out), 1, len(vl) - 1)
        near = np.where(np.abs(vl[j - 1] - out) <= np.abs(vl[j] - out), vl[j - 1], vl[j])
        return np.where(np.abs(near - out) <= tol.LEVEL_MERGE_MM, near, out)

    def circles_at(self, z: float) -> list[Circle]:
        """Cylinder patches coaxial with Z spanning height ``z`` (mm), with their fitted circle
        in this frame."""
        out = []
        t = self.tol_mm
        for p in self.surface.patches:
            if self._role[p.index] != "wall" or p.kind != "cylinder":
                continue
            z0, z1 = self._zr[p.index]
            if not (z0 + t < z < z1 - t):
                continue
            out.append(self.circle(p.index))
        return out

    def circle(self, i: int) -> Circle:
        c = self._circles.get(i)
        if c is None:
            from arie_cli.features.patches import circle_fit

            p = self.surface.patches[i]
            from arie_cli.features.sections import circle_from_points

            xy = self.vertices[p.verts, :2]
            ctr, r = circle_from_points(xy)
            rad = norms(xy - ctr)
            if rad.max() - rad.min() > tol.ROUND_ON_CIRCLE_MM:
                ctr, r = circle_fit(xy)     # not all on one circle (noise): least squares
            z0, z1 = self._zr[i]
            c = Circle(float(ctr[0]), float(ctr[1]), float(r), z0, z1, p.chord_mm, i)
            self._circles[i] = c
        return c

    def cones_at(self, z: float) -> list[int]:
        """Indices of cone patches coaxial with Z spanning height ``z``."""
        out = []
        for p in self.surface.patches:
            if p.kind != "cone" or abs(float(self._dir(p.axis)[2])) < 1.0 - tol.AXIS_PARALLEL_COS:
                continue
            z0, z1 = self._zr[p.index]
            if z0 < z < z1:
                out.append(p.index)
        return out

    def patch_vertices(self, i: int) -> np.ndarray:
        """Vertices (k, 3) of patch ``i`` in this frame."""
        return self.vertices[self.surface.patches[i].verts]

    def moved(self, rot2: np.ndarray, shift: np.ndarray) -> "Profile":
        """The same profile in another local frame: new = ``rot2`` @ old + ``shift`` (mm), where
        ``rot2`` (3, 3) maps Z to +Z or -Z. Sections already cut are transformed, not re-cut."""
        from shapely import affinity

        rot2 = np.asarray(rot2, dtype=np.float64)
        shift = np.asarray(shift, dtype=np.float64)
        sign = 1.0 if rot2[2, 2] > 0 else -1.0
        new = Profile.__new__(Profile)
        new.__dict__.update(self.__dict__)
        new.slicer = Slicer(self.vertices @ rot2.T + shift, self.faces, self.slicer.topo)
        new.vertices = new.slicer.v
        new._rot_cache = rot2 @ self._rot
        new._zr = [tuple(sorted((sign * a + shift[2], sign * b + shift[2]))) for a, b in self._zr]
        new._flat_z = {i: sign * h + shift[2] for i, h in self._flat_z.items()}
        # refitted in the new frame (lazily): moving the fitted circles instead would change
        # their centres in the last bits, and the golden programs carry them
        new._circles = {}
        order = np.argsort(sign * self.levels)
        new.levels = (sign * self.levels + shift[2])[order]
        new._is_flat_level = self._is_flat_level[order]
        m = [rot2[0, 0], rot2[0, 1], rot2[1, 0], rot2[1, 1], shift[0], shift[1]]
        ivs = []
        for iv in self.intervals():
            a, b = sign * iv.z0 + shift[2], sign * iv.z1 + shift[2]
            ivs.append(Interval(min(a, b), max(a, b), iv.tapered,
                                affinity.affine_transform(iv.geom, m)))
        new._intervals = sorted(ivs, key=lambda iv: iv.z0)
        return new

    @property
    def zmin(self) -> float:
        return float(self.levels[0])

    @property
    def zmax(self) -> float:
        return float(self.levels[-1])

    def intervals(self) -> list[Interval]:
        """Intervals bottom up, each sliced once (lazily).

        Consecutive constant intervals not separated by a face perpendicular to the axis (an
        end face or a step) have one and the same section and are joined, as are consecutive
        tapered ones; so the number of slices is the number of features.
        """
        if self._intervals is None:
            self._intervals = self._build_intervals()
        return self._intervals

    def _build_intervals(self) -> list[Interval]:
        lv = self.levels
        if len(lv) < 2:
            return []
        z0s, z1s = lv[:-1], lv[1:]
        mids = 0.5 * (z0s + z1s)
        t = self.tol_mm
        tapered = np.zeros(len(mids), dtype=bool)
        for i, role in enumerate(self._role):
            if role != "slanted":
                continue
            lo, hi = self._zr[i]
            tapered |= (mids > lo + t) & (mids < hi - t)
        is_break = self._is_flat_level
        groups: list[list[int]] = []
        for i in range(len(mids)):
            if groups:
                j = groups[-1][-1]
                if tapered[i] == tapered[j] and (tapered[i] or not is_break[i]):
                    groups[-1].append(i)
                    continue
            groups.append([i])
        out = []
        for g in groups:
            k = max(g, key=lambda i: z1s[i] - z0s[i])
            out.append(Interval(float(z0s[g[0]]), float(z1s[g[-1]]), bool(tapered[g[0]]),
                                self.slicer.section(float(mids[k]))))
        return out

    def lateral_vertices(self, z0: float, z1: float, *, outward: bool, center) -> np.ndarray:
        """Vertices (k, 2) of faces parallel to the axis whose middle lies in (z0, z1) and that
        face away from (``outward``) or toward the axis through ``center`` (2,)."""
        if getattr(self, "_faces_frame", None) is not self.vertices:
            self._init_faces()           # per-face data, only for this fallback (lazily)
            self._faces_frame = self.vertices
        nz = np.abs(self.face_normals[:, 2])
        zc = 0.5 * (self.face_zmin + self.face_zmax)
        sel = (nz < tol.AXIS_PARALLEL_COS) & (zc > z0) & (zc < z1) & (self.face_area2 > 0)
        if not sel.any():
            return np.zeros((0, 2))
        tri = self.vertices[self.faces[sel]]
        cen = tri.mean(axis=1)[:, :2] - np.asarray(center)
        radial = (self.face_normals[sel, :2] * cen).sum(axis=1)
        keep = radial > 0 if outward else radial < 0
        idx = np.unique(self.faces[sel][keep].reshape(-1))
        return self.vertices[idx, :2]
