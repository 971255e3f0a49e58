"""features.lsq (Levenberg-Marquardt of the surface fits) against scipy.optimize.least_squares
(method "lm", MINPACK: an independent implementation) on the fits patches.py makes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import least_squares

from arie_cli.features import patches
from arie_cli.features.lsq import levenberg_marquardt


def _cylinder_problem(seed: int, cone: bool):
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    u, v = patches._frame(axis)
    centre = rng.normal(size=3) * 5.0
    radius = rng.uniform(2.0, 20.0)
    slope = rng.uniform(-0.6, 0.6) if cone else 0.0
    t = rng.uniform(-8.0, 8.0, 400)
    phi = rng.uniform(0.0, rng.uniform(1.0, 2 * math.pi), 400)          # partial arcs too
    rr = radius + slope * t
    pts = centre + t[:, None] * axis + rr[:, None] * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v)
    pts += rng.normal(scale=1e-3, size=pts.shape)
    # a start near (not at) the truth, in the parametrisation of patches._curved
    ax0 = axis + rng.normal(scale=0.02, size=3)
    ax0 /= np.linalg.norm(ax0)
    u0, v0 = patches._frame(ax0)
    p0 = pts.mean(axis=0)
    q = pts - p0

    def res(x):
        a = ax0 + x[0] * u0 + x[1] * v0
        a = a / np.linalg.norm(a)
        d = q - (x[2] * u0 + x[3] * v0)
        ta = d @ a
        dist = np.linalg.norm(d - ta[:, None] * a, axis=1)
        if cone:
            return (dist - (x[4] + x[5] * ta)) / math.sqrt(1.0 + x[5] * x[5])
        return dist - x[4]

    off = centre - p0
    x0 = [0.0, 0.0, float(off @ u0) + 0.1, float(off @ v0) - 0.1, radius * 1.05]
    if cone:
        x0.append(slope * 0.9)
    return res, np.array(x0)


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("cone", [False, True])
def test_cylinder_and_cone_fits_match_minpack(seed, cone):
    res, x0 = _cylinder_problem(seed, cone)
    want = least_squares(res, x0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15).x
    got = levenberg_marquardt(res, x0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
    cw, cg = float(res(want) @ res(want)), float(res(got) @ res(got))
    assert cg <= cw * (1 + 1e-9) + 1e-24            # as low a cost (the same minimum)
    assert np.abs(got - want).max() <= 1e-7 * max(1.0, np.abs(want).max())


@pytest.mark.parametrize("seed", range(8))
def test_circle_fit_matches_minpack(seed):
    rng = np.random.default_rng(100 + seed)
    c, r = rng.normal(size=2) * 3, rng.uniform(0.5, 30)
    phi = rng.uniform(0, rng.uniform(0.5, 2 * math.pi), 300)
    xy = c + r * np.column_stack([np.cos(phi), np.sin(phi)]) + rng.normal(scale=1e-3, size=(300, 2))
    got_c, got_r = patches.circle_fit(xy)
    # scipy on the same problem from the same algebraic start
    m = xy.mean(axis=0)
    q = xy - m
    sol, *_ = np.linalg.lstsq(np.column_stack([2 * q, np.ones(len(q))]), (q ** 2).sum(axis=1), rcond=None)
    x0 = np.array([sol[0], sol[1], math.sqrt(sol[2] + sol[:2] @ sol[:2])])
    want = least_squares(lambda x: np.hypot(q[:, 0] - x[0], q[:, 1] - x[1]) - x[2], x0, method="lm",
                         xtol=1e-15, ftol=1e-15, gtol=1e-15).x
    assert np.abs(got_c - (m + want[:2])).max() <= 1e-9 * max(1.0, r)
    assert abs(got_r - abs(want[2])) <= 1e-9 * max(1.0, r)


def test_exact_data_converges_to_the_truth():
    """Noise-free points: the fitted circle is the circle (closed form), to 1e-12 mm."""
    phi = np.linspace(0.0, 2.0, 50)
    xy = np.column_stack([3.0 + 7.0 * np.cos(phi), -2.0 + 7.0 * np.sin(phi)])
    c, r = patches.circle_fit(xy)
    assert np.abs(c - [3.0, -2.0]).max() < 1e-12 and abs(r - 7.0) < 1e-12


def test_a_quadratic_model_in_one_step_region():
    """A linear least-squares problem (residuals affine in x): the minimum is lstsq's -- to
    1e-12 with the exact Jacobian, to the forward differences' ~sqrt(eps) without it."""
    rng = np.random.default_rng(5)
    a, b = rng.normal(size=(40, 4)), rng.normal(size=40)
    want = np.linalg.lstsq(a, b, rcond=None)[0]
    got = levenberg_marquardt(lambda x: a @ x - b, np.zeros(4), jac=lambda x: a,
                              xtol=1e-15, ftol=1e-15, gtol=1e-15)
    assert np.abs(got - want).max() < 1e-12
    got = levenberg_marquardt(lambda x: a @ x - b, np.zeros(4), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    assert np.abs(got - want).max() < 1e-7
