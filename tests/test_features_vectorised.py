"""The vectorised helpers of ingest and recognition give what the plain per-item versions give,
bit for bit (the golden programs carry the last bits of the features)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from arie_cli.features import patches
from arie_cli.ingest.topology import Topology, stable_order, unique_first_inverse


@pytest.mark.parametrize("kind", ["small", "int40", "uint64", "uint64_ties", "negative"])
def test_stable_order_is_the_stable_argsort(kind):
    rng = np.random.default_rng(7)
    n = 20000
    if kind == "small":
        k = rng.integers(0, 5, n)
    elif kind == "int40":
        k = rng.integers(0, 2 ** 40, n)
    elif kind == "uint64":
        k = rng.integers(0, 2 ** 63, n, dtype=np.uint64) * np.uint64(2) + np.uint64(1)
    elif kind == "uint64_ties":
        # equal high bits, different low bits: the runs the packing must put in key order
        base = rng.integers(0, 2 ** 20, n, dtype=np.uint64) << np.uint64(44)
        k = base | rng.integers(0, 4, n, dtype=np.uint64)
    else:
        k = rng.integers(-1000, 1000, n)
    order, sk = stable_order(k)
    ref = np.argsort(k, kind="stable")
    assert np.array_equal(order, ref)
    assert np.array_equal(sk, k[ref])
    first, inverse = unique_first_inverse(k)
    u, ufirst, uinv = np.unique(k, return_index=True, return_inverse=True)
    assert np.array_equal(k[first], u) and np.array_equal(first, ufirst)
    assert np.array_equal(inverse, uinv.reshape(-1))


def test_topology_and_face_adjacency_as_before():
    m = trimesh.creation.icosphere(4)
    f = np.asarray(m.faces)
    nv = len(m.vertices)
    t = Topology(f, nv)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    es = np.sort(e, axis=1)
    _, fi, inv = np.unique(es[:, 0] * nv + es[:, 1], return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    assert np.array_equal(t.edges, es[fi])
    assert np.array_equal(t.face_edges, inv.reshape(3, -1).T)
    order = np.argsort(inv, kind="stable")
    counts = np.bincount(inv)
    s = np.concatenate([[0], np.cumsum(counts)[:-1]])[counts == 2]
    want = np.stack([order[s] % len(f), order[s + 1] % len(f)], axis=1)
    assert np.array_equal(t.face_adjacency(), want)


def test_faces_on_edges_are_the_faces_using_them():
    m = trimesh.creation.icosphere(3)
    f = np.asarray(m.faces)
    t = Topology(f, len(m.vertices))
    rng = np.random.default_rng(4)
    for size in (0, 1, 7, len(t.edges) // 3, len(t.edges)):
        ids = np.sort(rng.choice(len(t.edges), size=size, replace=False))
        chosen = np.zeros(len(t.edges), dtype=bool)
        chosen[ids] = True
        want = np.flatnonzero(chosen[t.face_edges].any(axis=1))
        assert np.array_equal(t.faces_on(ids), want)


def _rings_visiting_every_face(sl, h):
    """Slicer.rings as it was written first: every vertex of every face tested."""
    from arie_cli.features.slicing import _cycles

    d = sl.z - h
    s = d > 0.0
    e0, e1 = sl.edges[:, 0], sl.edges[:, 1]
    idx = np.nonzero(s[e0] != s[e1])[0]
    if len(idx) == 0:
        return []
    a, b = e0[idx], e1[idx]
    t = (d[a] / (d[a] - d[b]))[:, None]
    pts = sl.v[a, :2] + t * (sl.v[b, :2] - sl.v[a, :2])
    pid = np.full(len(sl.edges), -1, dtype=np.int64)
    pid[idx] = np.arange(len(idx))
    fs = s[sl.f]
    mixed = fs.any(axis=1) & ~fs.all(axis=1)
    fsm = fs[mixed]
    nxt_corner = np.roll(fsm, -1, axis=1)
    up = np.argmax(~fsm & nxt_corner, axis=1)
    down = np.argmax(fsm & ~nxt_corner, axis=1)
    fe = sl.face_edges[mixed]
    rows = np.arange(len(fe))
    nxt = np.full(len(idx), -1, dtype=np.int64)
    nxt[pid[fe[rows, up]]] = pid[fe[rows, down]]
    if (nxt < 0).any():
        return []
    return [pts[c] for c in _cycles(nxt) if len(c) >= 3]


@pytest.mark.parametrize("shape", ["sphere", "annulus"])
def test_slice_rings_as_when_every_face_was_visited(shape):
    from arie_cli.features.slicing import Slicer

    if shape == "sphere":
        m = trimesh.creation.icosphere(4)
    else:
        m = trimesh.creation.annulus(r_min=1.0, r_max=2.0, height=3.0, sections=64)
    v = np.asarray(m.vertices, dtype=np.float64)
    sl = Slicer(v, np.asarray(m.faces))
    zs = np.unique(v[:, 2])
    heights = np.concatenate([zs[::7], 0.5 * (zs[1:] + zs[:-1])[::5], [zs[0] - 1, zs[-1] + 1]])
    for h in heights:
        got, want = sl.rings(float(h)), _rings_visiting_every_face(sl, float(h))
        assert len(got) == len(want)
        assert all(np.array_equal(a, b) for a, b in zip(got, want))


def test_weighted_outer_sum_is_the_face_by_face_sum():
    rng = np.random.default_rng(3)
    for k in (0, 1, 5, 40000, 65536, 65537, 100001, 131073):
        w, x = rng.random(k), rng.normal(size=(k, 3))
        ref = (w[:, None, None] * x[:, :, None] * x[:, None, :]).sum(axis=0)
        assert np.array_equal(patches.weighted_outer_sum(w, x), ref)


@pytest.mark.parametrize("sections, n", [(40, 6), (600, 2)])
def test_patch_vertices_and_chords_as_per_patch(sections, n):
    # (600, 2): patches of more edges than the 256 longest the chord search starts from
    m = trimesh.creation.cylinder(radius=4.0, height=10.0, sections=sections)
    v, f = np.asarray(m.vertices, dtype=np.float64), np.asarray(m.faces, dtype=np.int64)
    t = Topology(f, len(v))
    rng = np.random.default_rng(1)
    labels = rng.integers(0, n, len(f)).astype(np.int32)
    got = patches._vertices_per_label(f, labels, n, len(v))
    faces_of = patches._faces_per_label(labels, n)
    edges = patches._Edges(v, t)
    for c in range(n):
        fidx = np.nonzero(labels == c)[0]
        assert np.array_equal(faces_of[c], fidx)
        assert np.array_equal(got[c], np.unique(f[fidx]))
        for a in (rng.normal(size=3), np.array([0.0, 0.0, 1.0]), [1e-7, -2e-7, 1.0]):
            a = np.asarray(a, dtype=np.float64) / np.linalg.norm(a)
            assert edges.longest_across(fidx, a) == patches._longest_across(v, f[fidx], a)


@pytest.mark.parametrize("noise", [0.0, 1e-7, 1e-3])
def test_chord_search_on_a_fine_cylinder_is_the_whole_pass(noise):
    # thousands of equal edges along the axis: the estimate keeps the few that can win
    m = trimesh.creation.cylinder(radius=6.5, height=12.0, sections=3000)
    v = np.asarray(m.vertices, dtype=np.float64)
    v = v + np.random.default_rng(2).normal(scale=noise, size=v.shape)
    f = np.asarray(m.faces, dtype=np.int64)
    edges = patches._Edges(v, Topology(f, len(v)))
    side = np.flatnonzero(np.abs(np.asarray(m.face_normals)[:, 2]) < 0.5)
    for a in ([0.0, 0.0, 1.0], [1e-6, 0.0, 1.0], [0.3, 0.1, 1.0]):
        a = np.asarray(a) / np.linalg.norm(a)
        for fidx in (side, side[::7], np.arange(len(f))):
            assert edges.longest_across(fidx, a) == patches._longest_across(v, f[fidx], a)


def test_plane_fit_is_trimesh_plane_fit():
    from trimesh.points import plane_fit

    rng = np.random.default_rng(5)
    for n in (3, 10, 5000):
        p = rng.normal(size=(n, 3)) * [5.0, 3.0, 0.01] + [1.0, -2.0, 7.0]
        c0, n0 = plane_fit(p)
        c1, n1 = patches.plane_fit(p)
        assert np.array_equal(c0, c1) and np.array_equal(n0, n1)


def test_largest_distance_inside_the_hull_equals_shapelys():
    """sections._max_distance_to_ring (the convexity measure) against shapely's point distance,
    for noisy rings of either orientation, a non-convex cross and with an early-exit bound."""
    import shapely
    from shapely.geometry import Polygon

    from arie_cli.features.sections import _max_distance_to_ring

    rng = np.random.default_rng(7)
    cross = np.array([[-2, -7], [2, -7], [2, -2], [7, -2], [7, 2], [2, 2], [2, 7], [-2, 7], [-2, 2], [-7, 2],
                      [-7, -2], [-2, -2]], float)
    rings = [cross, cross[::-1]]
    for n in (8, 64, 700, 5000):
        a = np.linspace(0, 2 * np.pi, n, endpoint=False)
        r = 5 + rng.normal(0, 0.01, n)
        ring = np.column_stack([r * np.cos(a), r * np.sin(a)])
        rings += [ring, ring[::-1]]
    for ring in rings:
        hull = Polygon(ring).convex_hull
        ref = float(shapely.distance(shapely.points(ring), hull.exterior).max())
        h = np.asarray(hull.exterior.coords)[:-1]
        assert _max_distance_to_ring(ring, h) == pytest.approx(ref, abs=1e-12)
        for bound in (0.5 * ref, 2.0 * ref + 1e-9):
            got = _max_distance_to_ring(ring, h, at_most=bound)
            assert (got <= bound) == (ref <= bound)


def _cycles_by_walking(nxt):
    """The reference: walk each cycle from its smallest unseen index."""
    n = len(nxt)
    seen = np.zeros(n, dtype=bool)
    out = []
    for start in range(n):
        if seen[start]:
            continue
        cyc, j = [start], int(nxt[start])
        while j != start:
            cyc.append(j)
            j = int(nxt[j])
        seen[cyc] = True
        out.append(np.asarray(cyc))
    return out


@pytest.mark.parametrize("seed", range(20))
def test_section_cycles_match_walking_them(seed):
    from arie_cli.features.slicing import _cycles

    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 3000))
    if seed % 2:                                    # one or a few long cycles (fine sections)
        order = rng.permutation(n)
        nxt = np.empty(n, dtype=np.int64)
        nxt[order] = np.roll(order, -1)
    else:
        nxt = rng.permutation(n)
    got, want = _cycles(nxt), _cycles_by_walking(nxt)
    assert len(got) == len(want)
    assert all(np.array_equal(a, b) for a, b in zip(got, want))


@pytest.mark.parametrize("seed", range(20))
def test_ring_positions_match_a_dict_lookup(seed):
    from arie_cli.features.sections import _positions_in

    rng = np.random.default_rng(seed)
    ring = np.round(rng.normal(size=(int(rng.integers(0, 60)), 2)), 1)
    if len(ring) > 2 and seed % 2:
        ring[0] = ring[-1]                          # a repeated vertex: the last index wins
    pick = ring[rng.integers(0, len(ring), size=15)] if len(ring) else np.zeros((0, 2))
    pts = np.vstack([pick, np.round(rng.normal(size=(15, 2)), 1)])
    index = {(float(x), float(y)): k for k, (x, y) in enumerate(ring)}
    want = [index.get((float(x), float(y)), -1) for x, y in pts]
    assert _positions_in(pts, ring).tolist() == want
    assert _positions_in(np.array([[-0.0, 1.0]]), np.array([[0.0, 1.0]])).tolist() == [0]


def _plus(arm: float, width: float) -> np.ndarray:
    a, w = arm, width / 2.0
    return np.array([[w, -w], [a, -w], [a, w], [w, w], [w, a], [-w, a], [-w, w], [-a, w], [-a, -w],
                     [-w, -w], [-w, -a], [w, -a]], dtype=float)


@pytest.mark.parametrize("case", ["plus", "plus_turned", "l", "misfit"])
def test_non_convex_clearance_prefilter_keeps_every_deciding_yaw(case):
    """_gaps_general (vertex prefilter) against evaluating every yaw with _gap_general: the
    same maximum, at the same yaws, with the same ties; the yaws it skips are misses."""
    from shapely import affinity
    from shapely.geometry import Polygon

    from arie_cli import tolerances as tol
    from arie_cli.features import pair

    peg = _plus(3.0, 1.0)
    hole = _plus(3.05, 1.1)
    if case == "plus_turned":
        hole = np.asarray(affinity.rotate(Polygon(hole), 17.0, origin=(0, 0)).exterior.coords)[:-1]
    elif case == "l":
        peg = np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [0, 3]], dtype=float) - 1.5
        hole = np.array([[-0.05, -0.05], [4.05, -0.05], [4.05, 1.05], [1.05, 1.05], [1.05, 3.05],
                         [-0.05, 3.05]]) - 1.5
    elif case == "misfit":
        hole = _plus(2.9, 1.1)                      # arms too short: no yaw fits
    yaws = np.concatenate([np.linspace(0, 2 * math.pi, tol.CLEARANCE_YAW_SAMPLES, endpoint=False),
                           pair._side_alignments(peg, hole)])
    pp, hp = Polygon(peg), Polygon(hole)
    f = lambda y: pair._gap_general(pp, hp, y)  # noqa: E731
    full = np.array([f(y) for y in yaws])
    fast = pair._gaps_general(peg, pp, hp, yaws, f)
    kept = np.isfinite(fast)
    assert np.array_equal(fast[kept], full[kept])
    assert (full[~kept] < -1e-9).all()
    assert fast.max() == full.max()
    assert set(np.flatnonzero(fast >= fast.max() - 1e-7)) == set(np.flatnonzero(full >= full.max() - 1e-7))
    if case == "misfit":
        assert kept.all() and full.max() < 0
    else:
        assert full.max() > 0 and (~kept).sum() > len(yaws) // 2     # the prefilter did cut


@pytest.mark.parametrize("k", [2, 3])
def test_row_norms_are_numpys(k):
    from arie_cli.rows import norms

    rng = np.random.default_rng(11 + k)
    for n in (0, 1, 7, 5000):
        x = rng.normal(size=(n, k)) * 10.0 ** rng.uniform(-6, 6, size=(n, 1))
        for a in (x, x[::3], np.asfortranarray(x)):
            assert np.array_equal(norms(a), np.linalg.norm(a, axis=1))


def test_vertex_merge_sees_a_hash_collision(monkeypatch):
    from arie_cli.ingest import readers

    rng = np.random.default_rng(8)
    corners = np.round(rng.normal(size=(40, 3)), 3)
    faces = rng.permutation(np.repeat(np.arange(40), 3)).reshape(-1, 3)
    verts = corners[faces].reshape(-1, 3)              # every corner listed per face, as in STL
    tri = np.arange(len(verts)).reshape(-1, 3)
    v, f = readers._merge(verts, tri)
    assert len(v) == len(np.unique(verts, axis=0))
    monkeypatch.setattr(readers, "_mix", lambda x: np.zeros_like(x))   # every row one key
    v2, f2 = readers._merge(verts, tri)
    assert len(v2) == len(v) and np.array_equal(v2[f2], v[f])
