"""The GLB reader of the STEP path (arie_cli.ingest.glb) against trimesh's glTF loader, and the
STEP path's imports (no trimesh, no scipy, no second copy of cascadio's translator)."""

from __future__ import annotations

import io
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from arie_cli import tolerances as tol
from arie_cli.ingest.glb import GlbError, read_glb, step_to_glb

ROOT = Path(__file__).resolve().parents[1]
LIBRARY_STEPS = sorted(ROOT.glob("parts/*/*.step"))


def _trimesh_meshes(glb: bytes):
    scene = trimesh.load(io.BytesIO(glb), file_type="glb")
    return scene.dump(concatenate=False)


@pytest.mark.parametrize("path", LIBRARY_STEPS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_library_step_reads_as_trimesh_reads_it(path):
    glb = step_to_glb(path.read_bytes(), tol_linear=tol.STEP_TOL_LINEAR_MM,
                      tol_angular=tol.STEP_TOL_ANGULAR_RAD)
    ours = read_glb(glb)
    theirs = _trimesh_meshes(glb)
    assert len(ours) == len(theirs) >= 1
    # ours lists the meshes in the file's node order, trimesh in its own: pair them by content
    theirs = sorted(theirs, key=lambda m: (len(m.faces), tuple(m.vertices[0])))
    ours = sorted(ours, key=lambda m: (len(m.faces), tuple(m.vertices[0])))
    for a, b in zip(ours, theirs):
        # bit for bit: the same float32 -> float64 conversion, no merge on either side
        assert np.array_equal(a.vertices, np.asarray(b.vertices, dtype=np.float64))
        assert np.array_equal(a.faces, np.asarray(b.faces, dtype=np.int64))
        prims = [p for p in b.metadata["cascadio"]["brep_primitives"] if type(p).__name__ == "Cylinder"]
        assert [(tuple(p.origin), tuple(p.axis), p.radius) for p in prims] == list(a.cylinders)


def test_node_transforms_match_trimesh(tmp_path):
    """Meshes under nested nodes with TRS and matrix transforms: world coordinates as trimesh
    computes them (to 1e-12 of the size)."""
    box = trimesh.creation.box((1.0, 2.0, 3.0))
    cyl = trimesh.creation.cylinder(radius=0.5, height=2.0, sections=24)
    scene = trimesh.Scene()
    a = trimesh.transformations.rotation_matrix(0.7, [1, 2, 3], [0.1, 0.2, 0.3])
    a[:3, 3] += [5.0, -1.0, 2.0]
    scene.add_geometry(box, node_name="box", geom_name="box", transform=a)
    b = trimesh.transformations.rotation_matrix(-1.1, [0, 1, 0])
    b[:3, 3] = [0.0, 4.0, 0.0]
    scene.add_geometry(cyl, node_name="cyl", geom_name="cyl", parent_node_name="box", transform=b)
    glb = scene.export(file_type="glb")
    ours = read_glb(glb)
    theirs = _trimesh_meshes(glb)
    assert len(ours) == 2
    key = lambda v: len(v)  # noqa: E731 - the two meshes differ in vertex count
    for a_, b_ in zip(sorted(ours, key=lambda m: key(m.vertices)),
                      sorted(theirs, key=lambda m: key(m.vertices))):
        assert a_.faces.shape == np.asarray(b_.faces).shape
        got = a_.vertices[a_.faces]
        want = np.asarray(b_.vertices)[np.asarray(b_.faces)]
        assert np.abs(got - want).max() < 1e-12 * 10


@pytest.mark.parametrize("blob, words", [
    (b"", "header"),
    (b"glTF" + struct.pack("<II", 2, 1000) + b"\0" * 12, "truncated"),
    (b"glTF" + struct.pack("<II", 2, 24) + b"\0" * 12, "JSON chunk"),
    (b"not a glb at all, just text", "header")])
def test_bad_glb_is_a_named_error(blob, words):
    with pytest.raises(GlbError, match=words):
        read_glb(blob)


def test_step_path_imports_neither_trimesh_nor_scipy():
    """Reading a STEP pair costs cascadio's translator, not trimesh/networkx/scipy imports
    (0.6 s of a compile); a later ``import cascadio`` reuses the translator already loaded."""
    code = (
        "import sys\n"
        "from arie_cli.pipeline import load_pair\n"
        f"load_pair({str(ROOT / 'parts/crankshaft/peg.step')!r}, {str(ROOT / 'parts/crankshaft/hole.step')!r})\n"
        "bad = sorted(m for m in ('trimesh', 'scipy', 'networkx', 'cascadio') if m in sys.modules)\n"
        "print('imported:' + ','.join(bad))\n"
        "import cascadio\n"
        "assert cascadio.to_glb_bytes is sys.modules['cascadio._core'].to_glb_bytes\n"
        "print('reused')\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert r.returncode == 0, r.stderr
    first, second = r.stdout.strip().splitlines()[-2:]
    assert first == "imported:", f"on the STEP path: {first}"
    assert second == "reused"


@pytest.mark.parametrize("seed", range(6))
def test_vertex_components_match_scipy(seed):
    """The numpy union-find of the mesh splitter against scipy's connected_components (an
    independent implementation): same count, same labels (numbered by smallest vertex)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    from arie_cli.ingest.topology import vertex_components

    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 3000))
    k = int(rng.integers(0, 2 * n))
    edges = rng.integers(0, n, size=(k, 2))
    if seed % 2:                                  # long chains in a shuffled order: many hooks
        perm = rng.permutation(n)
        edges = np.vstack([edges[: k // 8], np.column_stack([perm[:-1], perm[1:]])[: n // 2]])
    want_n, want = connected_components(
        coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n, n)), directed=False)
    got_n, got = vertex_components(edges, n)
    assert got_n == want_n
    assert np.array_equal(got, want)


def test_vertex_components_of_a_mesh_with_isolated_vertices():
    faces = np.array([[0, 1, 2], [2, 1, 3], [5, 6, 7]])
    from arie_cli.ingest.topology import vertex_components

    n, labels = vertex_components(
        np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]]]), 9)
    assert n == 4                                   # {0,1,2,3}, {4}, {5,6,7}, {8}
    assert labels.tolist() == [0, 0, 0, 0, 1, 2, 2, 2, 3]
