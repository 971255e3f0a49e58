"""The simulator against closed forms (simulation.md: believe no success ratio before these).

Whitney's rigid wedge: a peg held rigidly at tilt theta, floating in x/y and pushed down,
stops when its lowest point is at depth l = (D - d cos theta) / tan theta below the mouth
(D hole, d peg diameter). The scene's bore is the shared exact decomposition
(``hole_convex_pieces``) at 360 segments so that its polygon error (0.2 um) stays far below
what the 0.5 deg case resolves (1 um of D moves l by 0.11 mm). The checks run at 200 solver
iterations, the setting simulation.md validates for final figures; the 1 deg case also runs
at the trial settings (the scene's own 92-segment bore, 50 iterations: 2.874 mm measured).
"""

from __future__ import annotations

import math

import pytest

from arie_cli.cspace.testing import round_pair, whitney_wedge_depth_mm
from arie_cli.sim.scene import Scene, hole_pieces, peg_geometry
from arie_cli.sim.settings import SimSettings
from arie_cli.sim.wrist import Wrist

D_PEG, D_HOLE = 9.75, 9.80


def _scene(pair, settings, segments=None):
    return Scene(hole_pieces(pair.hole, pair.clearance_mm, segments), peg_geometry(pair.peg, settings),
                 settings)


def _steps(scene, seconds: float) -> int:
    """Time steps in ``seconds`` of simulated time (the checks are in time, whatever the step)."""
    return round(seconds / scene.settings.time_step_s)


def _push(scene, wrist, seconds, speed=2.0, cap=5.0):
    wrist.set_float(True, True)
    wrist.push_velocity(speed, cap)
    worst = 0.0
    every = _steps(scene, 0.02)                   # penetration sampled every 20 ms
    for k in range(_steps(scene, seconds)):
        wrist.apply()
        scene.p.stepSimulation(physicsClientId=scene.cid)
        worst = max(worst, wrist.state().penetration_mm) if k % every == 0 else worst
    return wrist.state(), worst


@pytest.mark.parametrize("theta_deg,segments,iterations", [
    (1.0, 360, 200), (0.5, 360, 200),
    # the settings trials run at: the scene's own bore resolution, 50 iterations
    (1.0, None, 50)])
def test_rigid_tilt_stops_at_whitney_depth(theta_deg, segments, iterations):
    pair = round_pair(D_PEG, D_HOLE, depth=20.0)
    s = SimSettings(friction=0.3, solver_iterations=iterations).rigid()
    th = math.radians(theta_deg)
    depth = whitney_wedge_depth_mm(D_PEG, D_HOLE, theta_deg)
    with _scene(pair, s, segments=segments) as sc:
        w = Wrist(sc)
        # start free (lowest point at half the wedge depth), tilted about X_h, on the bore axis
        w.reset((0.0, 0.0, -0.5 * depth + D_PEG / 2 * math.sin(th)), (theta_deg, 0.0, 0.0))
        st, worst = _push(sc, w, 1.0, speed=5.0, cap=2.0)
    assert st.tilt_deg == pytest.approx(theta_deg, abs=1e-3)          # held rigidly
    assert -st.lowest_z_mm == pytest.approx(depth, abs=0.1)
    assert max(worst, st.penetration_mm) < 0.002
    assert st.force_mag_n > 0.5 and w.push_n == pytest.approx(2.0)   # pushing at the cap


def test_aligned_peg_inserts():
    pair = round_pair(D_PEG, D_HOLE, depth=20.0)
    s = SimSettings(friction=0.3).rigid()
    with _scene(pair, s) as sc:
        w = Wrist(sc)
        w.reset((0.0, 0.0, 0.2), (0.0, 0.0, 0.0))
        st, worst = _push(sc, w, 1.2, speed=10.0)
    assert st.op_mm[2] < -10.0                        # 10 mm/s for ~1.2 s: well inside
    assert st.tilt_deg < 1e-3
    assert worst < 0.002


def test_offset_peg_without_chamfer_stays_on_the_top_face():
    pair = round_pair(D_PEG, D_HOLE, depth=20.0)
    s = SimSettings(friction=0.3).rigid()
    with _scene(pair, s) as sc:
        w = Wrist(sc)
        w.reset((0.0, 0.3, 0.1), (0.0, 0.0, 0.0))
        st, worst = _push(sc, w, 0.8)
    assert st.op_mm[2] == pytest.approx(0.0, abs=0.002)   # resting on the top face
    assert st.op_mm[1] == pytest.approx(0.3, abs=0.01)    # nothing pushed it sideways
    assert st.force_mag_n == pytest.approx(5.0, rel=0.05)  # the whole cap on the face
    assert worst < 0.002


def test_offset_peg_with_chamfer_inserts():
    pair = round_pair(D_PEG, D_HOLE, depth=20.0, chamfer=(0.5, 0.5))
    s = SimSettings(friction=0.1).rigid()
    with _scene(pair, s) as sc:
        w = Wrist(sc)
        w.reset((0.0, 0.3, 0.1), (0.0, 0.0, 0.0))
        st, worst = _push(sc, w, 1.5, speed=5.0)
    assert st.op_mm[2] < -3.0
    assert abs(st.op_mm[1]) < 0.03                          # centred by the chamfer
    assert worst < 0.002


def test_push_force_is_the_cap_and_friction_is_mu():
    """The contact sees exactly the capped push; sliding starts at mu x normal force."""
    pair = round_pair(D_PEG, D_HOLE, depth=20.0)
    s = SimSettings(friction=0.1).rigid()
    with _scene(pair, s) as sc:
        w = Wrist(sc)
        w.reset((0.0, 12.0, 0.01), (0.0, 0.0, 0.0))
        st, _ = _push(sc, w, 0.7, cap=5.0)
        assert st.force_n[2] == pytest.approx(5.0, rel=0.01)
        p = sc.p
        x0 = st.op_mm[0]
        for lateral_n, moves in ((0.3, False), (0.8, True)):
            for _ in range(_steps(sc, 0.1)):
                w.apply()
                p.setJointMotorControl2(sc.wrist, 0, p.TORQUE_CONTROL, force=lateral_n * 1000.0,
                                        physicsClientId=sc.cid)
                p.stepSimulation(physicsClientId=sc.cid)
            st = w.state()
            x1 = st.op_mm[0]
            assert (x1 - x0 > 0.05) is moves, (lateral_n, x1 - x0)
            # friction on the peg opposes the push: the stuck peg feels -0.3 N, the sliding one
            # mu x 5 N = -0.5 N
            assert st.force_n[0] == pytest.approx(-0.5 if moves else -lateral_n, abs=0.03)
            x0 = x1


@pytest.mark.parametrize("mu,tilt,slides", [(0.1, 19.2, True), (0.2, 33.5, False)])
def test_valley_slide_agrees_with_the_analysis(mu, tilt, slides):
    """A peg set on the floor of the valley that leads to the three-point contact, 0.3 mm (mu
    0.1) or 0.6 mm (mu 0.2) up from the stable point, pushed straight down: the analysis'
    basin (which counts the squeeze of the valley's two contacts) and the simulator agree on
    whether it reaches the stable point."""
    import numpy as np

    from arie_cli.cspace import Orientation, Scene as CScene
    from arie_cli.cspace.region import test_region

    pair = round_pair(D_PEG, D_HOLE, depth=20.0, peg_length=40.0)
    cs = CScene.from_pair(pair, Orientation("x", tilt))
    res = test_region(cs, friction=mu)
    sx, sy, sz = res.stable_point_mm
    y0 = sy + (0.3 if slides else 0.6)
    g = res.grid
    i = int(round((y0 - g.ys[0]) / (g.ys[1] - g.ys[0])))
    j = int(round((0.0 - g.xs[0]) / (g.xs[1] - g.xs[0])))
    assert bool(g.basin[i, j]) is slides
    s = SimSettings(friction=mu)
    z0 = float(cs.zstar(np.array([0.0]), np.array([y0]), fine=True)[0])
    with _scene(pair, s) as sc:
        w = Wrist(sc)
        w.reset((0.0, y0, z0 + 0.01), (tilt, 0.0, 0.0))
        st, _ = _push(sc, w, 2.0, speed=2.0, cap=20.0)
    reached = math.hypot(st.op_mm[0] - sx, st.op_mm[1] - sy) < 0.1
    assert reached is slides, (st.op_mm, res.stable_point_mm)
