"""Plane sections of a closed triangle mesh perpendicular to a local Z axis (vectorised numpy).

Every crossing point is computed once per mesh edge, so neighbouring triangles share exactly the
same coordinates and the segments chain into closed rings without any snapping. The material of
a section is the even-odd combination of its rings (an annulus for a bore in a block).
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from arie_cli import tolerances as tol
from arie_cli.ingest.topology import Topology


def topology_of(body) -> Topology:
    """The :class:`Topology` of a body's faces, computed once per body (cached on it)."""
    return body.topology()


# A face crossed by the plane has one or two corners above it (bit k: corner k above, codes 1
# to 6). Its boundary, corner k to corner k + 1 along edge k, goes up through the plane on one
# edge and down on one: the edge from a corner below to one above (_UP) and back (_DOWN).
_UP = np.array([0, 2, 0, 2, 1, 1, 0, 0], dtype=np.int64)
_DOWN = np.array([0, 0, 1, 1, 2, 0, 2, 0], dtype=np.int64)


class Slicer:
    """Sections of one mesh in a local frame.

    ``vertices``: (n, 3) float64 mm, already in the local frame (slices are planes z = h);
    ``faces``: (m, 3) int, consistently wound (outward normals); ``topology``: a
    :class:`Topology` of these faces to reuse (built when None).
    """

    def __init__(self, vertices: np.ndarray, faces: np.ndarray, topology: Topology | None = None):
        self.v = np.ascontiguousarray(vertices, dtype=np.float64)
        self.topo = topology if topology is not None else Topology(faces, len(self.v))
        self.f = self.topo.faces
        self.edges = self.topo.edges
        self.face_edges = self.topo.face_edges
        self.z = self.v[:, 2]
        self._edge_z = None

    def _edge_heights(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper vertex height (E,) of every edge (computed on the first slice)."""
        if self._edge_z is None:
            z0, z1 = self.z[self.edges[:, 0]], self.z[self.edges[:, 1]]
            self._edge_z = (np.minimum(z0, z1), np.maximum(z0, z1))
        return self._edge_z

    def levels(self, merge_mm: float = tol.LEVEL_MERGE_MM) -> np.ndarray:
        """Distinct vertex heights (k,) mm, ascending; heights closer than ``merge_mm`` merged."""
        z = np.sort(self.z)
        breaks = np.nonzero(np.diff(z) > merge_mm)[0]
        starts = np.concatenate([[0], breaks + 1])
        ends = np.concatenate([breaks + 1, [len(z)]])
        csum = np.concatenate([[0.0], np.cumsum(z)])
        return (csum[ends] - csum[starts]) / (ends - starts)

    def rings(self, h: float) -> list[np.ndarray]:
        """Closed rings (each (k, 2), not repeating the first point) of the section z = h.

        Each crossing face contributes one directed segment, from the edge where its boundary
        (in winding order) goes up through the plane to the edge where it goes down; a shared
        edge is "up" for one face and "down" for the other, so every point has exactly one
        successor and the rings are the cycles of that successor map.

        Only the crossing edges and their faces are visited: an edge crosses when one end is
        above the plane (z - h > 0, i.e. z > h) and the other is not, i.e. its lower end is at
        or below h and its upper end above; its faces are the faces with corners on both sides.
        """
        d = self.z - h
        s = d > 0.0
        lo, hi = self._edge_heights()
        idx = np.flatnonzero((lo <= h) & (hi > h))
        if len(idx) == 0:
            return []
        a, b = self.edges[idx, 0], self.edges[idx, 1]
        da = d[a]
        t = da / (da - d[b])
        # the crossing point a + t (b - a), one coordinate at a time (as fast again as the
        # (k, 2) gathers of vertex rows; the same arithmetic, so the same bits)
        pts = np.empty((len(idx), 2))
        for k in (0, 1):
            c = self.v[:, k]
            ca = c[a]
            pts[:, k] = ca + t * (c[b] - ca)
        pid = np.full(len(self.edges), -1, dtype=np.int64)
        pid[idx] = np.arange(len(idx))
        mixed = self.topo.faces_on(idx)
        fsm = s[self.f[mixed]].view(np.uint8)
        corners = fsm[:, 0] | (fsm[:, 1] << 1) | (fsm[:, 2] << 2)    # which corners are above
        up, down = _UP[corners], _DOWN[corners]
        fe = self.face_edges[mixed]
        rows = np.arange(len(fe))
        src = pid[fe[rows, up]]
        dst = pid[fe[rows, down]]
        nxt = np.full(len(idx), -1, dtype=np.int64)
        nxt[src] = dst
        if (nxt < 0).any():
            return []  # open section: the mesh is not closed here
        return [pts[c] for c in _cycles(nxt) if len(c) >= 3]

    def section(self, h: float):
        """Material of the section z = h as a shapely (Multi)Polygon (even-odd of the rings)."""
        return rings_to_material(self.rings(h))


def _cycles(nxt: np.ndarray) -> list[np.ndarray]:
    """Cycles of a permutation ``nxt`` (n,) as index arrays, in a stable order: by their smallest
    index, each starting there and following ``nxt``.

    Vectorised (a section of a fine mesh has 10^4-10^5 points): pointer doubling gives every
    point its cycle's smallest index; then, with each cycle cut before that index, list ranking
    gives every point its distance to the cycle's end, hence its place in the list (no sort).
    """
    nxt = np.asarray(nxt, dtype=np.int64)
    n = len(nxt)
    if n == 0:
        return []
    low = np.arange(n, dtype=np.int64)
    step = nxt.copy()
    span = 1
    while span < n:                       # after k rounds, low = min over 2^k successors
        np.minimum(low, low[step], out=low)
        step = step[step]
        span *= 2
    # cut each cycle before its smallest point: the point whose successor is the cycle's
    # smallest becomes the end; rank = number of steps to the end
    end = nxt == low
    parent = np.where(end, np.arange(n), nxt)
    rank = (~end).astype(np.int64)
    span = 1
    while span < n:
        rank = rank + rank[parent]
        parent = parent[parent]
        span *= 2
    # by cycle (its smallest index), then from the start (largest rank) on: a point's place is
    # the cycle's offset (the lengths of the cycles before it) plus its steps from the start
    length = np.bincount(low, minlength=n)
    offset = np.cumsum(length) - length
    order = np.empty(n, dtype=np.int64)
    order[offset[low] + (length[low] - 1 - rank)] = np.arange(n, dtype=np.int64)
    starts = offset[np.flatnonzero(length)]
    return np.split(order, starts[1:])


def rings_to_material(rings: list[np.ndarray]):
    """Even-odd union of closed rings -> shapely Polygon or MultiPolygon (possibly empty)."""
    polys = [Polygon(r) for r in rings if len(r) >= 3]
    polys = [p if p.is_valid else shapely.make_valid(p) for p in polys]
    polys = [p for p in polys if p.area > 0]
    if not polys:
        return Polygon()
    polys.sort(key=lambda p: -p.area)
    geom = polys[0]
    for p in polys[1:]:
        geom = geom.symmetric_difference(p)
    if geom.geom_type == "GeometryCollection":
        geom = MultiPolygon([g for g in geom.geoms if g.geom_type == "Polygon"])
    return geom


def polygons_of(geom) -> list[Polygon]:
    """The polygons of a Polygon/MultiPolygon, largest first."""
    if geom.is_empty:
        return []
    ps = list(geom.geoms) if hasattr(geom, "geoms") else [geom]
    return sorted((p for p in ps if p.geom_type == "Polygon"), key=lambda p: -p.area)
