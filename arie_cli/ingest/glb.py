"""STEP -> triangles through OpenCASCADE (cascadio), without trimesh.

cascadio translates a STEP file to a binary glTF (GLB) in metres, one mesh primitive per solid,
with the exact B-rep surfaces in the ``TM_brep_faces`` extension. Two costs of the obvious route
(``import cascadio`` and ``trimesh.load`` of the GLB) are import costs, not work: cascadio's
package ``__init__`` imports its trimesh plug-in, and trimesh imports networkx and scipy -- about
0.6 s of a 2 s ``arie compile``, against 0.07 s for cascadio's translator itself and a few
milliseconds for reading the GLB. So this module

* loads cascadio's compiled translator (``cascadio._core``) on its own and registers it under its
  own name, so that a later ``import cascadio`` (the CAD writers, trimesh's STEP loader) reuses it;
  if that module or its ``to_glb_bytes`` is not there (another cascadio layout), it imports the
  package and calls ``cascadio.load`` -- the same translator, with the same arguments;
* reads the GLB with numpy: the glTF 2.0 container, the node tree (``matrix`` or TRS), triangle
  primitives (``mode`` 4) and their ``POSITION`` / ``indices`` accessors, and the cylinders of
  ``TM_brep_faces``. For cascadio's output this gives the vertices and faces ``trimesh.load``
  gives, bit for bit (both convert the float32 positions to float64 and neither merges; checked
  by ``tests/test_ingest_glb.py``).
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import json
import struct
import sys
from dataclasses import dataclass

import numpy as np

from arie_cli import interrupts

_GLB_MAGIC = b"glTF"
_CHUNK_JSON = 0x4E4F534A
_CHUNK_BIN = 0x004E4942
_COMPONENT = {5120: "<i1", 5121: "<u1", 5122: "<i2", 5123: "<u2", 5125: "<u4", 5126: "<f4"}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


class GlbError(ValueError):
    """The GLB is not one this reader understands (the message says what)."""


@dataclass(frozen=True)
class GlbMesh:
    """One triangle primitive in the GLB's units (metres for cascadio), node transform applied."""

    vertices: np.ndarray                 # (n, 3) float64
    faces: np.ndarray                    # (m, 3) int64
    cylinders: tuple[tuple[tuple[float, float, float], tuple[float, float, float], float], ...]
    # (origin, unit axis, radius) of each exact B-rep cylinder of the primitive, GLB units


def _translator():
    """cascadio's ``to_glb_bytes`` and ``FileType`` without importing cascadio's package.

    The loading runs with SIGINT/SIGTERM deferred (:mod:`arie_cli.interrupts`): it goes round
    ``builtins.__import__``, whose wrapper defers every other import, and a ``KeyboardInterrupt``
    raised inside the extension's initialisation deallocates the half-made module, which
    crashed the process (SIGSEGV in cascadio's module dealloc, seen in 1 of ~50 interrupted
    compiles under load)."""
    with interrupts.deferred():
        return _load_translator()


def _load_translator():
    mod = sys.modules.get("cascadio._core")
    if mod is None and "cascadio" in sys.modules:
        mod = getattr(sys.modules["cascadio"], "_core", None)
    if mod is None:
        spec = importlib.util.find_spec("cascadio")
        for folder in (spec.submodule_search_locations or []) if spec else []:
            for suffix in importlib.machinery.EXTENSION_SUFFIXES:
                path = f"{folder}/_core{suffix}"
                try:
                    loader = importlib.machinery.ExtensionFileLoader("cascadio._core", path)
                    core_spec = importlib.util.spec_from_file_location("cascadio._core", path,
                                                                       loader=loader)
                    if core_spec is None:
                        continue
                    mod = importlib.util.module_from_spec(core_spec)
                except (ImportError, OSError):
                    mod = None
                    continue
                sys.modules["cascadio._core"] = mod
                core_spec.loader.exec_module(mod)
                break
            if mod is not None:
                break
    if mod is not None and hasattr(mod, "to_glb_bytes") and hasattr(mod, "FileType"):
        return mod
    return None


def step_to_glb(data: bytes, *, tol_linear: float, tol_angular: float,
                brep_types: frozenset[str] = frozenset({"cylinder"})) -> bytes:
    """cascadio's GLB of the STEP bytes ``data`` (tolerances in metres / radians, absolute).

    Meshed on one thread: OpenCASCADE's parallel mesher gives the same bytes and was 10-20 %
    slower on the library's parts (thread start-up for a few thousand triangles)."""
    core = _translator()
    if core is not None:
        return core.to_glb_bytes(data=data, file_type=core.FileType.STEP, tol_linear=tol_linear,
                                 tol_angular=tol_angular, tol_relative=False, merge_primitives=True,
                                 use_parallel=False, include_brep=True, brep_types=set(brep_types),
                                 include_materials=False)
    import cascadio                      # another layout of the package: its public call

    return cascadio.load(data, file_type="step", tol_linear=tol_linear, tol_angular=tol_angular,
                         tol_relative=False, use_parallel=False, include_brep=True,
                         brep_types=set(brep_types))


def _chunks(glb: bytes) -> tuple[dict, bytes]:
    if len(glb) < 20 or glb[:4] != _GLB_MAGIC:
        raise GlbError("not a binary glTF (no 'glTF' header)")
    _, _version, length = struct.unpack_from("<4sII", glb, 0)
    if length > len(glb):
        raise GlbError(f"truncated GLB ({len(glb)} of {length} bytes)")
    doc, binary, at = None, b"", 12
    while at + 8 <= length:
        size, kind = struct.unpack_from("<II", glb, at)
        body = glb[at + 8: at + 8 + size]
        if len(body) < size:
            raise GlbError("truncated GLB chunk")
        if kind == _CHUNK_JSON and doc is None:
            doc = json.loads(body.decode("utf-8"))
        elif kind == _CHUNK_BIN and not binary:
            binary = body
        at += 8 + size
    if doc is None:
        raise GlbError("GLB without its JSON chunk")
    return doc, binary


def _accessor(doc: dict, binary: bytes, index: int) -> np.ndarray:
    acc = doc["accessors"][index]
    width = _WIDTH[acc["type"]]
    dtype = np.dtype(_COMPONENT[acc["componentType"]])
    count = int(acc["count"])
    if "bufferView" not in acc:                      # all zeros by the specification
        return np.zeros((count, width), dtype=dtype)
    view = doc["bufferViews"][acc["bufferView"]]
    if view.get("buffer", 0) != 0:
        raise GlbError("a buffer other than the GLB's own binary chunk")
    start = int(view.get("byteOffset", 0)) + int(acc.get("byteOffset", 0))
    item = dtype.itemsize * width
    stride = int(view.get("byteStride", 0)) or item
    if count and start + stride * (count - 1) + item > len(binary):
        raise GlbError("an accessor runs past the binary chunk")
    raw = np.frombuffer(binary, dtype=np.uint8, count=stride * (count - 1) + item if count else 0,
                        offset=start) if count else np.zeros(0, dtype=np.uint8)
    if stride == item:
        out = raw.view(dtype).reshape(count, width)
    else:
        out = np.lib.stride_tricks.as_strided(raw, shape=(count, item), strides=(stride, 1))
        out = np.ascontiguousarray(out).view(dtype).reshape(count, width)
    return out


def _local(node: dict) -> np.ndarray:
    if "matrix" in node:
        return np.asarray(node["matrix"], dtype=np.float64).reshape(4, 4).T   # column-major
    m = np.eye(4)
    if "scale" in node:
        m = np.diag([*map(float, node["scale"]), 1.0])
    if "rotation" in node:
        x, y, z, w = map(float, node["rotation"])
        r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        rot = np.eye(4)
        rot[:3, :3] = r
        m = rot @ m
    if "translation" in node:
        t = np.eye(4)
        t[:3, 3] = np.asarray(node["translation"], dtype=np.float64)
        m = t @ m
    return m


def _cylinders(prim: dict) -> tuple:
    ext = (prim.get("extensions") or {}).get("TM_brep_faces") or {}
    out = []
    for face in ext.get("faces") or []:
        if not isinstance(face, dict) or face.get("type") != "cylinder":
            continue
        try:
            out.append((tuple(float(c) for c in face["origin"]), tuple(float(c) for c in face["axis"]),
                        float(face["radius"])))
        except (KeyError, TypeError, ValueError):
            continue
    return tuple(out)


def _moved(cyl: tuple, world: np.ndarray) -> tuple:
    """A cylinder (origin, axis, radius) under the node transform ``world`` (rigid or uniformly
    scaled, as a node tree of solids is)."""
    origin, axis, radius = cyl
    lin = world[:3, :3]
    o = lin @ np.asarray(origin) + world[:3, 3]
    a = lin @ np.asarray(axis)
    scale = float(np.linalg.norm(a)) / max(float(np.linalg.norm(axis)), 1e-300)
    return tuple(map(float, o)), tuple(map(float, a / np.linalg.norm(a))), float(radius) * scale


def read_glb(glb: bytes) -> list[GlbMesh]:
    """The triangle primitives of a GLB, each with its node's world transform applied, in the
    order the scene's node tree lists them (depth first)."""
    doc, binary = _chunks(glb)
    nodes = doc.get("nodes") or []
    scenes = doc.get("scenes") or []
    roots = scenes[int(doc.get("scene", 0))].get("nodes", []) if scenes else range(len(nodes))
    out: list[GlbMesh] = []
    stack = [(int(i), np.eye(4)) for i in reversed(list(roots))]
    seen = 0
    while stack:
        i, parent = stack.pop()
        seen += 1
        if seen > 100 * (len(nodes) + 1):
            raise GlbError("the node tree has a cycle")
        node = nodes[i]
        world = parent @ _local(node)
        if "mesh" in node:
            for prim in doc["meshes"][int(node["mesh"])].get("primitives", []):
                if prim.get("mode", 4) != 4 or "POSITION" not in prim.get("attributes", {}):
                    continue
                verts = _accessor(doc, binary, prim["attributes"]["POSITION"]).astype(np.float64)
                if "indices" in prim:
                    faces = _accessor(doc, binary, prim["indices"]).reshape(-1).astype(np.int64)
                else:
                    faces = np.arange(len(verts), dtype=np.int64)
                faces = faces[: len(faces) // 3 * 3].reshape(-1, 3)
                if len(faces) and (faces.min() < 0 or faces.max() >= len(verts)):
                    raise GlbError("a triangle index past the vertex list")
                cyl = _cylinders(prim)
                if not np.array_equal(world, np.eye(4)):
                    verts = verts @ world[:3, :3].T + world[:3, 3]
                    cyl = tuple(_moved(c, world) for c in cyl)
                out.append(GlbMesh(verts, faces, cyl))
        for c in reversed(node.get("children", [])):
            stack.append((int(c), world))
    return out
