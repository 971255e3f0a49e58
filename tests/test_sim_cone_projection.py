"""executor.cone_projection: the carried displacement without its components into contacts.

Checked against closed forms (one wall, a wedge, opposite walls, a full surround) and against an
independent brute force: the nearest of 0 and the projections onto every feasible direction
square to a normal (the nearest point of a 2-D cone lies on an edge or is 0).
"""

from __future__ import annotations

import math
import random

import pytest

from arie_cli.sim.executor import cone_projection


def _unit(deg: float, length: float = 1.0) -> tuple[float, float]:
    return length * math.cos(math.radians(deg)), length * math.sin(math.radians(deg))


def _brute(dx: float, dy: float, normals) -> tuple[float, float]:
    if all(dx * nx + dy * ny >= -1e-12 for nx, ny in normals):
        return dx, dy
    best = (0.0, 0.0)
    for nx, ny in normals:
        for tx, ty in ((-ny, nx), (ny, -nx)):
            n = math.hypot(tx, ty)
            tx, ty = tx / n, ty / n
            if all(tx * mx + ty * my >= -1e-9 * math.hypot(mx, my) for mx, my in normals):
                s = dx * tx + dy * ty
                if s > 0 and (s * tx - dx) ** 2 + (s * ty - dy) ** 2 < (best[0] - dx) ** 2 + (best[1] - dy) ** 2:
                    best = (s * tx, s * ty)
    return best


def test_no_contact_or_moving_away_keeps_the_displacement():
    assert cone_projection(0.3, -0.2, []) == (0.3, -0.2)
    assert cone_projection(0.3, -0.2, [_unit(0.0)]) == (0.3, -0.2)           # away from the wall


def test_one_wall_removes_the_normal_component():
    # a wall whose normal (toward the peg) is +x: moving (-1, 2) keeps only (0, 2)
    x, y = cone_projection(-1.0, 2.0, [(0.5, 0.0)])                          # length does not matter
    assert x == pytest.approx(0.0, abs=1e-15) and y == pytest.approx(2.0, abs=1e-15)
    # an inclined wall at 30 deg: the part along the wall, |d| cos(angle to the wall)
    d = _unit(200.0, 2.0)
    x, y = cone_projection(*d, [_unit(30.0)])
    t = _unit(30.0 - 90.0)
    s = d[0] * t[0] + d[1] * t[1]
    assert (x, y) == pytest.approx((s * t[0], s * t[1]), abs=1e-14)


def test_wedge_slides_along_the_nearer_edge_or_stops():
    # normals at +-60 deg: the cone is the directions within 30 deg of +x
    walls = [_unit(60.0), _unit(-60.0)]
    x, y = cone_projection(*_unit(80.0), walls)          # 50 deg off the edge at +30 deg
    assert (x, y) == pytest.approx(_unit(30.0, math.cos(math.radians(50.0))), abs=1e-14)
    assert cone_projection(*_unit(180.0), walls) == (0.0, 0.0)    # straight into the wedge's back


def test_opposite_walls_leave_the_line_between_them():
    x, y = cone_projection(1.0, 1.0, [(1.0, 0.0), (-1.0, 0.0)])
    assert x == pytest.approx(0.0, abs=1e-15) and y == pytest.approx(1.0, abs=1e-15)


def test_surrounded_peg_is_not_carried():
    walls = [_unit(a) for a in (0.0, 100.0, 220.0)]
    assert cone_projection(0.4, 0.1, walls) == (0.0, 0.0)


def test_agrees_with_brute_force():
    rng = random.Random(2017)
    worst = 0.0
    for _ in range(3000):
        base, spread = rng.uniform(-180.0, 180.0), rng.uniform(0.0, 240.0)
        normals = [_unit(base + rng.uniform(0.0, spread), rng.uniform(0.05, 1.0)) for _ in range(rng.randint(1, 8))]
        d = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0))
        got, want = cone_projection(*d, normals), _brute(*d, normals)
        worst = max(worst, math.dist(got, want))
        assert all(got[0] * nx + got[1] * ny >= -1e-12 for nx, ny in normals)   # pushes into none
    assert worst < 1e-12
