"""The simulated grip is one isotropic torsional spring about the held orientation.

The gantry carries the peg on three revolute joints (rz, ry, rx: R = Rz Ry Rx). A spring on each
joint angle has the stiffness matrix kp (J J^T)^-1 in the hole frame (J: the joints' angular
velocity columns), which is isotropic only where J is orthonormal (a tilt about X_h alone).
Elsewhere it coupled a swing of the peg into its turn about its own axis: with that turn free
(the yaw probe) the library cross, tilted about h151.213, turned +0.055 deg for a +1 deg yaw
error and +1.007 deg for -1 deg (an exact mirror image in the geometry). Now :func:`grip_torque`
applies kp e - kd omega in the hole frame and maps it to the joints by J^T: the probe reads
-1.005 / +0.994 deg.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from arie_cli.sim.wrist import gantry_jacobian, grip_torque, rot_wpr, rotation_vector

ANGLES = [(0.0, 0.0, 0.0), (0.3, -0.4, 0.7), (-1.2, 0.25, -0.33), (2.5, 0.9, 0.1)]   # (rz, ry, rx) rad


def _rot(rz, ry, rx):
    return rot_wpr(math.degrees(rx), math.degrees(ry), math.degrees(rz))


def _axis_angle(u, a):
    u = np.asarray(u, dtype=float) / np.linalg.norm(u)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * k @ k


@pytest.mark.parametrize("angles", ANGLES)
def test_the_jacobian_is_the_angular_velocity_of_each_joint(angles):
    """Against finite differences of the rotation (to 1e-6 rad/rad)."""
    rz, ry, rx = angles
    jac = gantry_jacobian(rz, ry)
    r0 = _rot(rz, ry, rx)
    h = 1e-7
    for k in range(3):
        d = np.zeros(3)
        d[k] = h
        r1 = _rot(rz + d[0], ry + d[1], rx + d[2])
        assert rotation_vector(r1 @ r0.T) / h == pytest.approx(jac[:, k], abs=1e-6)


def test_rotation_vector_is_axis_times_angle():
    for u, a in (((1, 2, 3), 0.4), ((0, 0, 1), 2.9), ((1, -1, 0), 1e-9), ((0.2, 0.1, -1), 1.5)):
        v = rotation_vector(_axis_angle(u, a))
        assert v == pytest.approx(np.asarray(u, float) / np.linalg.norm(u) * a, rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("angles", ANGLES)
def test_a_small_turn_gives_the_same_torque_about_the_same_axis_at_every_pose(angles):
    """The torque in the hole frame (J^-T times the joints' torques) for the held orientation a
    small turn delta about any axis u away: kp delta u, whatever the pose (to 1e-6 relative),
    at rest (no damping torque); a pure swing gives no torque about the peg's own axis."""
    kp, kd, delta = 3.0e7, 1.0, 1e-4
    actual = _rot(*angles)
    jac = gantry_jacobian(angles[0], angles[1])
    for u in ((1, 0, 0), (0, 1, 0), (0, 0, 1), (0.3, -0.8, 0.5)):
        u = np.asarray(u, float) / np.linalg.norm(u)
        held = _axis_angle(u, delta) @ actual
        tau_joints = grip_torque(held, angles, (0.0, 0.0, 0.0), kp, kd, cap=1e30)
        tau = np.linalg.solve(jac.T, tau_joints)
        assert tau == pytest.approx(kp * delta * u, rel=1e-6, abs=1e-9 * kp * delta)
    swing_axis = np.cross(actual[:, 2], (0.3, 0.7, -0.2))
    held = _axis_angle(swing_axis, delta) @ actual
    tau = np.linalg.solve(jac.T, grip_torque(held, angles, (0.0, 0.0, 0.0), kp, kd, cap=1e30))
    assert abs(float(tau @ actual[:, 2])) < 1e-6 * kp * delta


def test_the_damping_opposes_the_angular_velocity_and_the_cap_bounds_the_torque():
    angles = (0.3, -0.4, 0.7)
    jac = gantry_jacobian(angles[0], angles[1])
    rates = np.array([0.2, -0.1, 0.3])
    actual = _rot(*angles)
    tau = np.linalg.solve(jac.T, grip_torque(actual, angles, rates, 0.0, 5.0, cap=1e30))
    assert tau == pytest.approx(-5.0 * (jac @ rates), rel=1e-9)
    held = _axis_angle((0, 1, 0), 0.2) @ actual
    tau = np.linalg.solve(jac.T, grip_torque(held, angles, (0.0, 0.0, 0.0), 1e6, 0.0, cap=10.0))
    assert float(np.linalg.norm(tau)) == pytest.approx(10.0, rel=1e-9)
