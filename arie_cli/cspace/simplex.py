"""Nelder-Mead for the section-containment tests of :mod:`arie_cli.cspace.tilt` (two
parameters: the translation of the peg's stretched section in the mouth).

It replaces ``scipy.optimize.minimize(method="Nelder-Mead")`` there without importing
scipy.optimize (0.3-0.55 s of a cold ``arie compile`` of a polygon or non-convex pair, for a
search of milliseconds). It is scipy's algorithm step for step -- the same initial simplex,
coefficients (reflection 1, expansion 2, contraction 0.5, shrink 0.5; not adaptive), order of
evaluations, sorts and stopping test (``xatol`` and ``fatol`` both met, or ``maxiter``
iterations; no limit on evaluations, as scipy has none when only ``maxiter`` is given) -- so it
returns scipy's point and value bit for bit (``tests/test_cspace_simplex.py``), and the tilt
bisection that asks it keeps its decisions.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

_NONZDELT = 0.05       # scipy's default simplex: +5 % of each non-zero coordinate
_ZDELT = 0.00025       # ... and 0.00025 for a zero one


def nelder_mead(fun: Callable[[np.ndarray], float], x0, *, xatol: float, fatol: float,
                maxiter: int, initial_simplex=None) -> tuple[np.ndarray, float]:
    """(x, f(x)): the best vertex of the final simplex and its value (scipy's ``r.x``,
    ``r.fun``). ``fun`` is called with a copy of each vertex."""
    rho, chi, psi, sigma = 1, 2, 0.5, 0.5
    x0 = np.asarray(np.atleast_1d(x0).flatten(), dtype=float)
    if initial_simplex is None:
        n = len(x0)
        sim = np.empty((n + 1, n), dtype=x0.dtype)
        sim[0] = x0
        for k in range(n):
            y = np.array(x0, copy=True)
            if y[k] != 0:
                y[k] = (1 + _NONZDELT) * y[k]
            else:
                y[k] = _ZDELT
            sim[k + 1] = y
    else:
        sim = np.atleast_2d(initial_simplex).copy()
        if not np.issubdtype(sim.dtype, np.inexact):
            sim = np.asarray(sim, dtype=np.float64)
        n = sim.shape[1]
        if sim.shape[0] != n + 1 or len(x0) != n:
            raise ValueError("initial_simplex must have shape (N + 1, N) with N = len(x0)")

    def f(x):
        return float(fun(np.copy(x)))

    fsim = np.full((n + 1,), np.inf, dtype=float)
    for k in range(n + 1):
        fsim[k] = f(sim[k])
    for _ in range(2):                       # scipy sorts twice here (the second is a no-op)
        ind = np.argsort(fsim)
        sim = np.take(sim, ind, 0)
        fsim = np.take(fsim, ind, 0)
    iterations = 1
    while iterations < maxiter:
        if (np.max(np.ravel(np.abs(sim[1:] - sim[0]))) <= xatol
                and np.max(np.abs(fsim[0] - fsim[1:])) <= fatol):
            break
        xbar = np.add.reduce(sim[:-1], 0) / n
        xr = (1 + rho) * xbar - rho * sim[-1]
        fxr = f(xr)
        if fxr < fsim[0]:
            xe = (1 + rho * chi) * xbar - rho * chi * sim[-1]
            fxe = f(xe)
            if fxe < fxr:
                sim[-1], fsim[-1] = xe, fxe
            else:
                sim[-1], fsim[-1] = xr, fxr
        elif fxr < fsim[-2]:
            sim[-1], fsim[-1] = xr, fxr
        else:
            shrink = False
            if fxr < fsim[-1]:               # outside contraction
                xc = (1 + psi * rho) * xbar - psi * rho * sim[-1]
                fxc = f(xc)
                if fxc <= fxr:
                    sim[-1], fsim[-1] = xc, fxc
                else:
                    shrink = True
            else:                            # inside contraction
                xcc = (1 - psi) * xbar + psi * sim[-1]
                fxcc = f(xcc)
                if fxcc < fsim[-1]:
                    sim[-1], fsim[-1] = xcc, fxcc
                else:
                    shrink = True
            if shrink:
                for j in range(1, n + 1):
                    sim[j] = sim[0] + sigma * (sim[j] - sim[0])
                    fsim[j] = f(sim[j])
        iterations += 1
        ind = np.argsort(fsim)
        sim = np.take(sim, ind, 0)
        fsim = np.take(fsim, ind, 0)
    return sim[0], float(np.min(fsim))
