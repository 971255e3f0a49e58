"""Tilt choice: the geometric lower bound and the chosen theta_r with the bound that decided.

* :func:`min_tilt_deg(peg_section, hole_section, tilt_axis="x", yaw_deg=0.0) -> float` -- the
  smallest tilt at which the peg's horizontal section (its section stretched by 1/cos(theta)
  across the tilt axis) no longer fits through the mouth, i.e. the three-point contact exists.
  Round in round: exactly acos(r / R). Polygons: a 2-D LP (convex polygon hole, solved in numpy:
  :func:`largest_inset`) or the minimum enclosing circle (round hole), bisected in theta to
  1e-7 deg.
* :func:`choose_tilt(min_tilt, friction, uncertainty_deg) -> (tilt_deg, reason)`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from arie_cli.cspace.exact import section_curve
from arie_cli.cspace.pieces import is_convex
from arie_cli.errors import GeometryError
from arie_cli.features.model import Section
from arie_cli.tolerances import (
    TILT_FRICTION_SAFETY, TILT_MARGIN_DEG, TILT_MAX_DEG, TILT_MIN_DEG, TILT_UNCERTAINTY_FACTOR,
)

_MAX_TILT_DEG = 80.0


def _stretched_points(peg: Section, theta: float, axis: str, yaw: float) -> np.ndarray:
    c = section_curve(peg)
    if c.poly is None:
        a = np.linspace(0, 2 * np.pi, 721)[:-1]
        pts = np.column_stack([c.center[0] + c.radius * np.cos(a), c.center[1] + c.radius * np.sin(a)])
    else:
        pts = c.poly
    cy, sy = math.cos(yaw), math.sin(yaw)
    pts = pts @ np.array([[cy, sy], [-sy, cy]])
    pts = pts.copy()
    if axis in ("x", "y"):
        k = 1 if axis == "x" else 0
        pts[:, k] /= math.cos(theta)
        return pts
    # a horizontal axis at phi from X_h: the section is stretched across it, along (-sin, cos)
    from arie_cli.ir import tilt_axis_deg

    phi = math.radians(tilt_axis_deg(axis))
    d = np.array([-math.sin(phi), math.cos(phi)])
    return pts + np.outer((pts @ d) * (1.0 / math.cos(theta) - 1.0), d)


def fits(peg: Section, hole: Section, theta: float, axis: str = "x", yaw: float = 0.0) -> bool:
    """True if the peg's horizontal section at tilt ``theta`` (rad) fits inside the hole's
    section for some translation (yaw in rad)."""
    hc = section_curve(hole)
    if peg.kind == "round" and hole.kind == "round":
        return peg.diameter_mm / 2.0 / math.cos(theta) <= hole.diameter_mm / 2.0
    pts = _stretched_points(peg, theta, axis, yaw)
    if hc.poly is None:
        from scipy.optimize import minimize   # a polygon peg in a round hole only

        f = lambda t: float(np.hypot(pts[:, 0] - t[0], pts[:, 1] - t[1]).max())  # noqa: E731
        r = minimize(f, pts.mean(axis=0), method="Nelder-Mead",
                     options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000})
        return r.fun <= hc.radius
    p = hc.poly
    if not is_convex(p):
        return _fits_nonconvex(pts, p)
    e = np.roll(p, -1, axis=0) - p
    n = np.column_stack([e[:, 1], -e[:, 0]]) / np.linalg.norm(e, axis=1)[:, None]
    b = np.einsum("ij,ij->i", n, p) - (pts @ n.T).max(axis=0)
    return largest_inset(n, b) >= 0.0


def largest_inset(n: np.ndarray, b: np.ndarray) -> float:
    """max over translations t of min_i (b_i - n_i . t): how far (mm) the peg's outline, moved
    by the best t, stays inside every side of a convex mouth with unit outward normals ``n``
    and offsets ``b`` (>= 0: it fits) -- the LP  max s  s.t.  n_i . t + s <= b_i, in numpy.

    The normals of a closed convex polygon span every direction, so the concave piecewise
    linear min_i(b_i - n_i . t) is bounded and its maximum is attained where three sides are
    active (with two parallel sides active the maximisers form a segment ending where a third
    becomes active): every three sides' equal-value point is a candidate, in one vectorised
    pass."""
    n = np.asarray(n, dtype=float)
    b = np.asarray(b, dtype=float)
    k = len(b)
    ia, ib, ic = (np.array(ix, dtype=np.intp) for ix in zip(*itertools.combinations(range(k), 3)))
    # b_a - n_a . t = b_b - n_b . t = b_c - n_c . t
    a1, b1, r1 = n[ia, 0] - n[ib, 0], n[ia, 1] - n[ib, 1], b[ia] - b[ib]
    a2, b2, r2 = n[ia, 0] - n[ic, 0], n[ia, 1] - n[ic, 1], b[ia] - b[ic]
    det = a1 * b2 - a2 * b1
    ok = np.abs(det) > 1e-12
    if not ok.any():
        raise GeometryError("the mouth's outline has fewer than three side directions")
    tx = (r1[ok] * b2[ok] - r2[ok] * b1[ok]) / det[ok]
    ty = (a1[ok] * r2[ok] - a2[ok] * r1[ok]) / det[ok]
    inset = (b[None, :] - n[None, :, 0] * tx[:, None] - n[None, :, 1] * ty[:, None]).min(axis=1)
    return float(inset.max())


def _fits_nonconvex(pts: np.ndarray, hole: np.ndarray) -> bool:
    """Translation containment in a non-convex mouth: minimise the area of the stretched
    outline outside the mouth over the translation (Nelder-Mead from the aligned position)."""
    from scipy.optimize import minimize
    from shapely.affinity import translate
    from shapely.geometry import Polygon

    hp = Polygon(hole).buffer(1e-9)
    pp = Polygon(pts)
    if not pp.is_valid:
        pp = pp.buffer(0)
    f = lambda t: float(translate(pp, t[0], t[1]).difference(hp).area)  # noqa: E731
    if f((0.0, 0.0)) <= 1e-12:
        return True
    r = minimize(f, np.zeros(2), method="Nelder-Mead",
                 options={"xatol": 1e-7, "fatol": 1e-14, "maxiter": 400,
                          "initial_simplex": [[0, 0], [0.05, 0], [0, 0.05]]})
    return bool(r.fun <= 1e-12)


def min_tilt_deg(peg: Section, hole: Section, tilt_axis: str = "x", yaw_deg: float = 0.0) -> float:
    """Smallest tilt (deg) above which a three-point contact exists (the section stops fitting)."""
    if peg.kind == "round" and hole.kind == "round":
        r, big_r = peg.diameter_mm / 2.0, hole.diameter_mm / 2.0
        if r >= big_r:
            raise GeometryError(f"peg diameter {2 * r:g} mm does not fit the hole's {2 * big_r:g} mm")
        return math.degrees(math.acos(r / big_r))
    yaw = math.radians(yaw_deg)
    if not fits(peg, hole, 0.0, tilt_axis, yaw):
        raise GeometryError("the peg's section does not fit the hole's section at this yaw")
    lo, hi = 0.0, math.radians(_MAX_TILT_DEG)
    if fits(peg, hole, hi, tilt_axis, yaw):
        return _MAX_TILT_DEG
    while hi - lo > math.radians(1e-7):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if fits(peg, hole, mid, tilt_axis, yaw) else (lo, mid)
    return math.degrees(hi)


def choose_tilt(min_tilt: float, friction: float, uncertainty_deg: float) -> tuple[float, str]:
    """theta_r (deg) and which bound decided it.

    Bounds: the three-point contact (min_tilt + margin); friction -- the first phase slides
    only where the slope of z* exceeds mu, and on the two-point rim contact (the end face's
    edge on the rim) that slope is about tan(theta)/2, so theta > atan(2 mu) + margin; the
    orientation uncertainty (x TILT_UNCERTAINTY_FACTOR); the paper's 5 deg minimum. The
    geometric and friction bounds must hold for every orientation the robot may really have,
    so the orientation uncertainty is added to them (the simulator showed pegs tilted 0.4 deg
    less than commanded sticking on the rim at mu = 0.1 when the margin was 1 deg alone).
    """
    u = max(0.0, float(uncertainty_deg))
    bounds = [
        (min_tilt + u + TILT_MARGIN_DEG,
         f"three-point contact: the peg's section stops fitting the mouth above "
         f"{min_tilt:.3f} deg (+{u:g} deg uncertainty +{TILT_MARGIN_DEG:g} deg margin)"),
        (math.degrees(math.atan(2.0 * TILT_FRICTION_SAFETY * friction)) + u + TILT_MARGIN_DEG if friction > 0 else 0.0,
         f"friction mu = {friction:g}: the push slides on the two-point rim contact only if "
         f"tan(theta)/2 > {TILT_FRICTION_SAFETY:g} mu, theta > atan({2 * TILT_FRICTION_SAFETY:g} mu) = "
         f"{math.degrees(math.atan(2 * TILT_FRICTION_SAFETY * friction)):.2f} deg "
         f"(+{u:g} deg uncertainty +{TILT_MARGIN_DEG:g} deg margin); "
         f"atan(mu) = {math.degrees(math.atan(friction)):.2f} deg"),
        (TILT_UNCERTAINTY_FACTOR * uncertainty_deg,
         f"orientation uncertainty: {TILT_UNCERTAINTY_FACTOR:g} x {uncertainty_deg:g} deg"),
        (TILT_MIN_DEG, f"the paper's range {TILT_MIN_DEG:g}-{TILT_MAX_DEG:g} deg (smaller is faster)"),
    ]
    tilt, reason = max(bounds, key=lambda b: b[0])
    if tilt > TILT_MAX_DEG:
        reason += f"; above the paper's {TILT_MAX_DEG:g} deg because this bound needs it"
    return tilt, reason
