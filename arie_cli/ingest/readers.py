"""Read STL (binary and ASCII) and STEP files into watertight bodies in millimetres.

A *body* is one connected, closed triangle mesh (a solid). A file may hold one body or two (a
peg and a hole in one file); splitting and choosing is done by :mod:`arie_cli.ingest.bodies`.

STEP goes through cascadio (OpenCASCADE): its output is in metres and passes through float32;
vertices are duplicated per B-rep face and must be merged. cascadio also exposes the exact B-rep
surfaces (``include_brep=True``): cylinder and cone radii are kept per body so that features can
snap a measured round diameter to the exact one.
"""

from __future__ import annotations

import io
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from arie_cli import tolerances as tol
from arie_cli.errors import GeometryError, InputError
from arie_cli.native import quiet_c_output
from arie_cli.rows import norms
from arie_cli.ingest.topology import Topology, stable_order, unique_first_inverse, vertex_components

UNIT_SCALE_TO_MM = {"mm": 1.0, "inch": 25.4, "in": 25.4, "m": 1000.0, "cm": 10.0}
STL_SUFFIXES = (".stl",)
STEP_SUFFIXES = (".step", ".stp")


@dataclass(frozen=True)
class BrepCylinder:
    """An exact cylinder (or cone) of the B-rep, in mm, input coordinates.

    ``origin_mm``: (3,) a point on the axis; ``axis``: (3,) unit vector; ``radius_mm``: radius
    (for a cone: the radius at ``origin_mm``; ``half_angle_rad`` is 0 for a cylinder).
    """

    origin_mm: tuple[float, float, float]
    axis: tuple[float, float, float]
    radius_mm: float
    half_angle_rad: float = 0.0


@dataclass
class Body:
    """One closed solid: ``vertices`` (n, 3) float64 mm, ``faces`` (m, 3) int64, input frame."""

    vertices: np.ndarray
    faces: np.ndarray
    source: str
    brep: list[BrepCylinder] = field(default_factory=list)
    index: int = 0                     # position of the body in its file (stable order)

    def topology(self):
        """The :class:`~arie_cli.ingest.topology.Topology` of the faces (cached)."""
        t = getattr(self, "_topology", None)
        if t is None:
            t = Topology(self.faces, len(self.vertices))
            self._topology = t
        return t

    def face_normals_areas(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit face normals (m, 3) and face areas (m,) mm^2 (cached)."""
        c = getattr(self, "_normals_areas", None)
        if c is None:
            c = _normals_areas(_face_cross(self.vertices, self.faces))
            self._normals_areas = c
        return c

    def extents_mm(self) -> np.ndarray:
        """Extent (3,) of the vertices along input X, Y, Z, mm (cached): ``np.ptp(axis=0)``."""
        e = getattr(self, "_extents", None)
        if e is None:
            e = np.ptp(self.vertices, axis=0)
            self._extents = e
        return e

    def face_centroids(self) -> np.ndarray:
        """Centroid (m, 3) of every face, mm (cached): ``vertices[faces].mean(axis=1)``, bit for
        bit (numpy's mean adds the three corners in order and divides by 3)."""
        c = getattr(self, "_centroids", None)
        if c is None:
            c = _centroids(*_corners(self.vertices, self.faces))
            self._centroids = c
        return c

    def volume_mm3(self) -> float:
        """Signed volume (mm^3): positive for outward-facing faces."""
        return _volume(self.vertices, self.faces, _face_cross(self.vertices, self.faces))


def _corners(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three corners (m, 3) each of every face."""
    return vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]


def _centroids(v0: np.ndarray, v1: np.ndarray, v2: np.ndarray) -> np.ndarray:
    return (v0 + v1 + v2) / 3.0


def _face_cross(vertices: np.ndarray, faces: np.ndarray, corners=None) -> np.ndarray:
    """(v1 - v0) x (v2 - v0) of every face (m, 3): twice its area along its normal. Written
    out per component (the same products as ``np.cross``, without its temporaries).
    ``corners``: the faces' corners (:func:`_corners`) if already gathered."""
    v0, v1, v2 = _corners(vertices, faces) if corners is None else corners
    a, b = v1 - v0, v2 - v0
    n = np.empty_like(a)
    n[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    n[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    n[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return n


def _normals_areas(cross: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ln = norms(cross)
    return cross / np.where(ln > 0, ln, 1.0)[:, None], 0.5 * ln


def _volume(vertices: np.ndarray, faces: np.ndarray, cross: np.ndarray,
            first_corners: np.ndarray | None = None) -> float:
    """Signed volume (mm^3) from the face cross products: sum of (v0 - c) . cross / 6.
    ``first_corners``: ``vertices[faces[:, 0]]`` if already gathered."""
    v0 = (vertices[faces[:, 0]] if first_corners is None else first_corners) - vertices.mean(axis=0)
    return float(np.einsum("ij,ij->", v0, cross) / 6.0)


def _check_file(path: Path) -> None:
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError("no such file", path) from None
    except NotADirectoryError:
        raise InputError("no such file (a folder on its path is a file)", path) from None
    except OSError as e:
        raise InputError(f"cannot read: {e.strerror or e}", path) from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError("is a directory, expected an STL or STEP file", path)
    if not stat.S_ISREG(st.st_mode):
        raise InputError("is not a regular file, expected an STL or STEP file", path)
    if st.st_size == 0:
        raise InputError("empty file, not a mesh", path)


def _read_bytes(path: Path) -> bytes:
    """The file's bytes; an unreadable file is a one-line InputError naming it."""
    try:
        with open(path, "rb") as fh:
            return fh.read()
    except OSError as e:
        raise InputError(f"cannot read: {e.strerror or e}", path) from None


def read_meshes(path: str | Path, *, units: str | None = None) -> list[Body]:
    """Read ``path`` and return its bodies (connected closed shells), in mm.

    ``units`` (``mm``, ``inch``, ``m``; STL only -- STEP carries its own units) scales STL
    coordinates; the default for STL is mm. Raises :class:`InputError` for a missing, empty,
    unreadable or non-finite file, :class:`GeometryError` for an open (non-watertight) body.
    """
    path = Path(path)
    _check_file(path)
    suffix = path.suffix.lower()
    if units is not None and units not in UNIT_SCALE_TO_MM:
        raise InputError(f"unknown units {units!r} (expected mm, inch or m)", path)
    if suffix in STL_SUFFIXES:
        try:
            pieces = _read_stl(path, UNIT_SCALE_TO_MM[units or "mm"])
        except MemoryError:
            raise InputError("not enough memory to read it", path) from None
    elif suffix in STEP_SUFFIXES:
        pieces = _read_step(path)
    else:
        raise InputError(f"unsupported file type {suffix or '(none)'!r}: expected .stl, .step or .stp",
                         path)
    bodies: list[Body] = []
    try:
        for verts, faces, brep in pieces:
            for v, f in _split_components(verts, faces):
                bodies.append(_closed_body(v, f, path, brep, len(bodies)))
    except MemoryError:
        raise InputError("not enough memory to build its mesh", path) from None
    except (ValueError, ArithmeticError, IndexError) as e:
        # numpy/scipy failing on a degenerate mesh: still one line naming the file
        msg = (str(e).strip().splitlines() or [""])[0]
        raise GeometryError(f"cannot build a mesh from it ({type(e).__name__}: {msg})",
                            path) from e
    if not bodies:
        raise InputError("not a mesh: no triangles", path)
    return bodies


def _read_stl(path: Path, scale: float):
    data = _read_bytes(path)
    n = int.from_bytes(data[80:84], "little") if len(data) >= 84 else -1
    if not (n >= 0 and len(data) == 84 + 50 * n) and not _looks_ascii(data):
        if n < 0:
            raise InputError(f"not a readable STL: {len(data)} bytes, too short for a binary STL "
                             "(an 84-byte header) and not ASCII STL", path)
        raise InputError(f"not a readable STL: truncated or corrupt binary STL (the header says "
                         f"{n} triangles, {84 + 50 * n} bytes; the file has {len(data)})", path)
    if n >= 0 and len(data) == 84 + 50 * n:
        # binary STL: 50-byte records (normal, three corners as float32, attribute)
        rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
        # one conversion pass straight from the records (no float32 copy first)
        verts = np.frombuffer(data, dtype=rec, count=n, offset=84)["v"].astype(np.float64)
        verts = verts.reshape(-1, 3)
        faces = np.arange(3 * n, dtype=np.int64).reshape(-1, 3)
    else:
        import trimesh

        try:
            mesh = trimesh.load(io.BytesIO(data), file_type="stl", process=False, force="mesh")
        except Exception as e:  # noqa: BLE001 - any loader failure is "not a readable STL"
            raise InputError(f"not a readable STL ({type(e).__name__})", path) from None
        verts = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
        faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    if len(faces) == 0:
        raise InputError("not a mesh: no triangles", path)
    if not np.isfinite(verts).all():
        raise InputError("contains NaN or infinite coordinates", path)
    return [(verts * scale if scale != 1.0 else verts, faces, [])]


def _looks_ascii(data: bytes) -> bool:
    """ASCII STL: starts with ``solid`` and its first kilobyte is text (a binary STL's 80-byte
    header may start with ``solid`` too, but float32 records are not text)."""
    head = data[:1024]
    if not head.lstrip()[:5].lower() == b"solid":
        return False
    return b"\0" not in head and sum(c < 9 or 13 < c < 32 for c in head) == 0


def _read_step(path: Path):
    from arie_cli.ingest.glb import read_glb, step_to_glb

    data = _read_bytes(path)
    head = data[:64].lstrip()
    if not head.startswith(b"ISO-10303-21"):
        raise InputError("not a STEP file (no ISO-10303-21 header)", path)
    try:
        with quiet_c_output():          # OpenCASCADE's own prints (fd 1 and 2)
            glb = step_to_glb(data, tol_linear=tol.STEP_TOL_LINEAR_MM, tol_angular=tol.STEP_TOL_ANGULAR_RAD)
        meshes = read_glb(glb)
    except ImportError:  # pragma: no cover - cascadio is a dependency
        raise InputError("reading STEP needs the 'cascadio' package", path) from None
    except Exception as e:  # noqa: BLE001 - the translator's failures and a GLB it left unreadable
        raise InputError("not a readable STEP: OpenCASCADE could not translate it "
                         f"({type(e).__name__})", path) from None
    out = []
    # cascadio writes metres whatever the STEP unit
    scale = 1000.0
    for m in meshes:
        if len(m.faces) == 0:
            continue
        verts = m.vertices * scale
        if not np.isfinite(verts).all():
            raise InputError("contains NaN or infinite coordinates", path)
        # exact cylinders only: cones (chamfers) carry no radius that features snap to
        brep = [BrepCylinder(tuple(float(c) * scale for c in origin), tuple(float(c) for c in axis),
                             float(radius) * scale) for origin, axis, radius in m.cylinders]
        out.append((verts, m.faces, brep))
    if not out:
        raise InputError("not a mesh: the STEP file holds no solid", path)
    return out


def _mix(x: np.ndarray) -> np.ndarray:
    """splitmix64 finaliser (bijective on uint64): spreads every input bit over the key."""
    with np.errstate(over="ignore"):
        x = x ^ (x >> np.uint64(30))
        x = x * np.uint64(0xBF58476D1CE4E5B9)
        x = x ^ (x >> np.uint64(27))
        x = x * np.uint64(0x94D049BB133111EB)
        return x ^ (x >> np.uint64(31))


def _merge(verts: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge coincident vertices (equal after rounding to ``tol.MERGE_DIGITS`` decimals of a mm).

    Rows are hashed to one 64-bit key (fast 1-D sort); if two different rows ever share a
    key, the exact row-wise unique is used instead.
    """
    key = np.ascontiguousarray(np.round(verts, tol.MERGE_DIGITS) + 0.0)   # + 0.0: no -0.0
    bits = key.view(np.uint64).reshape(-1, 3)
    h = _mix(_mix(_mix(bits[:, 0]) ^ bits[:, 1]) ^ bits[:, 2])
    first, inverse = unique_first_inverse(h)
    # every row equals its key's first row, compared as bits (finite, no -0.0: the same test as
    # comparing the floats), through one gather of whole rows
    if not np.array_equal(bits.take(first[inverse], axis=0), bits):
        _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        inverse = inverse.reshape(-1)
    f = inverse[faces]
    # drop degenerate faces (two corners merged)
    good = (f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])
    return verts[first], f[good]


def _split_components(verts: np.ndarray, faces: np.ndarray):
    """Yield (vertices, faces) of each edge-connected component, largest first."""
    verts, faces = _merge(verts, faces)
    n = len(verts)
    ncomp, labels = vertex_components(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]]]), n)
    if ncomp == 1:
        return [(verts, faces)]
    # faces and vertices grouped by component with one stable sort each (not a pass over the
    # whole mesh per component); a vertex's new index is its rank within its component
    flab = labels[faces[:, 0]]
    fo, fl = stable_order(flab)
    fb = np.searchsorted(fl, np.arange(ncomp + 1))
    vo, vl = stable_order(labels)
    vb = np.searchsorted(vl, np.arange(ncomp + 1))
    remap = np.empty(n, dtype=np.int64)
    remap[vo] = np.arange(n) - vb[vl]
    comps = []
    for c in np.nonzero(fb[1:] > fb[:-1])[0]:        # components with faces (bodies)
        fsel = faces[fo[fb[c]:fb[c + 1]]]
        used = vo[vb[c]:vb[c + 1]]
        comps.append((verts[used], remap[fsel]))
    # stable, pose-independent order: by number of faces, then extent
    comps.sort(key=lambda vf: (-len(vf[1]), -float(np.ptp(vf[0], axis=0).sum())))
    return comps


def _closed_body(verts, faces, path: Path, brep, index: int) -> Body:
    topo = Topology(faces, len(verts))
    if topo.open_edges:
        raise GeometryError(f"not watertight: body {index + 1} has {topo.open_edges} open or "
                            "non-manifold edges (a closed solid is needed)", path)
    if not topo.winding_consistent:
        import trimesh

        m = trimesh.Trimesh(verts, faces, process=False, validate=False)
        trimesh.repair.fix_winding(m)
        faces = np.asarray(m.faces, dtype=np.int64)
        topo = Topology(faces, len(verts))
    body = Body(np.asarray(verts, dtype=np.float64), np.asarray(faces, dtype=np.int64),
                str(path), list(brep), index)
    body._topology = topo
    corners = _corners(body.vertices, body.faces)
    cross = _face_cross(body.vertices, body.faces, corners)
    vol = _volume(body.vertices, body.faces, cross, corners[0])
    if vol >= 0:
        body._normals_areas = _normals_areas(cross)     # computed once, with the volume
        body._centroids = _centroids(*corners)
    if vol < 0:
        body = Body(body.vertices, body.faces[:, ::-1].copy(), str(path), list(brep), index)
        vol = -vol
    if not vol > 0:
        raise GeometryError(f"body {index + 1} has no volume", path)
    return body


def largest_extent_mm(bodies: list[Body]) -> float:
    """The largest extent (mm) of ``bodies`` along an input axis."""
    return max(float(b.extents_mm().max()) for b in bodies)


def check_plausible_size(bodies: list[Body], path: str | Path, units: str | None) -> None:
    """Raise :class:`InputError` if the largest extent is outside the plausible range (mm)."""
    ext = largest_extent_mm(bodies)
    if not (tol.PLAUSIBLE_MIN_EXTENT_MM <= ext <= tol.PLAUSIBLE_MAX_EXTENT_MM):
        u = units or "mm"
        raise InputError(f"implausible size: largest extent {ext:.6g} mm when read as {u} "
                         f"(expected {tol.PLAUSIBLE_MIN_EXTENT_MM:g} to "
                         f"{tol.PLAUSIBLE_MAX_EXTENT_MM:g} mm); pass --units mm|inch|m", path)
