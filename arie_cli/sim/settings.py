"""Simulation settings: the measured PyBullet set-up of ``shared/reference/simulation.md``.

The world is in millimetres: 1 unit = 1 mm, masses in kg, so a force of 1 N is 1000 units
(kg mm/s^2) and a torque of 1 N mm is 1000 units (kg mm^2/s^2). :data:`FORCE_SCALE` converts.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from arie_cli import tolerances as tol

FORCE_SCALE = 1000.0          # N -> kg mm / s^2 (world units)
TORQUE_SCALE_NMM = 1000.0     # N mm -> kg mm^2 / s^2 (world units)
GRAVITY_MM_S2 = 9810.0
TIME_STEP_S = tol.SIM_TIME_STEP_S      # the fixed step: chosen (and measured) in tolerances


@dataclass(frozen=True)
class SimSettings:
    """Every knob of the simulated cell. Units in the names; angles in degrees."""

    time_step_s: float = TIME_STEP_S
    solver_iterations: int = tol.SIM_SOLVER_ITERATIONS
    # the yaw probes' pushes and holds (None: solver_iterations); see tolerances
    probe_solver_iterations: int | None = tol.SIM_PROBE_SOLVER_ITERATIONS
    solver: str = tol.SIM_SOLVER                 # "pgs" (Bullet's iterative default); "dantzig"
    global_cfm: float = tol.SIM_GLOBAL_CFM
    # Bore polygon resolution of the scene (None: cspace's choice for the pair's clearance)
    segments: int | None = None
    collision_margin_mm: float = tol.SIM_COLLISION_MARGIN_MM
    contact_stiffness: float = tol.SIM_CONTACT_STIFFNESS
    contact_damping: float = 2.0 * math.sqrt(tol.SIM_CONTACT_STIFFNESS * 0.02)
    contact_breaking_threshold: float = tol.SIM_CONTACT_BREAKING_THRESHOLD   # x each shape's size (Bullet)
    friction: float = tol.DEFAULT_FRICTION
    peg_density_kg_mm3: float = tol.SIM_PEG_DENSITY_KG_MM3
    # Grip: the peg pivots in the gripper about the grip point like a torsional spring of this
    # stiffness about the commanded orientation (None: a rigid wrist, stiff servo), and slips
    # beyond grip_torque_cap_nmm (None: never).
    grip_stiffness_nmm_rad: float | None = tol.SIM_GRIP_STIFFNESS_NMM_RAD
    grip_torque_cap_nmm: float | None = tol.SIM_GRIP_TORQUE_CAP_NMM
    # Height of the grip point (the wrist's centre of rotation) above the peg's insertion end;
    # None = the top of the peg (or SIM_GRIP_HEIGHT_MAX_MM if the peg is longer).
    grip_height_mm: float | None = None
    # Verdicts.
    penetration_tol_mm: float | None = None     # None: see executor (fraction of the clearance)
    upright_tol_deg: float = tol.SIM_UPRIGHT_TOL_DEG
    depth_tol_mm: float = tol.SIM_DEPTH_TOL_MM
    stall_time_s: float = tol.SIM_STALL_TIME_S
    stall_progress_mm: float = tol.SIM_STALL_PROGRESS_MM
    max_time_s: float = tol.SIM_MAX_TRIAL_TIME_S
    record_every: int = tol.SIM_RECORD_EVERY_STEPS

    def to_dict(self) -> dict:
        return asdict(self)

    def rigid(self) -> "SimSettings":
        """The same cell with a perfectly rigid wrist (validation against closed forms)."""
        from dataclasses import replace

        return replace(self, grip_stiffness_nmm_rad=None, grip_torque_cap_nmm=None)
