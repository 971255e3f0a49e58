"""The PyBullet scene: the hole part from exact convex pieces, the peg on a compliant wrist.

World = hole frame, in millimetres (see :mod:`arie_cli.sim.settings`). The hole part is one
static body whose collision shape is a compound of the SAME exact convex pieces the
configuration-space analysis uses (:func:`arie_cli.cspace.pieces.hole_convex_pieces`), each
shrunk by the collision margin because Bullet puts hull margins outside the hull. The peg is a
set of implicit cylinders (round layers) or exact convex pieces (other layers), carried by a
reduced-coordinate gantry: world -> prismatic x -> y -> z -> revolute z -> y -> x -> peg. The
revolute axes meet at the grip point, ``grip_height_mm`` above O_p on the peg axis, so joint
coordinates are the grip point's position and the peg's orientation R = Rz Ry Rx (the FANUC
fixed-axis W, P, R convention: R = Rz(R) Ry(P) Rx(W)).
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from arie_cli import tolerances as tol
from arie_cli.errors import GeometryError
from arie_cli.features.model import HoleFeatures, PegFeatures
from arie_cli.native import quiet_c_output, quiet_c_stdout
from arie_cli.sim.settings import GRAVITY_MM_S2, SimSettings

LINK_MASS_KG = 1e-3            # mass of each massless-in-principle gantry link
LINK_INERTIA_KG_MM2 = 1e-2


def shrink_convex(vertices: np.ndarray, margin_mm: float) -> np.ndarray:
    """Offset a convex piece inward by ``margin_mm``.

    vertices: (k, 3) float, mm, the corners of one convex piece. Returns (m, 3) float, the
    corners of the piece whose faces are moved ``margin_mm`` inward (exact: half-space offset
    and re-intersection). Raises GeometryError if the piece is thinner than twice the margin.
    """
    from scipy.spatial import ConvexHull, HalfspaceIntersection

    v = np.asarray(vertices, dtype=float)
    if margin_mm <= 0.0:
        return v
    hull = ConvexHull(v)
    eq = np.unique(np.round(hull.equations, 12), axis=0)        # (f, 4): n.x + c <= 0
    eq = eq.copy()
    eq[:, 3] += margin_mm                                       # move each plane inward
    centre = v[hull.vertices].mean(axis=0)
    slack = -(eq[:, :3] @ centre + eq[:, 3])
    if slack.min() <= 0.0:
        raise GeometryError(f"convex piece thinner than twice the collision margin ({margin_mm} mm)")
    pts = HalfspaceIntersection(eq, centre).intersections
    hull = ConvexHull(pts)                                      # once (Qhull is deterministic)
    return hull.points[hull.vertices]


def pieces_obj_text(pieces: list[np.ndarray]) -> str:
    """Wavefront OBJ text with one ``o`` object (convex hull faces) per piece (mm)."""
    from scipy.spatial import ConvexHull

    lines = ["# arie exact convex pieces (mm)"]
    base = 1
    for k, piece in enumerate(pieces):
        hull = ConvexHull(piece)
        lines.append(f"o piece_{k:04d}")
        for x, y, z in piece:
            lines.append(f"v {x:.9f} {y:.9f} {z:.9f}")
        for a, b, c in hull.simplices:
            lines.append(f"f {a + base} {b + base} {c + base}")
        base += len(piece)
    return "\n".join(lines) + "\n"


_SHRUNK_OBJ: dict[str, str] = {}


def shrunk_pieces_obj_text(pieces: list[np.ndarray], margin_mm: float) -> str:
    """:func:`pieces_obj_text` of the pieces shrunk by ``margin_mm``, remembered per process for
    the same pieces and margin (a Monte Carlo worker builds one scene per trial of one hole:
    shrinking the crankshaft bearing's 92 pieces and writing their text was 0.06 s of each
    trial's 0.08 s of scene building). The key is the pieces' exact bytes: the text is the
    one computed from them."""
    import hashlib

    h = hashlib.sha1(repr(float(margin_mm)).encode())
    for pc in pieces:
        a = np.ascontiguousarray(pc, dtype=float)
        h.update(repr(a.shape).encode())
        h.update(a.tobytes())
    key = h.hexdigest()
    if key not in _SHRUNK_OBJ:
        if len(_SHRUNK_OBJ) >= 4:
            _SHRUNK_OBJ.clear()
        _SHRUNK_OBJ[key] = pieces_obj_text([shrink_convex(pc, margin_mm) for pc in pieces])
    return _SHRUNK_OBJ[key]


@dataclass(frozen=True)
class PegGeometry:
    """What the scene needs of the peg (peg frame, mm): cylinders and convex pieces."""

    cylinders: tuple[tuple[float, float, float], ...]   # (radius, z_start, z_end) per round layer
    pieces: tuple[np.ndarray, ...]                      # (k, 3) convex pieces of non-round layers
    length_mm: float
    mass_kg: float
    com_z_mm: float
    inertia_kg_mm2: tuple[float, float, float]          # about the COM: (ixx, iyy, izz)


def peg_geometry(peg: PegFeatures, settings: SimSettings, *, segments: int | None = None) -> PegGeometry:
    """Round layers as exact implicit cylinders; other layers from the shared convex pieces."""
    cyl: list[tuple[float, float, float]] = []
    need_pieces = False
    mass = com = 0.0
    ixx = izz = 0.0
    parts: list[tuple[float, float, float, float]] = []    # (m, zc, r_equiv, length)
    for layer in peg.layers:
        s = layer.section
        z0, z1 = sorted((layer.z_start_mm, layer.z_end_mm))
        if s.kind == "round":
            cyl.append((s.radius_mm, z0, z1))
            r_eq = s.radius_mm
        else:
            need_pieces = True
            r_eq = 0.5 * ((s.inradius_mm or s.radius_mm) + s.radius_mm)
        m = settings.peg_density_kg_mm3 * math.pi * r_eq ** 2 * (z1 - z0)
        parts.append((m, 0.5 * (z0 + z1), r_eq, z1 - z0))
    mass = sum(p[0] for p in parts)
    if mass <= 0.0:
        raise GeometryError("peg has no volume", peg.source or None)
    com = sum(m * zc for m, zc, _, _ in parts) / mass
    for m, zc, r, h in parts:
        ixx += m * (3 * r * r + h * h) / 12.0 + m * (zc - com) ** 2
        izz += 0.5 * m * r * r
    pieces: tuple[np.ndarray, ...] = ()
    if need_pieces:
        from arie_cli.cspace.pieces import peg_convex_pieces  # the shared decomposition

        round_z = [(z0, z1) for _, z0, z1 in cyl]
        all_pieces = peg_convex_pieces(peg, segments=segments)
        keep = []
        for pc in all_pieces:   # round layers are already exact cylinders
            zc = float(np.mean(pc[:, 2]))
            if not any(z0 <= zc <= z1 for z0, z1 in round_z):
                keep.append(shrink_convex(pc, settings.collision_margin_mm))
        pieces = tuple(keep)
    return PegGeometry(tuple(cyl), pieces, peg.length_mm, mass, com, (ixx, ixx, izz))


def scene_segments(hole: HoleFeatures, clearance_mm: float | None) -> int:
    """Bore polygon resolution for the scene: sagitta <= SIM_SAGITTA_FRACTION x the radial
    clearance (the scene's polygon is centred on the circle, so its radius errs by half that
    either way), a multiple of 4 (vertices on +-X and +-Y), within [SIM_SEGMENTS_MIN, MAX]."""
    radii = [l.section.radius_mm for l in hole.layers if l.section.kind == "round"]
    if not radii:
        return tol.SIM_SEGMENTS_MIN
    c = clearance_mm if clearance_mm and clearance_mm > 0 else 0.05
    sag = tol.SIM_SAGITTA_FRACTION * c / 2.0
    r = max(radii)
    n = math.ceil(math.pi / math.acos(max(-1.0, 1.0 - sag / r))) if sag < r else tol.SIM_SEGMENTS_MIN
    n = min(max(n, tol.SIM_SEGMENTS_MIN), tol.SIM_SEGMENTS_MAX)
    return n + (-n) % 4


_CENTRED = True


def hole_pieces(hole: HoleFeatures, clearance_mm: float | None = None,
                segments: int | None = None) -> list[np.ndarray]:
    """The hole part's exact convex pieces (hole frame, mm) from the shared decomposition
    (:func:`arie_cli.cspace.pieces.hole_convex_pieces`) at the scene's resolution.

    The cspace polygons are inscribed (vertices on the circle, flats a sagitta inside). The
    scene's peg is an exact cylinder, so the scene centres the bore polygon on the true circle
    instead: vertices at 2 R / (1 + cos(pi/n)), flats as far inside R as vertices are outside.
    The bore's radius is then wrong by at most half a sagitta either way, which halves the
    segments (and the per-step cost) needed for a given accuracy."""
    from dataclasses import replace

    from arie_cli.cspace.pieces import hole_convex_pieces

    n = segments if segments is not None else scene_segments(hole, clearance_mm)
    scale = 2.0 / (1.0 + math.cos(math.pi / n)) if _CENTRED else 1.0

    def centred(section):
        if section.kind != "round":
            return section
        return replace(section, diameter_mm=float(section.diameter_mm) * scale)

    layers = tuple(replace(l, section=centred(l.section)) for l in hole.layers)
    sim_hole = replace(hole, section=centred(hole.section), layers=layers)
    return hole_convex_pieces(sim_hole, segments=n, clearance_mm=clearance_mm)


def _link(name: str, mass: float, inertia: tuple[float, float, float], com_z: float = 0.0,
          collision: str = "") -> str:
    ixx, iyy, izz = inertia
    return (f'<link name="{name}"><inertial><origin xyz="0 0 {com_z:.9f}"/><mass value="{mass:.9g}"/>'
            f'<inertia ixx="{ixx:.9g}" iyy="{iyy:.9g}" izz="{izz:.9g}" ixy="0" ixz="0" iyz="0"/>'
            f'</inertial>{collision}</link>')


def _joint(name: str, kind: str, parent: str, child: str, axis: str) -> str:
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0 0 0"/><axis xyz="{axis}"/>'
            f'<limit lower="-10000" upper="10000" effort="1e15" velocity="1e6"/>'
            f'<dynamics damping="0" friction="0"/></joint>')


def gantry_urdf(geom: PegGeometry, grip_height_mm: float, piece_files: list[str]) -> str:
    """URDF text of the wrist gantry carrying the peg (lengths mm, masses kg)."""
    li = (LINK_INERTIA_KG_MM2,) * 3
    coll = []
    for r, z0, z1 in geom.cylinders:
        zc = 0.5 * (z0 + z1) - grip_height_mm
        coll.append(f'<collision><origin xyz="0 0 {zc:.9f}"/><geometry>'
                    f'<cylinder radius="{r:.9f}" length="{z1 - z0:.9f}"/></geometry></collision>')
    for f in piece_files:
        coll.append(f'<collision><origin xyz="0 0 {-grip_height_mm:.9f}"/><geometry>'
                    f'<mesh filename="{f}"/></geometry></collision>')
    links = [_link("world", 0.0, (0.0, 0.0, 0.0))]
    names = ["gx", "gy", "gz", "grz", "gry"]
    for n in names:
        # the z carriage carries the robot's effective mass: a force-capped robot cannot fling
        # a 30 g peg at hundreds of m/s^2 when a contact lets go
        links.append(_link(n, tol.SIM_ROBOT_MASS_KG if n == "gz" else LINK_MASS_KG, li))
    wi = tol.SIM_WRIST_INERTIA_KG_MM2          # the wrist's own rotary inertia rides on the peg
    inertia = tuple(i + wi for i in geom.inertia_kg_mm2)
    links.append(_link("peg", geom.mass_kg, inertia, geom.com_z_mm - grip_height_mm,
                       "".join(coll)))
    chain = [("jx", "prismatic", "world", "gx", "1 0 0"), ("jy", "prismatic", "gx", "gy", "0 1 0"),
             ("jz", "prismatic", "gy", "gz", "0 0 1"), ("jrz", "revolute", "gz", "grz", "0 0 1"),
             ("jry", "revolute", "grz", "gry", "0 1 0"), ("jrx", "revolute", "gry", "peg", "1 0 0")]
    joints = [_joint(*c) for c in chain]
    return '<?xml version="1.0"?><robot name="arie_wrist">' + "".join(links) + "".join(joints) + "</robot>\n"


def load_pybullet():
    """Import pybullet without its build banner ("pybullet build time: ...", printed by the C
    extension on fd 2 when it loads) on stdout or stderr."""
    import sys

    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    with quiet_c_output():
        import pybullet
    return pybullet


class Scene:
    """A PyBullet DIRECT world holding the hole part and the peg on its wrist.

    hole_piece_list: list of (k, 3) arrays, hole frame, mm (unshrunk; shrunk here).
    Joint indices: 0 x, 1 y, 2 z (grip point, mm), 3 rz, 4 ry, 5 rx (rad).
    """

    def __init__(self, hole_piece_list: list[np.ndarray], geom: PegGeometry, settings: SimSettings,
                 client: int | None = None):
        """``client``: build in that (kept) PyBullet connection, reset first and left open by
        :meth:`close` (a worker running many trials); None: a connection of its own."""
        p = load_pybullet()
        self.p = p
        self.settings = settings
        self.geom = geom
        self.grip_height_mm = settings.grip_height_mm if settings.grip_height_mm is not None \
            else min(geom.length_mm, tol.SIM_GRIP_HEIGHT_MAX_MM)
        self._owns_connection = client is None
        if client is None:
            with quiet_c_output():              # connect's own prints (fd 1 and 2)
                self.cid = p.connect(p.DIRECT)
        else:
            self.cid = client
            p.resetSimulation(physicsClientId=client)
        try:
            with quiet_c_stdout():
                self._build(hole_piece_list)
        except Exception:
            if self._owns_connection:
                p.disconnect(self.cid)
            raise

    def _build(self, hole_piece_list: list[np.ndarray]) -> None:
        p, s, cid = self.p, self.settings, self.cid
        p.setGravity(0, 0, -GRAVITY_MM_S2, physicsClientId=cid)
        p.setPhysicsEngineParameter(fixedTimeStep=s.time_step_s, numSolverIterations=s.solver_iterations,
                                    numSubSteps=0, deterministicOverlappingPairs=1,
                                    contactBreakingThreshold=s.contact_breaking_threshold,
                                    physicsClientId=cid)
        if s.solver == "lcp_pgs":
            p.setPhysicsEngineParameter(constraintSolverType=p.CONSTRAINT_SOLVER_LCP_PGS,
                                        globalCFM=s.global_cfm, physicsClientId=cid)
        if s.solver == "dantzig":
            # Bullet's MLCP Dantzig solver keeps the wedge penetration below 0.1 um, but it held
            # pegs with friction far above mu N (measured); kept selectable for comparison only.
            p.setPhysicsEngineParameter(constraintSolverType=p.CONSTRAINT_SOLVER_LCP_DANTZIG,
                                        globalCFM=s.global_cfm, physicsClientId=cid)
        with tempfile.TemporaryDirectory(prefix="arie-sim-") as tmp:
            tmpd = Path(tmp)
            obj = tmpd / "hole.obj"
            obj.write_text(shrunk_pieces_obj_text(hole_piece_list, s.collision_margin_mm))
            shape = p.createCollisionShape(p.GEOM_MESH, fileName=str(obj), meshScale=[1, 1, 1],
                                           physicsClientId=cid)
            if shape < 0:
                raise GeometryError("PyBullet could not build the hole's collision shape")
            self.hole = p.createMultiBody(baseMass=0, baseCollisionShapeIndex=shape, physicsClientId=cid)
            files = []
            for k, pc in enumerate(self.geom.pieces):
                f = tmpd / f"peg_{k:04d}.obj"
                f.write_text(pieces_obj_text([pc]))
                files.append(str(f))
            urdf = tmpd / "wrist.urdf"
            urdf.write_text(gantry_urdf(self.geom, self.grip_height_mm, files))
            self.wrist = p.loadURDF(str(urdf), useFixedBase=True,
                                    flags=p.URDF_USE_IMPLICIT_CYLINDER | p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid)
        self.peg_link = 5
        # Bullet multiplies the two bodies' friction coefficients: the hole carries 1, the peg mu
        for body, link, mu in ((self.hole, -1, 1.0), (self.wrist, self.peg_link, s.friction)):
            p.changeDynamics(body, link, collisionMargin=s.collision_margin_mm,
                             contactStiffness=s.contact_stiffness, contactDamping=s.contact_damping,
                             physicsClientId=cid)
            # (separate call: for a multibody link, friction given together with the contact
            # stiffness is silently dropped -- measured: the peg kept the default 0.5)
            p.changeDynamics(body, link, lateralFriction=mu, spinningFriction=0.0, rollingFriction=0.0,
                             restitution=0.0, physicsClientId=cid)
        for j in range(6):
            # Bullet clamps multibody joint speeds at 100 units/s by default: 100 mm/s here,
            # which silently truncates pushes that a contact has to balance within one step
            p.changeDynamics(self.wrist, j, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                             maxJointVelocity=1e7, physicsClientId=cid)
            # disable the default velocity motors; the wrist sets its own
            p.setJointMotorControl2(self.wrist, j, p.VELOCITY_CONTROL, force=0.0, physicsClientId=cid)
        # the gantry links themselves never collide
        for j in range(5):
            p.setCollisionFilterGroupMask(self.wrist, j, 0, 0, physicsClientId=cid)
        self.moving_mass_kg = tol.SIM_ROBOT_MASS_KG + 2 * LINK_MASS_KG + self.geom.mass_kg  # on the z joint
        self.wrist_inertia_kg_mm2 = tol.SIM_WRIST_INERTIA_KG_MM2

    def close(self) -> None:
        if not self._owns_connection:           # a kept connection stays for the next trial
            return
        try:
            self.p.disconnect(self.cid)
        except Exception:  # noqa: BLE001 - already gone
            pass

    def __enter__(self) -> "Scene":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
