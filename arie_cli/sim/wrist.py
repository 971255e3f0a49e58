"""The compliant wrist: soft float in x/y, push along -Z_h, orientation held.

Poses are O_p in the hole frame (mm) with the peg orientation as FANUC fixed-axis angles
(W, P, R) in degrees, R = Rz(R) Ry(P) Rx(W). Internally the gantry joints carry the grip point
(``grip_height_mm`` up the peg axis from O_p) and the angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from arie_cli import tolerances as tol
from arie_cli.sim.scene import Scene
from arie_cli.sim.settings import FORCE_SCALE, GRAVITY_MM_S2, TORQUE_SCALE_NMM

HOLD_GAIN = 1.0            # position servo gain of held axes (Bullet's ERP-like gain)
POSITION_FORCE_N = 1e5     # force of a position-held linear axis, N (stiff robot)
RIGID_TORQUE_NMM = 1e9     # "rigid" orientation hold, N mm


def servo_gains(mass: float, dt_s: float) -> tuple[float, float]:
    """Stiffness and damping (world units) of an explicit PD servo on ``mass`` (kg, or an
    inertia in kg mm^2) stepped at ``dt_s``: the deadbeat pair K = m / dt^2, D = m / dt.

    The servo's force is computed before each step and Bullet integrates semi-implicitly, so
    per step x' = (1 - a) x + (1 - b) v dt with a = K dt^2 / m, b = D dt / m: stable only for
    a < 4 - 2 b, and a = b = 1 puts both poles at 0 (an error is gone in two steps, no
    ringing) -- the stiffest the step allows without overshoot. The stiffness therefore goes
    as 1 / dt^2: 2.5e6 N mm/rad on the 1e4 kg mm^2 wrist and 500 N/mm on the 2 kg carriage at
    2 ms (the gains tuned for 1 ms, a = 0.3 and b = 0.9, gave 4x less at 2 ms, and the rigid
    0.5 deg wedge then held 0.4983 deg; 0.4992 deadbeat)."""
    return mass / dt_s ** 2, mass / dt_s


def rot_wpr(w_deg: float, p_deg: float, r_deg: float) -> np.ndarray:
    """3x3 rotation Rz(r) Ry(p) Rx(w) (degrees in)."""
    w, p, r = math.radians(w_deg), math.radians(p_deg), math.radians(r_deg)
    cw, sw, cp, sp, cr, sr = math.cos(w), math.sin(w), math.cos(p), math.sin(p), math.cos(r), math.sin(r)
    # the three factors in one array (called twice a time step: one allocation, not three)
    rx, ry, rz = np.array((1.0, 0.0, 0.0, 0.0, cw, -sw, 0.0, sw, cw,
                           cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp,
                           cr, -sr, 0.0, sr, cr, 0.0, 0.0, 0.0, 1.0)).reshape(3, 3, 3)
    return rz @ ry @ rx


def rot_z(a_rad: float) -> np.ndarray:
    c, s = math.cos(a_rad), math.sin(a_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def twist_about_z(rot: np.ndarray) -> float:
    """The twist angle (rad) of the swing-twist split of ``rot`` about its frame's z axis:
    ``rot = swing @ Rz(twist)`` with ``swing`` a rotation about an axis square to z
    (quaternion (w, x, y, z): twist = 2 atan2(z, w))."""
    w2 = 1.0 + rot[0, 0] + rot[1, 1] + rot[2, 2]      # 4 w^2
    z4w = rot[1, 0] - rot[0, 1]                         # 4 w z
    # 2 atan2(z, w) = 2 atan2(4wz, 4w^2), valid for w > 0 (rotations below 180 deg)
    return 2.0 * math.atan2(z4w, w2)


def axis_of(w_deg: float, p_deg: float, r_deg: float) -> tuple[float, float, float]:
    """The peg axis Z_p in the hole frame for a FANUC (W, P, R): the third column of
    :func:`rot_wpr`, in plain floats (called every time step: a numpy 3x3 product per call
    cost more than the arithmetic)."""
    w, p, r = math.radians(w_deg), math.radians(p_deg), math.radians(r_deg)
    cw, sw, cp, sp, cr, sr = math.cos(w), math.sin(w), math.cos(p), math.sin(p), math.cos(r), math.sin(r)
    return (cr * sp * cw + sr * sw, sr * sp * cw - cr * sw, cp * cw)


def wpr_of(rot: np.ndarray) -> tuple[float, float, float]:
    """Inverse of :func:`rot_wpr`: (W, P, R) in degrees (|P| < 90)."""
    p = math.asin(max(-1.0, min(1.0, -rot[2, 0])))
    w = math.atan2(rot[2, 1], rot[2, 2])
    r = math.atan2(rot[1, 0], rot[0, 0])
    return math.degrees(w), math.degrees(p), math.degrees(r)


def gantry_jacobian(rz: float, ry: float) -> np.ndarray:
    """The angular velocity (hole frame) per unit rate of the gantry's angles (rz, ry, rx), as
    the columns of a 3x3: R = Rz(rz) Ry(ry) Rx(rx) turns about Z_h, then the once-turned Y,
    then the twice-turned X."""
    cz, sz, cy, sy = math.cos(rz), math.sin(rz), math.cos(ry), math.sin(ry)
    return np.array([[0.0, -sz, cz * cy],
                     [0.0, cz, sz * cy],
                     [1.0, 0.0, -sy]])


def rotation_vector(rot: np.ndarray) -> np.ndarray:
    """The axis times the angle (rad) of a rotation matrix (angles below 180 deg)."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rot.tolist()
    v = np.array((0.5 * (r21 - r12), 0.5 * (r02 - r20), 0.5 * (r10 - r01)))
    s = math.sqrt(float(v.dot(v)))                   # sin(angle) (np.linalg.norm's own sum, less overhead)
    c = 0.5 * ((r00 + r11 + r22) - 1.0)              # cos(angle) (the trace, summed as np.trace does)
    if s < 1e-12:
        return v
    return v * (math.atan2(s, c) / s)


def grip_torque(held: np.ndarray, angles, rates, kp: float, kd: float, cap: float) -> np.ndarray:
    """The gantry angles' generalised torques (world units) of a grip that is one isotropic
    torsional spring (``kp``) and damper (``kd``) about the orientation ``held``: the torque
    kp e - kd omega in the hole frame (e the rotation vector from the peg's orientation to
    ``held``, omega its angular velocity), of magnitude at most ``cap`` (the grip slips),
    mapped to the angles (rz, ry, rx) by the transpose of :func:`gantry_jacobian`."""
    rz, ry, rx = (float(a) for a in angles)
    jac = gantry_jacobian(rz, ry)
    actual = rot_wpr(math.degrees(rx), math.degrees(ry), math.degrees(rz))
    omega = jac @ np.asarray(rates, dtype=float)
    tau = kp * rotation_vector(held @ actual.T) - kd * omega
    n = math.sqrt(float(tau.dot(tau)))
    if n > cap:
        tau *= cap / n
    return jac.T @ tau


@dataclass(frozen=True)
class WristState:
    """One sample: O_p (mm), peg orientation (W, P, R deg), tilt of the axis from Z_h (deg),
    grip-point velocity along Z (mm/s), contact force on the peg (N, hole frame) and the
    deepest penetration (mm, >= 0)."""

    op_mm: tuple[float, float, float]
    wpr_deg: tuple[float, float, float]
    tilt_deg: float
    vz_mm_s: float
    force_n: tuple[float, float, float]
    force_mag_n: float
    penetration_mm: float
    lowest_z_mm: float


class Wrist:
    """Drives the gantry of a :class:`Scene`. Call :meth:`apply` before every step."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self.p = scene.p
        self.cid = scene.cid
        self.body = scene.wrist
        s = scene.settings
        self.torque_cap = (RIGID_TORQUE_NMM if s.grip_torque_cap_nmm is None else s.grip_torque_cap_nmm)
        self.floating = (False, False)
        self.twist_free = False       # soft float about the peg's own axis (rz of the tool frame)
        self.target_wpr = (0.0, 0.0, 0.0)
        self.target_grip = np.zeros(3)
        self.z_mode = "hold"          # hold | force | velocity
        self.push_force_n = 0.0
        self.push_speed_mm_s = 0.0
        self.force_cap_n = 0.0
        self.z_ref = 0.0
        self.push_n = 0.0             # the z servo's last downward force, N
        self._motors: list[tuple | None] = [None] * 6   # each joint's solver motor as last set
        self._target_rot: tuple | None = None           # (target_wpr, rot_wpr of it) as last computed
        # per-step constants of apply() (world units)
        dt = s.time_step_s
        self._float_damping = tol.SIM_FLOAT_DAMPING_N_S_MM * FORCE_SCALE
        self._weight = scene.moving_mass_kg * GRAVITY_MM_S2
        self._z_gains = servo_gains(scene.moving_mass_kg, dt)
        self._r_end = max([c[0] for c in scene.geom.cylinders] + [0.0])

    # -- kinematics -------------------------------------------------------------------------
    def grip_of(self, op_mm, wpr_deg) -> np.ndarray:
        axis = rot_wpr(*wpr_deg)[:, 2]
        return np.asarray(op_mm, dtype=float) + self.scene.grip_height_mm * axis

    def joint_angles(self, wpr_deg) -> tuple[float, float, float]:
        """Gantry angles (rz, ry, rx) in rad for a FANUC (W, P, R)."""
        w, p_, r = wpr_deg
        return math.radians(r), math.radians(p_), math.radians(w)

    def reset(self, op_mm, wpr_deg) -> None:
        """Teleport the peg to a pose (at rest) and hold it there."""
        g = self.grip_of(op_mm, wpr_deg)
        ang = self.joint_angles(wpr_deg)
        for j, q in enumerate((*g, *ang)):
            self.p.resetJointState(self.body, j, float(q), 0.0, physicsClientId=self.cid)
        self.target_grip = g.copy()
        self.target_wpr = tuple(float(a) for a in wpr_deg)
        self.z_mode = "hold"

    # -- commands ---------------------------------------------------------------------------
    def set_float(self, x: bool, y: bool) -> None:
        """Soft float on/off per axis; switching it off holds the current position."""
        if not x or not y:
            q = self.joint_positions()
            if not x:
                self.target_grip[0] = q[0]
            if not y:
                self.target_grip[1] = q[1]
        self.floating = (bool(x), bool(y))

    def set_twist_free(self, free: bool) -> None:
        """Soft float about the peg's own axis on/off. Switching it off holds the orientation the
        peg has about its axis then (the command follows the actual twist, as FOLLOW UP does);
        returns nothing: the executor reads :meth:`twist_lag_deg` first if it keeps the turn."""
        if self.twist_free and not free:
            self.target_wpr = wpr_of(self.held_rotation())
        self.twist_free = bool(free)

    def current_rotation(self) -> np.ndarray:
        js = self.p.getJointStates(self.body, (3, 4, 5), physicsClientId=self.cid)
        return rot_wpr(math.degrees(js[2][0]), math.degrees(js[1][0]), math.degrees(js[0][0]))

    def twist_lag_deg(self) -> float:
        """How far the peg is turned about its own axis from the commanded orientation (deg,
        positive counter-clockwise about Z_p): the twist part of R_cmd^T R_actual."""
        return math.degrees(twist_about_z(rot_wpr(*self.target_wpr).T @ self.current_rotation()))

    def held_rotation(self) -> np.ndarray:
        """The orientation the servo holds: the command, but with the twist free its turn about the
        peg axis replaced by the peg's own (swing-twist split: only the axis is held)."""
        memo = self._target_rot
        if memo is not None and memo[0] is self.target_wpr:    # the same command as last time
            rt = memo[1]
        else:
            rt = rot_wpr(*self.target_wpr)
            self._target_rot = (self.target_wpr, rt)
        if not self.twist_free:
            return rt
        return rt @ rot_z(math.radians(self.twist_lag_deg()))

    def set_orientation(self, wpr_deg) -> None:
        """Hold this orientation (about the grip point)."""
        self.target_wpr = tuple(float(a) for a in wpr_deg)

    def push_force(self, force_n: float) -> None:
        """Constant push along -Z_h (net force on the peg, gravity compensated)."""
        self.z_mode, self.push_force_n = "force", float(force_n)

    def push_velocity(self, speed_mm_s: float, force_cap_n: float) -> None:
        """Move down at ``speed_mm_s`` unless that takes more than ``force_cap_n``."""
        if self.z_mode != "velocity":
            self.z_ref = self.joint_positions()[2]
        self.z_mode, self.push_speed_mm_s, self.force_cap_n = "velocity", float(speed_mm_s), float(force_cap_n)

    def hold_z(self) -> None:
        self.target_grip[2] = self.joint_positions()[2]
        self.z_mode = "hold"

    def move_grip(self, target_mm) -> None:
        """Position-hold the grip point at ``target_mm`` (floating axes excepted)."""
        self.target_grip = np.asarray(target_mm, dtype=float).copy()
        self.z_mode = "hold"

    # -- per step ---------------------------------------------------------------------------
    def joint_positions(self) -> list[float]:
        return [st[0] for st in self.p.getJointStates(self.body, range(6), physicsClientId=self.cid)]

    def _motor(self, j: int, setting: tuple) -> None:
        """Set joint ``j``'s solver motor (``("free",)``: off, so that explicit torques drive the
        joint; ``("hold", target)``: a position motor) unless it already is so: Bullet keeps a
        motor's setting from step to step (only a joint torque lasts one step), and the calls
        were a tenth of a trial's time."""
        if self._motors[j] == setting:
            return
        p = self.p
        if setting[0] == "free":
            p.setJointMotorControl2(self.body, j, p.VELOCITY_CONTROL, targetVelocity=0.0, force=0.0,
                                    physicsClientId=self.cid)
        else:
            p.setJointMotorControl2(self.body, j, p.POSITION_CONTROL, targetPosition=setting[1],
                                    force=POSITION_FORCE_N * FORCE_SCALE, positionGain=HOLD_GAIN,
                                    velocityGain=1.0, physicsClientId=self.cid)
        self._motors[j] = setting

    def apply(self) -> None:
        p, b, cid = self.p, self.body, self.cid
        damping = self._float_damping
        js = p.getJointStates(b, range(6), physicsClientId=cid)
        joints: list[int] = []          # the joints driven by an explicit torque this step
        torques: list[float] = []
        for j in (0, 1):
            if self.floating[j]:
                # soft float: no stiffness, viscous damping only (a floating robot axis is not
                # an ice puck: without it one touch sends the 2 kg carriage sliding for mm)
                self._motor(j, ("free",))
                joints.append(j)
                torques.append(-damping * js[j][1])
            else:
                self._motor(j, ("hold", float(self.target_grip[j])))
        weight = self._weight
        if self.z_mode == "force":
            self._motor(2, ("free",))
            joints.append(2)
            torques.append(-self.push_force_n * FORCE_SCALE + weight)
        elif self.z_mode == "velocity":
            # explicit force-capped position servo on a reference moving down at the push speed
            # (a solver velocity motor is a hard constraint that pushes through soft contacts);
            # the reference never runs further ahead than the cap allows (no wind-up)
            z, vz = js[2][:2]
            dt = self.scene.settings.time_step_s
            kp, kd = self._z_gains
            cap = self.force_cap_n * FORCE_SCALE
            self.z_ref -= self.push_speed_mm_s * dt
            self.z_ref = min(max(self.z_ref, z - cap / kp), z + cap / kp)
            f = kp * (self.z_ref - z) + kd * (-self.push_speed_mm_s - vz)
            f = max(-cap, min(cap, f))
            self.push_n = -f / FORCE_SCALE
            self._motor(2, ("free",))
            joints.append(2)
            torques.append(f + weight)
        else:
            self._motor(2, ("hold", float(self.target_grip[2])))
        # orientation: explicit torque on each revolute joint (a solver position motor is a hard
        # constraint and rotates the peg through the hole wall). Rigid wrist: a stiff PD servo.
        # Compliant grip: a torsional spring (grip_stiffness) about the commanded orientation,
        # critically damped, slipping at grip_torque_cap.
        s = self.scene.settings
        inertia = self.scene.wrist_inertia_kg_mm2
        dt = s.time_step_s
        cap = self.torque_cap * TORQUE_SCALE_NMM
        if s.grip_stiffness_nmm_rad is None:
            # the stiff robot: a deadbeat servo on each of the gantry's angles
            kp, kd = servo_gains(inertia, dt)
            held = wpr_of(self.held_rotation()) if self.twist_free else self.target_wpr
            for j, q in zip((3, 4, 5), self.joint_angles(held)):
                tau = kp * (q - js[j][0]) - kd * js[j][1]
                self._motor(j, ("free",))
                joints.append(j)
                torques.append(max(-cap, min(cap, tau)))
        else:
            # the grip: one torsional spring about the held orientation, the same in every
            # direction (a spring on each gantry angle is not: away from the x-only tilt its
            # stiffness matrix (J J^T)^-1 couples a swing into the free twist)
            kp = s.grip_stiffness_nmm_rad * TORQUE_SCALE_NMM
            kd = 2.0 * math.sqrt(kp * inertia)
            tau = grip_torque(self.held_rotation(), (js[3][0], js[4][0], js[5][0]),
                              (js[3][1], js[4][1], js[5][1]), kp, kd, cap)
            for j, t in zip((3, 4, 5), tau):
                self._motor(j, ("free",))
                joints.append(j)
                torques.append(t)
        p.setJointMotorControlArray(b, joints, p.TORQUE_CONTROL, forces=torques, physicsClientId=cid)

    def state(self) -> WristState:
        p, cid = self.p, self.cid
        js = p.getJointStates(self.body, range(6), physicsClientId=cid)
        wpr = (math.degrees(js[5][0]), math.degrees(js[4][0]), math.degrees(js[3][0]))
        ax, ay, az = axis_of(*wpr)
        h = self.scene.grip_height_mm
        op = (js[0][0] - h * ax, js[1][0] - h * ay, js[2][0] - h * az)
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, az))))
        fx = fy = fz = 0.0
        pen = 0.0
        for c in p.getContactPoints(self.scene.wrist, self.scene.hole, physicsClientId=cid):
            fn = c[9]
            if fn > 0.0:
                # normal on B (hole) points toward A (peg); Bullet reports the friction impulses
                # along its directions as applied to B, so they act on the peg with - (measured:
                # a peg pushed +x while sliding reports +x friction)
                n, f1, d1, f2, d2 = c[7], c[10], c[11], c[12], c[13]
                fx += fn * n[0] - f1 * d1[0] - f2 * d2[0]
                fy += fn * n[1] - f1 * d1[1] - f2 * d2[1]
                fz += fn * n[2] - f1 * d1[2] - f2 * d2[2]
            pen = max(pen, -c[8])
        f = (fx / FORCE_SCALE, fy / FORCE_SCALE, fz / FORCE_SCALE)
        low = op[2] - self._r_end * math.sqrt(max(0.0, 1.0 - az ** 2))
        return WristState(op, wpr, tilt, float(js[2][1]), f, math.sqrt(f[0] ** 2 + f[1] ** 2 + f[2] ** 2),
                          float(pen), float(low))
