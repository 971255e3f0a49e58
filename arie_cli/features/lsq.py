"""Levenberg-Marquardt for the small, well-posed fits of :mod:`arie_cli.features.patches`
(circle, cylinder, cone: 3 to 6 parameters, a few hundred residuals).

It replaces ``scipy.optimize.least_squares(method="lm")`` there: the same problem (minimise the
sum of squared residuals from the same start) solved by the same method, converging to the same
minimum (to ~1e-12 of the parameters' scale, checked against scipy in
``tests/test_features_lsq.py``), without importing scipy.optimize -- 0.3-0.45 s, a third of a
cold ``arie compile``, for fits that take milliseconds.

The step solves ``(J^T J + mu diag(D)) dx = -J^T r`` with Marquardt's scaling ``D`` (the largest
column norms seen so far, as MINPACK keeps them) and Nielsen's update of the damping ``mu``. The
iteration stops when the relative decrease of the cost falls below ``ftol``, the step below
``xtol`` of the parameters, the gradient below ``gtol``, or after ``max_nfev`` evaluations.
A forward-difference Jacobian is used when none is given (step sqrt(eps) * max(|x|, 1)).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

_EPS = float(np.finfo(np.float64).eps)


def levenberg_marquardt(fun: Callable[[np.ndarray], np.ndarray], x0, *,
                        jac: Callable[[np.ndarray], np.ndarray] | None = None, xtol: float = 1e-8,
                        ftol: float = 1e-8, gtol: float = 1e-8, max_nfev: int | None = None
                        ) -> np.ndarray:
    """Parameters minimising ``sum(fun(x) ** 2)`` near ``x0`` (a local minimum)."""
    x = np.array(x0, dtype=np.float64).reshape(-1)
    n = len(x)
    r = np.asarray(fun(x), dtype=np.float64)
    nfev = 1
    max_nfev = max_nfev or 100 * (n + 1)
    cost = float(r @ r)
    if not np.isfinite(cost):
        return x

    def jacobian(x, r):
        nonlocal nfev
        if jac is not None:
            return np.asarray(jac(x), dtype=np.float64)
        out = np.empty((len(r), n))
        for j in range(n):
            h = np.sqrt(_EPS) * max(abs(x[j]), 1.0)
            xp = x.copy()
            xp[j] += h
            out[:, j] = (np.asarray(fun(xp), dtype=np.float64) - r) / (xp[j] - x[j])
            nfev += 1
        return out

    big_j = jacobian(x, r)
    a = big_j.T @ big_j
    g = big_j.T @ r
    scale = np.sqrt(np.maximum(np.diag(a), 0.0))
    scale[scale == 0] = 1.0
    mu = 1e-3 * float(np.max(np.diag(a))) if np.max(np.diag(a)) > 0 else 1e-3
    nu = 2.0
    while nfev < max_nfev:
        if float(np.abs(g).max()) <= gtol * max(cost, 1e-300) ** 0.5 * float(scale.max()):
            break
        d = scale * scale
        try:
            dx = np.linalg.solve(a + mu * np.diag(d), -g)
        except np.linalg.LinAlgError:
            break
        if not np.all(np.isfinite(dx)):
            break
        small_step = float(np.linalg.norm(scale * dx)) <= xtol * (xtol + float(np.linalg.norm(scale * x)))
        xn = x + dx
        rn = np.asarray(fun(xn), dtype=np.float64)
        nfev += 1
        cn = float(rn @ rn)
        predicted = float(dx @ (mu * d * dx - g))          # decrease the linear model predicts
        if np.isfinite(cn) and cn < cost:
            rho = (cost - cn) / predicted if predicted > 0 else 1.0
            small_drop = cost - cn <= ftol * cost
            x, r, cost = xn, rn, cn
            big_j = jacobian(x, r)
            a = big_j.T @ big_j
            g = big_j.T @ r
            scale = np.maximum(scale, np.sqrt(np.maximum(np.diag(a), 0.0)))
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            nu = 2.0
            if small_drop or small_step:
                break
        else:
            if small_step:
                break
            mu *= nu
            nu *= 2.0
            if mu > 1e300:
                break
    return x


__all__ = ["levenberg_marquardt"]
