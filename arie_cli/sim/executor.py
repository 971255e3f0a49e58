"""Run a Strategy (the IR) in the simulated cell, step by step, and judge the trial.

The robot's uncertainty is an :class:`InitialError`: a position offset (mm, hole frame) added to
every commanded position and an orientation error of the peg in the gripper (deg), so the
actual orientation is ``R_cmd @ Rx(dw) @ Ry(dp) @ Rz(dr)`` whatever the program commands.

Free-space motion (approach, tilt, slow-down, and the part of a push before the first contact)
is not integrated step by step: the peg is moved straight to where the program puts it, or down
by less than its exact distance to the hole part (``getClosestPoints``), and the simulated
clock is advanced by travel / commanded speed. Everything from the last millimetre before
contact on is integrated at the fixed time step.

Verdicts: ``inserted`` (O_p within the depth check's tolerance of its expected depth, axis
within ``upright_tol_deg`` of Z_h, or within the tilt the bore itself leaves the peg there), ``jammed`` (inside the hole, no progress for
``stall_time_s`` at the force cap), ``slipped_off`` (stalled with O_p, the centre of the peg's end,
not SIM_ENTERED_DEPTH_MM below the mouth plane: it rests on the top face or the rim), ``timeout``
(still moving at ``max_time_s``), ``invalid`` (penetration beyond ``penetration_tol_mm`` at
any time -- never counted as a success; by default SIM_TRIAL_PENETRATION_FRACTION of the radial
clearance, at least SIM_PENETRATION_TOL_MM: the iterative solver lets transient contacts sink
a few um at 50 iterations, which the closed-form checks bound at 200).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from arie_cli import ir
from arie_cli import tolerances as tol
from arie_cli.errors import ProgramError
from arie_cli.sim.scene import Scene, hole_pieces, peg_geometry
from arie_cli.sim.settings import SimSettings
from arie_cli.sim.wrist import Wrist, axis_of, rot_wpr, rot_z, wpr_of

VERDICTS = ("inserted", "jammed", "slipped_off", "timeout", "invalid")
FREE_GAP_MM = 0.3          # free-space motion is integrated from this distance to the part on
CONTACT_FORCE_N = 0.05     # a contact force above this counts as contact
DEPTH_CHECK_SPEED_FALLBACK_MM_S = 2.0
CARRY_PROJECTION_PASSES = 20   # bound on the passes of _carry_along_contacts


@dataclass(frozen=True)
class InitialError:
    """The robot's error for one trial: mm (hole frame) and deg (about the peg's axes)."""

    dx_mm: float = 0.0
    dy_mm: float = 0.0
    dz_mm: float = 0.0
    dw_deg: float = 0.0
    dp_deg: float = 0.0
    dr_deg: float = 0.0

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


@dataclass
class Series:
    """Time series of one trial, sampled every ``record_every`` steps.

    t_s: (n,) s; op_mm: (n, 3) O_p in the hole frame; wpr_deg: (n, 3); force_n: (n, 3) contact
    force on the peg (hole frame); force_mag_n: (n,); push_speed_mm_s: (n,) downward speed of
    the wrist; penetration_mm: (n,).
    """

    t_s: list = field(default_factory=list)
    op_mm: list = field(default_factory=list)
    wpr_deg: list = field(default_factory=list)
    force_n: list = field(default_factory=list)
    force_mag_n: list = field(default_factory=list)
    push_speed_mm_s: list = field(default_factory=list)
    penetration_mm: list = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(v, dtype=float) for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class TrialResult:
    """Outcome of one trial. Times in s (simulated), forces in N, lengths in mm."""

    verdict: str
    time_s: float                    # simulated time at the end of the trial
    time_to_insert_s: float | None   # from the first contact-phase step to the verdict
    max_force_n: float
    max_penetration_mm: float
    final_op_mm: tuple[float, float, float]
    final_tilt_deg: float
    error: InitialError
    message: str = ""
    series: Series | None = None
    stopped_at: str = ""             # the program step the trial ended in: "<kind> (stage n)"

    def to_dict(self) -> dict:
        return {"verdict": self.verdict, "time_s": self.time_s, "time_to_insert_s": self.time_to_insert_s,
                "max_force_n": self.max_force_n, "max_penetration_mm": self.max_penetration_mm,
                "final_op_mm": list(self.final_op_mm), "final_tilt_deg": self.final_tilt_deg,
                "error": self.error.to_dict(), "message": self.message, "stopped_at": self.stopped_at}


class _Stop(Exception):
    def __init__(self, verdict: str, message: str = ""):
        super().__init__(message)
        self.verdict, self.message = verdict, message


class Executor:
    """Interprets the steps of one :class:`arie_cli.ir.Strategy` in a fresh scene."""

    def __init__(self, strategy: ir.Strategy, settings: SimSettings, error: InitialError,
                 *, record: bool = False, scene: Scene | None = None):
        self.strategy = strategy
        self.settings = settings
        self.error = error
        self.record = record
        pair = strategy.pair
        self.scene = scene or Scene(_cached_hole_pieces(pair.hole, pair.clearance_mm, settings.segments),
                                    peg_geometry(pair.peg, settings), settings)
        self.wrist = Wrist(self.scene)
        self.p = self.scene.p
        self.r_err = rot_wpr(error.dw_deg, error.dp_deg, error.dr_deg)
        self.offset = np.array([error.dx_mm, error.dy_mm, error.dz_mm])
        self.kept_twist_deg = 0.0    # the turn about the tool Z the robot kept from a twist float
        self.probe_turns_deg: tuple[float, ...] = ()   # what a yaw probe read, per probe
        self.t = 0.0
        self.n_steps = 0
        self.t_contact_phase: float | None = None
        self.sampled = None          # the state step() sampled after the last time step, if it did
        self.max_force = 0.0
        self.max_pen = 0.0
        self.series = Series() if record else None
        self.mouth_r = _mouth_radius(pair.hole)
        # a long program (a stepped shaft pushed 40 mm at 2 mm/s) gets twice its nominal time
        self.max_time_s = max(settings.max_time_s, 2.0 * nominal_duration_s(strategy) + 5.0)
        self.stall_ref: tuple[float, float] | None = None   # (t, z) of the last progress
        self._last_commanded: ir.Pose | None = None   # the program's last commanded pose
        self._target_axis: tuple | None = None        # (wrist.target_wpr, its axis_of) of the last turn
        self.current_step: ir.Step | None = None      # the step running (where a trial stops)
        self.pen_tol_mm = settings.penetration_tol_mm if settings.penetration_tol_mm is not None \
            else max(tol.SIM_PENETRATION_TOL_MM, tol.SIM_TRIAL_PENETRATION_FRACTION * pair.clearance_mm / 2.0)

    # -- geometry ---------------------------------------------------------------------------
    def actual_wpr(self, pose: ir.Pose) -> tuple[float, float, float]:
        rc = rot_wpr(pose.w_deg, pose.p_deg, pose.r_deg)
        if self.kept_twist_deg:
            rc = rc @ rot_z(math.radians(self.kept_twist_deg))
        return wpr_of(rc @ self.r_err)

    def actual_pos(self, pose: ir.Pose) -> np.ndarray:
        return np.array(pose.position_mm) + self.offset

    # -- stepping ---------------------------------------------------------------------------
    def step(self) -> None:
        self.wrist.apply()
        self.p.stepSimulation(physicsClientId=self.scene.cid)
        self.n_steps += 1
        self.t += self.settings.time_step_s
        self.sampled = self.sample() if self.n_steps % self.settings.record_every == 0 else None
        if self.t > self.max_time_s:
            raise _Stop("timeout", f"still moving after {self.max_time_s:.1f} s")

    def sample(self):
        st = self.wrist.state()
        self.max_force = max(self.max_force, st.force_mag_n)
        self.max_pen = max(self.max_pen, st.penetration_mm)
        if st.penetration_mm > self.pen_tol_mm:
            raise _Stop("invalid", f"penetration {st.penetration_mm * 1000:.1f} um")
        if self.series is not None:
            s = self.series
            s.t_s.append(self.t)
            s.op_mm.append(st.op_mm)
            s.wpr_deg.append(st.wpr_deg)
            s.force_n.append(st.force_n)
            s.force_mag_n.append(st.force_mag_n)
            s.push_speed_mm_s.append(-st.vz_mm_s)
            s.penetration_mm.append(st.penetration_mm)
        return st

    def state_now(self):
        """The wrist's state after the last time step: the sample step() took then, if it took
        one (the same reading: nothing moves between), else a fresh one."""
        return self.sampled if self.sampled is not None else self.wrist.state()

    def clearance_to_part(self, limit_mm: float = 100.0) -> float:
        pts = self.p.getClosestPoints(self.scene.wrist, self.scene.hole, limit_mm,
                                      linkIndexA=self.scene.peg_link, physicsClientId=self.scene.cid)
        return min([c[8] for c in pts], default=limit_mm)

    def teleport(self, pose: ir.Pose) -> None:
        """Free-space move: put the peg at the (erroneous) pose, at rest."""
        self._last_commanded = pose
        self.wrist.reset(self.actual_pos(pose), self.actual_wpr(pose))
        self.wrist.set_float(*self.wrist.floating)

    def fast_forward_down(self, speed_mm_s: float, z_limit_grip: float) -> None:
        """Move down through free space by less than the distance to the part."""
        gap = self.clearance_to_part()
        q = self.wrist.joint_positions()
        drop = min(gap - FREE_GAP_MM, q[2] - z_limit_grip)
        if drop <= 0.0:
            return
        self.p.resetJointState(self.scene.wrist, 2, q[2] - drop, -speed_mm_s, physicsClientId=self.scene.cid)
        for j in (0, 1):
            self.p.resetJointState(self.scene.wrist, j, q[j], 0.0, physicsClientId=self.scene.cid)
        self.wrist.z_ref = q[2] - drop
        self.t += drop / max(speed_mm_s, 1e-9)

    def stalled(self, st, force_cap_n: float) -> bool:
        """No progress along -Z for stall_time_s while pushing at (nearly) the force cap."""
        z = st.op_mm[2]
        if self.stall_ref is None or z < self.stall_ref[1] - self.settings.stall_progress_mm \
                or self.wrist.push_n < 0.95 * force_cap_n:
            self.stall_ref = (self.t, z)
            return False
        return self.t - self.stall_ref[0] >= self.settings.stall_time_s

    # -- steps ------------------------------------------------------------------------------
    def run(self) -> TrialResult:
        try:
            try:
                self._run_steps()
                raise _Stop("timeout", "program ended without a depth check")
            except _Stop as stop:
                return self._result(stop.verdict, stop.message)
        finally:
            self.scene.close()

    def _run_steps(self) -> None:
        steps = self.strategy.steps
        placed = False
        for i, step in enumerate(steps):
            self.current_step = step
            if isinstance(step, (ir.Approach, ir.Tilt, ir.SlowDown)):
                self.teleport(step.target)
                placed = True
            elif isinstance(step, ir.SoftFloatOn):
                self.wrist.set_float("x" in step.floating_axes, "y" in step.floating_axes)
            elif isinstance(step, ir.SoftFloatOff):
                self.wrist.set_float(False, False)
                self._twist_float(False)
            elif isinstance(step, ir.Push):
                if not placed:
                    self.teleport(step.start)
                    placed = True
                self._push(step)
            elif isinstance(step, ir.RotateBack):
                self._rotate(step.poses, step.speed_deg_s, step.force_cap_n)
            elif isinstance(step, ir.YawAlign):
                self._rotate(step.poses, step.speed_deg_s, step.force_cap_n)
            elif isinstance(step, ir.YawProbe):
                self._yaw_probe(step)
                placed = True
            elif isinstance(step, ir.DepthCheck):
                self._depth_check(step, steps[:i])
                return
            elif isinstance(step, ir.Retract):
                return
            else:  # pragma: no cover - the IR's step set is closed
                raise ProgramError(f"step {i}: the simulator cannot run {type(step).__name__}")

    def _enter_contact_phase(self):
        if self.t_contact_phase is None:
            self.t_contact_phase = self.t

    def _push(self, step: ir.Push) -> None:
        if abs(step.direction[2] + 1.0) > 1e-6:
            raise ProgramError("the simulator runs pushes along -Z_h only")
        self._enter_contact_phase()
        speed, cap = step.speed_mm_s, step.force_cap_n
        self.wrist.set_orientation(self.actual_wpr(step.start))
        self.wrist.push_velocity(speed, cap)
        z_target_op = self.actual_pos(step.target)[2]
        self._last_commanded = step.target
        grip_h = self.scene.grip_height_mm
        axis_z = axis_of(*self.wrist.target_wpr)[2]
        z_limit_grip = z_target_op + grip_h * axis_z
        self.fast_forward_down(speed, z_limit_grip)
        self.stall_ref = None
        touched = False
        while True:
            self.step()
            if self.n_steps % 5:
                continue
            st = self.state_now()
            touched = touched or st.force_mag_n > CONTACT_FORCE_N
            if self.wrist.z_ref <= z_limit_grip:      # commanded travel done
                if step.stop_condition == "contact" and not touched:
                    raise _Stop("jammed" if st.lowest_z_mm < 0 else "slipped_off",
                                "push reached its travel limit without contact")
                return
            if self.stalled(st, cap):
                return                                # held at the cap: the stable contact

    def _rotate(self, poses, speed_deg_s: float, force_cap_n: float) -> None:
        """Move through ``poses`` with the push held, as the program's linear moves do: each
        move turns the orientation at ``speed_deg_s`` but takes at least as long as its
        translation at the push speed (a rotate-back step that puts the stable point 3 mm
        deeper lasts 1.5 s at 2 mm/s, so the peg sinks to it before the next step)."""
        self._enter_contact_phase()
        v = self._push_speed()
        if self.wrist.z_mode != "velocity":
            self.wrist.push_velocity(v, force_cap_n)
        self.wrist.force_cap_n = force_cap_n
        dt = self.settings.time_step_s
        prev = self._last_commanded
        for pose in poses:
            a = self.wrist.target_wpr
            b = self.actual_wpr(pose)
            span = max(abs(bi - ai) for ai, bi in zip(a, b))
            travel = 0.0 if prev is None else math.dist(prev.position_mm, pose.position_mm)
            duration = max(span / max(speed_deg_s, 1e-9), travel / max(v, 1e-9))
            n = max(1, int(math.ceil(duration / dt)))
            for k in range(1, n + 1):
                self._turn_about_tcp(tuple(ai + (bi - ai) * k / n for ai, bi in zip(a, b)))
                self.step()
            prev = pose
        self._last_commanded = prev
        self.stall_ref = None

    def _yaw_probe(self, step: ir.YawProbe) -> None:
        """Each probe: to ``above`` (free space), soft float with the twist free, push, hold
        ``dwell_s``, read the turn the robot made about the tool's Z (the twist the contact gave,
        relative to the command), float off, back to ``above``; then keep the probes' mean turn,
        or the one of the larger magnitude (``reading`` "largest"), as a tool offset about Z
        (R_cmd @ Rz(kept) @ R_err for every later command)."""
        if self.wrist.floating != (False, False) or self.wrist.twist_free:
            raise ProgramError("the simulator runs a yaw probe only with soft float off before it")
        turns = []
        n_probe = self.settings.probe_solver_iterations
        if n_probe is not None:
            self.p.setPhysicsEngineParameter(numSolverIterations=n_probe, physicsClientId=self.scene.cid)
        try:
            for above, target, expected, bias in zip(step.above, step.targets, step.expected, step.bias_deg):
                self.teleport(above)
                self.wrist.set_float(True, True)
                self.wrist.set_twist_free(True)
                travel = above.z_mm - target.z_mm
                self._push(ir.Push(above, target, (0.0, 0.0, -1.0), step.force_cap_n, step.speed_mm_s, travel,
                                   "travel", expected, 0.0, stage=step.stage))
                self._dwell(step.dwell_s)
                turns.append(bias + self.wrist.twist_lag_deg())   # the robot's own reading after FOLLOW UP
                self.wrist.set_twist_free(False)
                self.wrist.set_float(False, False)
                self.wrist.hold_z()
                self.teleport(above)
        finally:
            if n_probe is not None:
                self.p.setPhysicsEngineParameter(numSolverIterations=self.settings.solver_iterations,
                                                 physicsClientId=self.scene.cid)
        self.kept_twist_deg += max(turns, key=abs) if step.reading == "largest" else sum(turns) / len(turns)
        self.probe_turns_deg = tuple(turns)

    def _dwell(self, seconds: float) -> None:
        """Hold the last commanded pose, push held, for ``seconds`` of simulated time."""
        for _ in range(int(round(max(0.0, seconds) / self.settings.time_step_s))):
            self.step()
        self.stall_ref = None

    def _twist_float(self, free: bool) -> None:
        """Soft float about the peg's own axis on or off. Off after on: the robot keeps the turn
        the contact gave the peg (FOLLOW UP): every later commanded orientation is turned by it
        about the tool's Z, R_cmd @ Rz(kept) @ R_err."""
        if self.wrist.twist_free and not free:
            self.kept_twist_deg += self.wrist.twist_lag_deg()
        self.wrist.set_twist_free(free)

    def _turn_about_tcp(self, wpr) -> None:
        """Command a new orientation about O_p, the program's TCP: the robot carries the grip
        point along (the floating carriage and the z servo's reference move by the grip point's
        displacement), so the turn itself does not swing O_p sideways by grip height x angle.

        The floating carriage is moved (its position set), not carried by a velocity: a velocity
        carry is stopped by friction where the input shaft's 29.5 mm shoulder rests on the top
        face, the float (no stiffness) never makes it up, and input-shaft ARIE trials 0-3 then
        jammed 1.7 mm off the axis. The move leaves out what would push the peg into a contact
        (:meth:`_carry_along_contacts`)."""
        h = self.scene.grip_height_mm
        wrist = self.wrist
        memo = self._target_axis
        # the previous turn's new axis is this one's old (the same tuple object: set below)
        old_axis = memo[1] if memo is not None and memo[0] is wrist.target_wpr else axis_of(*wrist.target_wpr)
        new_axis = axis_of(*wpr)
        d = [h * (n - o) for n, o in zip(new_axis, old_axis)]
        wrist.set_orientation(wpr)
        self._target_axis = (wrist.target_wpr, new_axis)
        fx, fy = wrist.floating
        dx = d[0] if fx else 0.0
        dy = d[1] if fy else 0.0
        if dx or dy:
            dx, dy = self._carry_along_contacts(dx, dy)
        if fx or fy:
            p, body, cid = self.p, self.scene.wrist, self.scene.cid
            qs = p.getJointStates(body, (0, 1), physicsClientId=cid)   # x, y: resetting one leaves the other
            if fx:
                p.resetJointState(body, 0, qs[0][0] + dx, qs[0][1], physicsClientId=cid)
            if fy:
                p.resetJointState(body, 1, qs[1][0] + dy, qs[1][1], physicsClientId=cid)
        if not fx:
            wrist.target_grip[0] += d[0]
        if not fy:
            wrist.target_grip[1] += d[1]
        if wrist.z_mode == "velocity":
            wrist.z_ref += d[2]
        else:
            wrist.target_grip[2] += d[2]

    def _carry_along_contacts(self, dx: float, dy: float) -> tuple[float, float]:
        """The carried displacement (mm, hole frame x and y) without its components into the
        contacts the peg is in: for each contact normal (its xy part) that the move would push
        the peg into, that component is removed, repeated until no contact is pushed into
        (cyclic projections onto the half-planes: 0 satisfies all, so they converge, but in a
        wedge they zigzag toward it slowly and the bound of CARRY_PROJECTION_PASSES passes is
        usually what ends them -- 1821 of 4355 turn steps of crankshaft trial 2 -- leaving a
        push-in that is a small part of the step's displacement).
        Moving the carriage rigidly into a wall is what the solver then pushed out again with a
        velocity: 4-5 um transients at 1 ms, and at 2 ms a period-2 chatter between the walls
        (17-27 um against the 25 um invalid limit). Along the surfaces the carriage is still
        moved rigidly, through friction and the grip's compliance, as before: a velocity carry
        instead let the input shaft's shoulder pin the peg on the top face (trials 0-3 jammed)."""
        normals = []                       # (nx, ny, nx^2 + ny^2) of the contact normals
        for c in self.p.getContactPoints(self.scene.wrist, self.scene.hole, physicsClientId=self.scene.cid):
            nx, ny = c[7][0], c[7][1]          # on the hole, pointing toward the peg
            nn = nx * nx + ny * ny
            if nn > 1e-12:
                normals.append((nx, ny, nn))
        for _ in range(CARRY_PROJECTION_PASSES):
            pushed = False
            for nx, ny, nn in normals:
                into = dx * nx + dy * ny
                if into < -1e-12:
                    dx -= into * nx / nn
                    dy -= into * ny / nn
                    pushed = True
            if not pushed:
                break
        return dx, dy

    def _push_speed(self) -> float:
        pushes = self.strategy.steps_of(ir.Push)
        return pushes[-1].speed_mm_s if pushes else self.strategy.cell.push_speed_mm_s

    def _depth_check(self, step: ir.DepthCheck, before) -> None:
        """Keep pushing (held) until O_p reaches the checked depth, or the peg is stuck."""
        self._enter_contact_phase()
        cap = self.wrist.force_cap_n or self.strategy.cell.force_cap_n
        if self.wrist.z_mode != "velocity":
            self.wrist.push_velocity(self._push_speed(), cap)
        z_goal = step.expected.z_mm
        tol_mm = min(step.tolerance_mm, self.settings.depth_tol_mm) if step.tolerance_mm > 0 \
            else self.settings.depth_tol_mm
        upright = max(self.settings.upright_tol_deg, _tilt_room_deg(self.strategy.pair, z_goal,
                                                                          tol.SIM_PENETRATION_TOL_MM))
        self.stall_ref = None
        while True:
            self.step()
            if self.n_steps % 5:
                continue
            st = self.state_now()
            if st.op_mm[2] <= z_goal + tol_mm:
                if st.tilt_deg <= upright:
                    raise _Stop("inserted")
            if self.stalled(st, cap):
                if st.op_mm[2] <= z_goal + tol_mm:
                    raise _Stop("jammed", f"at depth but tilted {st.tilt_deg:.2f} deg")
                if st.op_mm[2] > -tol.SIM_ENTERED_DEPTH_MM or _off_mouth(st, self.mouth_r):
                    raise _Stop("slipped_off", "resting on the top face / rim")
                raise _Stop("jammed", f"stuck at O_p z = {st.op_mm[2]:.3f} mm")

    def _result(self, verdict: str, message: str) -> TrialResult:
        st = self.sample() if verdict != "invalid" else self.wrist.state()
        tti = None
        if verdict == "inserted" and self.t_contact_phase is not None:
            tti = self.t - self.t_contact_phase
        cur = self.current_step
        where = "" if cur is None else f"{cur.kind} (stage {cur.stage})"
        return TrialResult(verdict, self.t, tti, self.max_force, max(self.max_pen, st.penetration_mm),
                           st.op_mm, st.tilt_deg, self.error, message, self.series, where)


def nominal_duration_s(strategy: ir.Strategy) -> float:
    """The contact phase's duration at the commanded speeds (s): pushes, rotate-back and yaw
    moves (each the longer of its turn and its translation at the push speed, as the executor
    runs them) and the final push from the last commanded pose to the depth check."""
    t, z, speed = 0.0, None, strategy.cell.push_speed_mm_s
    prev = None
    for st in strategy.steps:
        if isinstance(st, ir.Push):
            t += st.travel_mm / max(st.speed_mm_s, 1e-9)
            z, speed, prev = st.target.z_mm, st.speed_mm_s, st.target
        elif isinstance(st, (ir.RotateBack, ir.YawAlign)):
            for p in st.poses:
                if prev is not None:
                    turn = max(abs(p.w_deg - prev.w_deg), abs(p.p_deg - prev.p_deg),
                               abs(p.r_deg - prev.r_deg)) / max(st.speed_deg_s, 1e-9)
                    t += max(turn, math.dist(prev.position_mm, p.position_mm) / max(speed, 1e-9))
                prev = p
            if isinstance(st, ir.RotateBack) and st.poses:
                z = st.poses[-1].z_mm
        elif isinstance(st, ir.YawProbe):
            for a, tg in zip(st.above, st.targets):
                t += (a.z_mm - tg.z_mm) / max(st.speed_mm_s, 1e-9) + st.dwell_s   # the lift is free space
            prev = st.above[-1] if st.above else prev
        elif isinstance(st, ir.DepthCheck) and z is not None:
            t += max(0.0, z - st.expected.z_mm) / max(speed, 1e-9)
    return t


def _width(section) -> float:
    if section.kind == "round":
        return float(section.diameter_mm)
    return 2.0 * float(section.inradius_mm or section.circumradius_mm or 0.0)


def _half_planes(section) -> list[tuple[float, float, float]] | None:
    """(nx, ny, d): the convex polygon section as {x : n . x <= d}, unit outward normals."""
    pts = [tuple(map(float, v)) for v in section.outline]
    if section.kind != "convex_polygon" or len(pts) < 3:
        return None
    out = []
    for (ax, ay), (bx, by) in zip(pts, pts[1:] + pts[:1]):
        ex, ey = bx - ax, by - ay
        n = math.hypot(ex, ey)
        if n < 1e-12:
            continue
        nx, ny = ey / n, -ex / n                     # outward for a CCW ring
        out.append((nx, ny, nx * ax + ny * ay))
    return out


def translation_room_mm(peg_section, bore_section) -> float:
    """The diameter (mm) of the set of offsets t of the peg's section that keep it inside the
    bore's section (the Minkowski difference bore - peg): the most the peg's axis can move
    sideways between the bottom and the top of the engaged length, which is the room a tilted
    prism has in its bore. Round in round: 2 (R - r), the diametral clearance. Convex polygons:
    {t : n_i . t <= d_i - h_peg(n_i)} over the bore's sides -- a square of side c for a square
    peg in a square bore (c the width difference: the room is its diagonal, sqrt(2) c), an
    equilateral triangle of side 2 sqrt(3) (r_bore - r_peg) for triangles. A polygon peg in a
    round bore: the offsets t with |v_i + t - c| <= R for every vertex v_i, an intersection of
    discs (:func:`_disc_intersection_diameter`); for a square of circumradius r it is widest
    along an edge normal, 2 (sqrt(R^2 - r^2 / 2) - r / sqrt 2), more than the 2 (R - r) along the
    diagonal. Other kinds: the width difference, as before."""
    hp = _half_planes(bore_section)
    if bore_section.kind == "round":
        if peg_section.kind == "round":
            return float(bore_section.diameter_mm) - float(peg_section.diameter_mm)
        if peg_section.outline:
            c = np.asarray(bore_section.center_mm[:2], dtype=float)
            centres = c[None, :] - np.asarray(peg_section.outline, dtype=float)[:, :2]
            return _disc_intersection_diameter(centres, float(bore_section.radius_mm))
        return 2.0 * (float(bore_section.radius_mm) - float(peg_section.radius_mm))
    if hp is None or not (peg_section.kind == "round" or _half_planes(peg_section) is not None):
        return _width(bore_section) - _width(peg_section)
    peg_pts = [tuple(map(float, v)) for v in peg_section.outline]
    cons = []
    for nx, ny, d in hp:
        h = (float(peg_section.radius_mm) if peg_section.kind == "round"
             else max(nx * px + ny * py for px, py in peg_pts))
        cons.append((nx, ny, d - h))
    verts = []
    for i in range(len(cons)):
        for j in range(i + 1, len(cons)):
            a1, b1, c1 = cons[i]
            a2, b2, c2 = cons[j]
            det = a1 * b2 - a2 * b1
            if abs(det) < 1e-12:
                continue
            x, y = (c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det
            if all(a * x + b * y <= c + 1e-9 for a, b, c in cons):
                verts.append((x, y))
    if not verts:
        return 0.0
    return max(math.dist(p, q) for p in verts for q in verts)


def _disc_intersection_diameter(centres: np.ndarray, radius: float, per_arc: int = 64) -> float:
    """The diameter (mm) of the intersection of the discs of ``radius`` about ``centres`` (n, 2);
    0 when it is empty. Its boundary is arcs of the circles between the points where two
    circles cross inside every disc (the vertices); the vertices are exact and each arc is
    sampled at ``per_arc`` points, so an extreme inside an arc (where the distance is
    stationary) is found to the square of the spacing over the radius (< 1e-6 mm for bores of a
    few mm and gaps under a millimetre)."""
    a = np.asarray(centres, dtype=float)
    r = float(radius)
    eps = 1e-9 * max(1.0, r)

    def inside(p):
        return np.all(np.linalg.norm(p[:, None, :] - a[None, :, :], axis=2) <= r + eps, axis=1)

    verts, on = [], []
    for i in range(len(a)):
        for j in range(i + 1, len(a)):
            d = a[j] - a[i]
            dd = float(np.hypot(*d))
            if dd < 1e-12 or dd > 2.0 * r:
                continue
            h = math.sqrt(max(r * r - 0.25 * dd * dd, 0.0))
            m, perp = a[i] + 0.5 * d, np.array([-d[1], d[0]]) / dd
            for p in (m + h * perp, m - h * perp):
                if inside(p[None, :])[0]:
                    verts.append(p)
                    on.append((i, j))
    if not verts:
        # no two circles cross inside every disc: with equal radii the intersection is then one
        # whole disc (a single centre, or all at one point) or empty
        return 2.0 * r if float(np.ptp(a, axis=0).max(initial=0.0)) < 1e-12 else 0.0
    pts = [np.asarray(verts)]
    for i in range(len(a)):
        angs = sorted({math.atan2(v[1] - a[i][1], v[0] - a[i][0]) for v, (p, q) in zip(verts, on)
                       if i in (p, q)})
        if len(angs) < 2:
            continue
        for lo, hi in zip(angs, angs[1:] + [angs[0] + 2.0 * math.pi]):
            mid = 0.5 * (lo + hi)
            if not inside((a[i] + r * np.array([math.cos(mid), math.sin(mid)]))[None, :])[0]:
                continue
            t = np.linspace(lo, hi, per_arc + 2)[1:-1]
            pts.append(a[i] + r * np.stack([np.cos(t), np.sin(t)], axis=1))
    q = np.concatenate(pts)
    best = 0.0
    for k in range(0, len(q), 512):          # in blocks: a 64-gon gives ~4000 points
        diff = q[k:k + 512, None, :] - q[None, :, :]
        best = max(best, float(np.max(np.einsum("ijk,ijk->ij", diff, diff))))
    return math.sqrt(best)


def _largest_width(section) -> float:
    """The largest distance between two points of the section (mm): its diameter if round."""
    if section.kind != "round" and section.outline:
        v = np.asarray(section.outline, dtype=float)[:, :2]
        d = v[:, None, :] - v[None, :, :]
        return float(np.sqrt(np.max(np.einsum("ijk,ijk->ij", d, d))))
    return float(section.diameter_mm) if section.diameter_mm is not None else 2.0 * float(section.radius_mm)


def _tilt_room_deg(pair, z_op_mm: float, slack_mm: float = 0.0) -> float:
    """The tilt the bore leaves an inserted peg whose end is at ``z_op_mm`` (deg): for every peg
    layer inside the bore, atan((translation room + 2 slack) / engaged length) -- the room from
    :func:`translation_room_mm`, ``slack_mm`` the depth a contact may sink on either side; the
    smallest wins; the engaged length is shortened by the lift of the end face's far corner (see
    below). A stepped shaft with 0.5 mm clearance over 10 mm may lean 2.9 deg and still be
    inserted; a 10.00 square in a 10.10 bore over 15 mm leans 0.545 deg along its diagonal."""
    room = math.inf
    for layer in pair.peg.layers:
        lo, hi = z_op_mm + min(layer.z_start_mm, layer.z_end_mm), z_op_mm + max(layer.z_start_mm, layer.z_end_mm)
        top, bottom = min(hi, 0.0), max(lo, -pair.hole.depth_mm)
        engaged = top - bottom
        if engaged <= 0.5:
            continue
        zc = 0.5 * (top + bottom)
        bore = pair.hole.section
        for hl in pair.hole.layers:
            if min(hl.z_start_mm, hl.z_end_mm) <= zc <= max(hl.z_start_mm, hl.z_end_mm):
                bore = hl.section
        gap = translation_room_mm(layer.section, bore)
        if gap > 0:
            # a peg leaning by phi rests on the bottom with the corner of its end face on the
            # side it leans to; the wall holds it at the opposite corner, raised w sin(phi) above
            # it (w the section's width, bounded by its largest): the length that guides it is
            # shorter by that much (0.08 mm of 12 for a 6.00 square leaning 0.52 deg)
            phi = math.atan2(gap + 2.0 * slack_mm, engaged)
            width = _largest_width(layer.section)
            phi = math.atan2(gap + 2.0 * slack_mm, max(engaged - width * math.sin(phi), 0.5 * engaged))
            room = min(room, phi)
    return 0.0 if room is math.inf else math.degrees(room)


def _mouth_radius(hole) -> float:
    s = hole.section
    r = s.radius_mm if s.kind == "round" else (s.circumradius_mm or 0.0)
    return r + hole.chamfer_mm


def _off_mouth(st, mouth_r: float) -> bool:
    return math.hypot(st.op_mm[0], st.op_mm[1]) > mouth_r


_PIECES: dict[str, list] = {}


def _cached_hole_pieces(hole, clearance_mm, segments) -> list[np.ndarray]:
    """hole_pieces, computed once per process for a hole (a Monte Carlo worker runs many trials
    of one hole; the decomposition took 0.5 s of each)."""
    import json

    key = json.dumps([hole.to_dict(), clearance_mm, segments], sort_keys=True, default=str)
    if key not in _PIECES:
        if len(_PIECES) >= 4:
            _PIECES.clear()
        _PIECES[key] = hole_pieces(hole, clearance_mm, segments)
    return _PIECES[key]


def run_trial(strategy: ir.Strategy, settings: SimSettings | None = None,
              error: InitialError = InitialError(), *, record: bool = False) -> TrialResult:
    """Simulate one trial of ``strategy`` with the robot error ``error``."""
    return Executor(strategy, settings or SimSettings(), error, record=record).run()
