"""STEP files through gmsh/OpenCASCADE: loadable by trimesh+cascadio, exact B-rep, bounds,
names, two bodies, poses, byte-identical rebuilds, isolation of gmsh state."""

from __future__ import annotations

import io
import json
import math
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from arie_cli.cad import (Body, Box, Chamfer, Cylinder, HolePart, Keyed, Peg, Prism, Round, chamfer45,
                          compose, cross, l_shape, mesh, pair, random_pose, rectangle, regular_polygon,
                          rotation, step_bytes, translation, write_step)

FINE = dict(tol_linear=0.001, tol_angular=0.05, tol_relative=False)


def load_mm(data: bytes) -> trimesh.Scene:
    scene = trimesh.load(io.BytesIO(data), file_type="step", **FINE)
    assert scene.units == "meters"            # cascadio always returns metres
    return scene.convert_units("millimeters")


def brep(data: bytes) -> dict[str, list]:
    import cascadio

    glb = cascadio.load(data, file_type="step", tol_linear=0.01, include_brep=True)
    scene = trimesh.load(io.BytesIO(glb), file_type="glb")
    return {n: g.metadata["cascadio"]["brep_primitives"] for n, g in scene.geometry.items()}


def single(scene: trimesh.Scene) -> trimesh.Trimesh:
    (g,) = scene.dump()
    g = g.copy()
    g.merge_vertices()
    return g


def test_round_peg_exact_cylinder_and_bounds():
    peg = Peg((Prism(Round(9.75), 40.0),))
    data = step_bytes(Body(peg, name="crank"), "peg.step")
    m = single(load_mm(data))
    assert m.is_watertight
    assert np.allclose(m.bounds, [[-4.875, -4.875, 0], [4.875, 4.875, 40]], atol=2e-6, rtol=0)
    # tessellated at 1 um chord: volume below the exact one by at most the chord's share
    exact = math.pi * 4.875 ** 2 * 40
    assert exact * (1 - 3e-4) < m.volume <= exact * (1 + 1e-6)
    (prims,) = brep(data).values()
    cyl = [p for p in prims if type(p).__name__ == "Cylinder"]
    assert len(cyl) == 1 and cyl[0].radius * 1000 == pytest.approx(4.875, abs=1e-9)


def test_stepped_peg_and_chamfered_hole_brep():
    peg = Peg((Prism(Round(22.5), 15.0), Prism(Round(26.5), 15.0), Prism(Round(29.5), 20.0)),
              chamfer45(0.5))
    radii = sorted(p.radius * 1000 for p in next(iter(brep(step_bytes(peg)).values()))
                   if type(p).__name__ == "Cylinder")
    assert radii == pytest.approx([11.25, 13.25, 14.75], abs=1e-9)
    hole = HolePart(Box(30, 30, 20), (Prism(Round(12.0), 15.0),), through=False,
                    mouth_chamfer=Chamfer(0.5, 1.0))
    data = step_bytes(hole)
    prims = next(iter(brep(data).values()))
    (cone,) = [p for p in prims if type(p).__name__ == "Cone"]
    assert math.degrees(cone.semi_angle) == pytest.approx(math.degrees(math.atan2(0.5, 1.0)), abs=1e-7)
    (cyl,) = [p for p in prims if type(p).__name__ == "Cylinder"]
    assert cyl.radius * 1000 == pytest.approx(6.0, abs=1e-9)
    m = single(load_mm(data))
    assert m.is_watertight
    assert np.allclose(m.bounds, [[-15, -15, -20], [15, 15, 0]], atol=2e-6, rtol=0)
    assert m.volume == pytest.approx(hole.volume_mm3(), rel=2e-5)


@pytest.mark.parametrize("solid", [
    Peg((Prism(rectangle(10.0, 10.0), 30.0),), Chamfer(1.0, 0.5)),
    Peg((Prism(cross(14.0, 4.0), 20.0),)),
    HolePart(Box(30, 30, 20), (Prism(regular_polygon(3, side_mm=12.2), 20.0),)),
    HolePart(Box(30, 30, 20), (Prism(rectangle(10.1, 10.1), 15.0),), through=False,
             mouth_chamfer=chamfer45(0.5)),
    HolePart(Box(30, 30, 20), (Prism(cross(14.1, 4.1), 15.0),), through=False),
    HolePart(Box(30, 30, 20), (Prism(cross(14.1, 4.1), 15.0),), through=False,
             mouth_chamfer=chamfer45(0.5)),
    Peg((Prism(l_shape(14.0, 10.0, 4.0), 20.0),), Chamfer(0.4, 0.6)),
], ids=["square_peg_chamfer", "cross_peg", "triangle_hole", "square_hole_chamfer", "cross_hole",
        "cross_hole_chamfer", "l_peg_chamfer"])
def test_polyhedral_step_matches_mesh_exactly(solid):
    """Polygon parts are exact polyhedra in both writers: same volume and bounds."""
    m = single(load_mm(step_bytes(solid)))
    ref = mesh(solid)
    assert m.is_watertight
    assert m.volume == pytest.approx(solid.volume_mm3(), rel=1e-6)       # float32 coordinates
    assert np.allclose(m.bounds, ref.bounds, atol=2e-6, rtol=0)


def test_two_bodies_named_in_one_file(tmp_path):
    peg = Peg((Prism(Round(9.75), 40.0),))
    hole = HolePart(Cylinder(24.0, 12.0), (Prism(Round(9.8), 12.0),))
    path = write_step(pair(peg, hole, gap_mm=5.0), tmp_path / "pair.step")
    scene = load_mm(path.read_bytes())
    assert sorted(scene.geometry) == ["hole", "peg"]
    bounds = {n: b for n, b in ((n, scene.geometry[n].bounds) for n in scene.geometry)}
    # pose of each geometry node in the scene (identity here: placement is in the B-rep)
    world = {scene.graph[node][1]: scene.graph[node][0] for node in scene.graph.nodes_geometry}
    for n in bounds:
        bounds[n] = trimesh.transform_points(scene.geometry[n].vertices, world[n])
    def z_range_and_radius(v):
        return [v[:, 2].min(), v[:, 2].max(), np.hypot(v[:, 0], v[:, 1]).max()]

    # tessellation vertices lie on the true circles: the largest radius is exact
    assert z_range_and_radius(bounds["peg"]) == pytest.approx([5.0, 45.0, 4.875], abs=2e-6)
    assert z_range_and_radius(bounds["hole"]) == pytest.approx([-12.0, 0.0, 12.0], abs=2e-6)


@pytest.mark.parametrize("P", [random_pose(5, max_translation_mm=50), random_pose(6),
                               compose(translation(3, -4, 5), rotation((1, 1, 0), 180.0)),
                               rotation((0, 0, 1), 179.9999), rotation((0.3, -1, 2), 1e-7)],
                         ids=["random5", "random6", "half_turn", "near_half_turn", "tiny"])
def test_pose_is_applied_in_the_brep(P):
    hole = HolePart(Box(30, 20, 10), (Prism(rectangle(8.0, 6.0), 10.0),))
    m = single(load_mm(step_bytes(Body(hole, P))))
    ref = mesh(hole, pose=P)
    assert np.allclose(m.bounds, ref.bounds, atol=5e-6, rtol=0)
    assert m.volume == pytest.approx(hole.volume_mm3(), rel=1e-6)
    # every corner of the posed mesh is a vertex of the STEP mesh
    d = np.linalg.norm(ref.vertices[:, None, :] - m.vertices[None, :, :], axis=2).min(axis=1)
    assert d.max() < 5e-6


def test_rebuilds_are_byte_identical_and_clock_free(tmp_path):
    peg = Peg((Prism(Round(11.95), 30.0),), chamfer45(0.3))
    a = step_bytes(peg, "a.step")
    b = step_bytes(peg, "a.step")
    assert a == b
    header = a.split(b"ENDSEC;")[0].decode()
    assert "FILE_NAME('a.step','2000-01-01T00:00:00'" in header
    assert "PRODUCT('peg','peg'" in a.decode()
    write_step(peg, tmp_path / "a.step")
    assert (tmp_path / "a.step").read_bytes() == a
    with pytest.raises(Exception, match="--force"):
        write_step(peg, tmp_path / "a.step")


def test_gmsh_state_of_the_caller_is_untouched():
    gmsh = pytest.importorskip("gmsh")
    # gmsh.initialize() resets SIGPIPE to its default action in the calling process (C level,
    # invisible to signal.getsignal) and finalize() leaves it so: this test is the caller, and
    # a pytest process left like that was killed (exit 141) by a later test's broken worker
    # pipe. arie itself runs gmsh only in worker subprocesses.
    sigpipe = signal.getsignal(signal.SIGPIPE)
    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("mine")
        gmsh.model.occ.addSphere(0, 0, 0, 1.0)
        gmsh.model.occ.synchronize()
        step_bytes(Peg((Prism(Round(5.0), 5.0),)))
        assert gmsh.model.getCurrent() == "mine"
        assert gmsh.model.getEntities(3) == [(3, 1)]
    finally:
        gmsh.finalize()
        signal.signal(signal.SIGPIPE, sigpipe)


def test_worker_reports_failure_in_one_line(tmp_path):
    worker = Path(__file__).resolve().parents[1] / "arie_cli" / "cad" / "_occ_worker.py"
    r = subprocess.run([sys.executable, "-P", str(worker), str(tmp_path / "x.step")],
                       input=json.dumps({"bodies": [{"solid": {"type": "bogus"}}],
                                         "overshoot_mm": 1.0}),
                       capture_output=True, text=True)
    assert r.returncode == 1
    assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.step").exists()


def test_missing_gmsh_is_a_clear_error(monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "gmsh" else real(n, *a))
    with pytest.raises(RuntimeError, match=r"needs gmsh.*arie\[parts\]"):
        step_bytes(Peg((Prism(Round(5.0), 5.0),)))


def test_keyed_shaft_is_cylinder_plus_planar_key():
    peg = Peg((Prism(Keyed(12.0, 4.0, 2.0), 30.0),))
    data = step_bytes(peg)
    prims = next(iter(brep(data).values()))
    cyl = [p for p in prims if type(p).__name__ == "Cylinder"]
    assert len(cyl) == 1 and cyl[0].radius * 1000 == pytest.approx(6.0, abs=1e-9)
    m = single(load_mm(data))
    assert m.is_watertight
    exact = peg.volume_mm3()
    assert exact * (1 - 3e-4) < m.volume <= exact * (1 + 1e-6)  # chords of the 1 um tessellation
    assert m.bounds[1, 1] == pytest.approx(8.0, abs=2e-6)      # flat top of the key


_MASS = """
import gmsh, json, sys
gmsh.initialize(interruptible=False)
gmsh.option.setNumber("General.Terminal", 0)
out = {}
for f in sys.argv[1:]:
    gmsh.clear()
    tags = gmsh.model.occ.importShapes(f)
    gmsh.model.occ.synchronize()
    out[f] = [gmsh.model.occ.getMass(d, t) for d, t in tags if d == 3]
gmsh.finalize()
print(json.dumps(out))
"""


def brep_volumes(*paths) -> dict[str, list[float]]:
    """Exact B-rep volumes (mm^3) of every solid, re-read by OpenCASCADE in a subprocess."""
    r = subprocess.run([sys.executable, "-c", _MASS, *map(str, paths)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_posed_round_parts_stay_analytic(tmp_path):
    """Poses are applied as rotation + translation: cylinders and cones stay exact."""
    peg = Peg((Prism(Round(9.75), 40.0),), chamfer45(0.5))
    hole = HolePart(Cylinder(24.0, 12.0), (Prism(Round(9.8), 12.0),), mouth_chamfer=chamfer45(0.4))
    path = write_step(pair(peg, hole, pose=random_pose(21)), tmp_path / "posed.step")
    kinds = {n: sorted({type(p).__name__ for p in prims}) for n, prims in brep(path.read_bytes()).items()}
    assert kinds == {"peg": ["Cone", "Cylinder", "Plane"], "hole": ["Cone", "Cylinder", "Plane"]}
    (vols,) = brep_volumes(path).values()
    assert vols == pytest.approx([peg.volume_mm3(), hole.volume_mm3()], rel=1e-10)


def test_library_step_volumes_are_exact(parts_dir):
    index = json.loads((parts_dir / "index.json").read_text())
    files, expect = [], {}
    for rec in index["parts"]:
        for role in ("peg_step", "hole_step", "pair_step"):
            if role in rec["files"]:
                f = str(parts_dir / rec["files"][role])
                files.append(f)
                expect[f] = {"peg_step": [rec["peg"]["volume_mm3"]],
                             "hole_step": [rec["hole"]["volume_mm3"]],
                             "pair_step": [rec["peg"]["volume_mm3"], rec["hole"]["volume_mm3"]]}[role]
    got = brep_volumes(*files)
    for f in files:
        assert got[f] == pytest.approx(expect[f], rel=1e-9), f


@pytest.mark.parametrize("solid", [
    Peg((Prism(rectangle(10.0, 10.0), 20.0),), chamfer45(0.5)),
    Peg((Prism(l_shape(14.0, 10.0, 4.0), 20.0),), Chamfer(0.4, 0.6)),
    HolePart(Box(30, 30, 20), (Prism(cross(14.1, 4.1), 15.0),), through=False,
             mouth_chamfer=chamfer45(0.5)),
    HolePart(Box(30, 30, 20), (Prism(regular_polygon(3, side_mm=12.2), 20.0),),
             mouth_chamfer=Chamfer(0.5, 1.0)),
], ids=["square_peg", "l_peg", "cross_hole", "triangle_hole"])
def test_polygon_chamfers_are_planar_and_exact(solid, tmp_path):
    path = write_step(solid, tmp_path / "c.step")
    (prims,) = brep(path.read_bytes()).values()
    assert {type(p).__name__ for p in prims} == {"Plane"}     # no B-spline chamfer faces
    (vols,) = brep_volumes(path).values()
    assert vols == pytest.approx([solid.volume_mm3()], rel=1e-10)
