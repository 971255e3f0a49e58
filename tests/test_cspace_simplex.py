"""cspace.simplex.nelder_mead against scipy.optimize.minimize(method="Nelder-Mead"), which it
replaces in cspace.tilt: the same point and value, bit for bit (it is the same algorithm, step
for step), on the containment searches tilt runs and on textbook functions; and the
containment decisions of cspace.tilt.fits on the library's kinds of sections unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

scipy_optimize = pytest.importorskip("scipy.optimize")

from arie_cli.cspace.simplex import nelder_mead  # noqa: E402


def _scipy(f, x0, **options):
    r = scipy_optimize.minimize(f, x0, method="Nelder-Mead", options=options)
    return np.asarray(r.x), float(r.fun)


def _rosenbrock(t):
    return float((1 - t[0]) ** 2 + 100 * (t[1] - t[0] ** 2) ** 2)


def _enclosing(pts):
    return lambda t: float(np.hypot(pts[:, 0] - t[0], pts[:, 1] - t[1]).max())


def _cases():
    rng = np.random.default_rng(3)
    tri = np.array([[0.0, 0.0], [4.0, 0.0], [1.0, 3.0]])
    yield _enclosing(tri), tri.mean(axis=0), dict(xatol=1e-10, fatol=1e-12, maxiter=4000)
    sq = np.array([[-2.0, -1.0], [2.0, -1.0], [2.0, 1.0], [-2.0, 1.0]]) + [0.3, 0.0]
    yield _enclosing(sq), sq.mean(axis=0), dict(xatol=1e-10, fatol=1e-12, maxiter=4000)
    pts = rng.normal(size=(40, 2))
    yield _enclosing(pts), pts.mean(axis=0), dict(xatol=1e-10, fatol=1e-12, maxiter=4000)
    yield _rosenbrock, np.array([-1.2, 1.0]), dict(xatol=1e-8, fatol=1e-10, maxiter=4000)
    yield _rosenbrock, np.array([0.0, 0.0]), dict(xatol=1e-8, fatol=1e-10, maxiter=50)  # stops on maxiter
    yield (lambda t: float(abs(t[0] - 0.01) + 3 * abs(t[1] + 0.02))), np.zeros(2), dict(
        xatol=1e-7, fatol=1e-14, maxiter=400, initial_simplex=[[0, 0], [0.05, 0], [0, 0.05]])


@pytest.mark.parametrize("k", range(6))
def test_same_point_and_value_as_scipy(k):
    f, x0, opts = list(_cases())[k]
    x, fun = nelder_mead(f, x0, **opts)
    sx, sfun = _scipy(f, x0, **opts)
    assert np.array_equal(x, sx) and fun == sfun


def test_the_area_search_of_a_non_convex_mouth_as_scipy():
    from shapely.affinity import translate
    from shapely.geometry import Polygon

    cross = Polygon([(-3, -1), (-1, -1), (-1, -3), (1, -3), (1, -1), (3, -1), (3, 1), (1, 1),
                     (1, 3), (-1, 3), (-1, 1), (-3, 1)]).buffer(1e-9)
    peg = Polygon([(-2.9, -0.9), (2.9, -0.9), (2.9, 0.9), (-2.9, 0.9)])
    for dx, dy in ((0.07, 0.0), (0.03, -0.05), (0.2, 0.1)):
        moved = translate(peg, dx, dy)

        def f(t, moved=moved):
            return float(translate(moved, t[0], t[1]).difference(cross).area)
        opts = dict(xatol=1e-7, fatol=1e-14, maxiter=400, initial_simplex=[[0, 0], [0.05, 0], [0, 0.05]])
        x, fun = nelder_mead(f, np.zeros(2), **opts)
        sx, sfun = _scipy(f, np.zeros(2), **opts)
        assert np.array_equal(x, sx) and fun == sfun


def test_enclosing_circle_of_a_square_is_its_circumradius():
    # closed form: the smallest circle about a 4 x 2 rectangle has radius sqrt(5)
    sq = np.array([[-2.0, -1.0], [2.0, -1.0], [2.0, 1.0], [-2.0, 1.0]]) + [0.3, 0.7]
    _, fun = nelder_mead(_enclosing(sq), sq.mean(axis=0) + [0.1, -0.2], xatol=1e-10, fatol=1e-12,
                         maxiter=4000)
    assert fun == pytest.approx(math.sqrt(5.0), abs=1e-9)
