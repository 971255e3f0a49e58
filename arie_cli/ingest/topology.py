"""Edge structure of a triangle mesh (vectorised numpy): unique edges, faces per edge,
watertightness, winding consistency, face adjacency. Independent of vertex positions."""

from __future__ import annotations

import numpy as np


def unique_first_inverse(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For 1-D ``keys`` (n,): (index of the first occurrence of each distinct key, in ascending
    key order; inverse (n,) mapping every entry to its distinct key's position).

    Uses :func:`stable_order` (a plain sort of packed keys, several times faster than
    :func:`numpy.unique` or ``argsort`` on the 10^5-10^7 keys of a fine mesh).
    """
    order, start, inverse = sorted_groups(keys)
    return order[start], inverse


def sorted_groups(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The sort behind :func:`unique_first_inverse`, whole: (stable order (n,); start (n,),
    True where a new key begins in sorted order; inverse (n,), each entry's distinct-key
    position) -- for callers that also need the groups' members."""
    order, sk = stable_order(keys)
    start = np.empty(len(sk), dtype=bool)
    if len(sk):
        start[0] = True
        np.not_equal(sk[1:], sk[:-1], out=start[1:])
    inverse = np.empty(len(keys), dtype=np.int64)
    inverse[order] = np.cumsum(start) - 1
    return order, start, inverse


def stable_order(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(``argsort(keys, kind="stable")``, the sorted keys) of 1-D integer ``keys`` (n,).

    The index is packed into the low bits of each key and the packed values are sorted with
    :func:`numpy.sort` (SIMD; ``argsort`` is several times slower). Keys too wide for the packing
    are sorted on their high bits first and the few runs whose high bits tie are put in full
    key order afterwards, so the result is always the stable argsort.
    """
    keys = np.asarray(keys)
    n = len(keys)
    if n == 0:
        return np.zeros(0, dtype=np.int64), keys.copy()
    if keys.dtype.kind == "i":
        if int(keys.min()) < 0:
            o = np.argsort(keys, kind="stable")
            return o, keys[o]
        k = keys.astype(np.uint64)
    else:
        k = keys.astype(np.uint64, copy=False)
    ib = max(int(n - 1).bit_length(), 1)
    kb = int(k.max()).bit_length()
    shift = np.uint64(ib)
    mask = np.uint64((1 << ib) - 1)
    drop = max(kb + ib - 64, 0)
    hi = k >> np.uint64(drop) if drop else k
    packed = np.sort((hi << shift) | np.arange(n, dtype=np.uint64))
    order = (packed & mask).astype(np.int64)
    sk = keys[order]
    if drop:
        # runs of equal high bits but different keys: order them by the full key (then index)
        sh = packed >> shift
        bad = (sh[1:] == sh[:-1]) & (sk[1:] != sk[:-1])
        if bad.any():
            tie = np.zeros(n, dtype=bool)
            tie[1:] = sh[1:] == sh[:-1]
            run = np.cumsum(~tie)                       # run id of every sorted position
            bad_runs = np.unique(run[1:][bad])
            pos = np.nonzero(np.isin(run, bad_runs))[0]
            sub = order[pos]
            o = np.lexsort((sub, sk[pos]))
            order[pos] = sub[o]
            sk = keys[order]
    return order, sk


def vertex_components(edges: np.ndarray, n: int) -> tuple[int, np.ndarray]:
    """Connected components of the undirected graph on ``n`` vertices with ``edges`` (k, 2):
    (number of components, label (n,) of every vertex). Components are numbered in the order of
    their smallest vertex (the numbering of ``scipy.sparse.csgraph.connected_components``).

    Vectorised union-find: every edge whose ends have different roots hooks the larger root
    under the smaller (``minimum.at``), then pointers jump to their roots, until every edge
    joins one root. A vertex's parent never exceeds it, so the roots are the components'
    smallest vertices. An edge is carried from round to round by its ends' roots (not its ends),
    so only the edges still joining two trees are gathered. (This keeps scipy.sparse -- 0.2-0.3 s
    to import -- off the recognition path.)
    """
    parent = np.arange(n, dtype=np.int64)
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    pu, pv = e[:, 0], e[:, 1]           # the roots of every edge's ends (each vertex its own)
    while len(pu):
        differ = pu != pv
        if not differ.any():
            break
        pu, pv = pu[differ], pv[differ]   # joined edges stay joined
        hi, lo = np.maximum(pu, pv), np.minimum(pu, pv)
        np.minimum.at(parent, hi, lo)
        while True:
            jumped = parent[parent]
            if np.array_equal(jumped, parent):
                break
            parent = jumped
        # every vertex points at its root: an edge's ends now have the roots its old roots have
        pu, pv = parent[hi], parent[lo]
    roots = parent == np.arange(n)
    rank = np.cumsum(roots) - 1
    return int(roots.sum()), rank[parent]


class Topology:
    """Unique edges of ``faces`` (m, 3) over ``n_vertices`` vertices.

    ``edges``: (E, 2) vertex pairs (sorted); ``face_edges``: (m, 3) edge ids, column k being the
    edge from corner k to corner k + 1; ``edge_faces``: number of faces on each edge;
    ``edge_winding``: sum over its faces of +1 (used from low to high vertex id) / -1.
    """

    def __init__(self, faces: np.ndarray, n_vertices: int):
        f = np.asarray(faces, dtype=np.int64)
        m = len(f)
        a = np.concatenate([f[:, 0], f[:, 1], f[:, 2]])
        b = np.concatenate([f[:, 1], f[:, 2], f[:, 0]])
        forward = a < b
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        key = lo * np.int64(n_vertices) + hi
        # one stable sort of the 3m edge keys serves the unique edges, their faces and the
        # face adjacency (no second sort)
        order, start, inverse = sorted_groups(key)
        first = order[start]
        self.faces = f
        self.edges = np.stack([lo[first], hi[first]], axis=1)
        self.face_edges = inverse.reshape(3, m).T
        self.edge_faces = np.bincount(inverse, minlength=len(first))
        self.edge_winding = np.bincount(inverse, weights=np.where(forward, 1.0, -1.0),
                                        minlength=len(first))
        self._inverse = inverse
        self._order = order
        self._starts = np.nonzero(start)[0]
        self._m = m
        self._pairs = None

    @property
    def open_edges(self) -> int:
        """Edges not shared by exactly two faces (0 for a closed manifold)."""
        return int(np.count_nonzero(self.edge_faces != 2))

    @property
    def winding_consistent(self) -> bool:
        """Every shared edge is used once in each direction."""
        return bool(np.all(self.edge_winding[self.edge_faces == 2] == 0))

    def faces_on(self, edge_ids: np.ndarray) -> np.ndarray:
        """Ids (ascending, unique) of the faces that have any of the edges ``edge_ids``."""
        edge_ids = np.asarray(edge_ids, dtype=np.int64)
        count = self.edge_faces[edge_ids]
        # the faces of edge e are the sorted half-edges _starts[e] .. _starts[e] + count - 1
        first = np.repeat(self._starts[edge_ids] - (np.cumsum(count) - count), count)
        faces = self._order[first + np.arange(len(first))] % self._m
        on = np.zeros(self._m, dtype=bool)
        on[faces] = True
        return np.flatnonzero(on)

    def face_adjacency(self) -> np.ndarray:
        """(k, 2) pairs of faces sharing an edge (edges with exactly two faces), in edge order,
        each pair in the order the faces' edges were listed (corner column, then face)."""
        return self.edge_face_pairs()[1]

    def edge_face_pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """(edge ids (k,), face pairs (k, 2)) of the edges with exactly two faces (cached)."""
        if self._pairs is None:
            two = np.nonzero(self.edge_faces == 2)[0]
            s = self._starts[two]
            face_of_0 = self._order[s] % self._m
            face_of_1 = self._order[s + 1] % self._m
            self._pairs = (two, np.stack([face_of_0, face_of_1], axis=1))
        return self._pairs
