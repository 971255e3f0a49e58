"""The R^3 region over the robot's orientation uncertainty (issue 10, item 1).

The program holds the peg at a nominal orientation, but the robot (and the grip) turn it by up
to ``uncertainty_deg`` about each of the peg's axes (the simulator draws dw, dp about X_p, Y_p
and, for a polygon peg, dr about Z_p). A round peg's yaw changes nothing (symmetry); every other
error moves the stable point and reshapes the basin: a 1.5 deg error about the axis square to
the tilt moves a square's stable point by about 0.9 mm, to a corner contact.

:func:`error_set(uncertainty_deg, yaw)` -- the errors checked: the corners of the box
[-u, u]^k (k = 3 with yaw, else 2) and the extremes of each axis, in a fixed order.

:func:`over_errors(nominal, tests, errors, need_mm) -> Robustness` -- given the nominal
RegionTest and a function testing the region at an error, the plan's worst case: every error's
region must be an ARIE; the basin the program may aim into is the intersection of all their
basins (each resampled on the nominal grid, nearest cell); the worst-case capture is what that
intersection leaves about the hole axis or, if the axis start is not in it, its widest inscribed
disc (the rule of :func:`arie_cli.cspace.region.inscribed_disc`); the limiting error is the one
whose own basin leaves the least room there; the spread is the largest distance of an error's
stable point from the nominal one.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from arie_cli.cspace.region import HeightGrid, RegionTest, inscribed_disc


def error_set(uncertainty_deg: float, yaw: bool) -> tuple[tuple[float, float, float], ...]:
    """(dw, dp, dr) in degrees: the box corners, then +-u on each axis (no yaw: dr = 0)."""
    u = float(uncertainty_deg)
    if u <= 0.0:
        return ()
    k = 3 if yaw else 2
    out = [tuple(c) + (0.0,) * (3 - k) for c in itertools.product((-u, u), repeat=k)]
    for axis in range(k):
        for s in (-u, u):
            e = [0.0, 0.0, 0.0]
            e[axis] = s
            out.append(tuple(e))
    return tuple((float(a), float(b), float(c)) for a, b, c in out)


def fmt_error(e) -> str:
    return "(" + ", ".join(f"{v:+.2f}" for v in e) + ") deg"


@dataclass(frozen=True)
class Robustness:
    """The worst case of one region over the orientation errors (mm, deg)."""

    checked: int                                  # error orientations tested
    failed: str | None                            # why the plan does not hold (None: it does)
    basin: np.ndarray | None                      # the intersection, on the nominal grid
    worst_capture_mm: float | None
    limiting_error_deg: tuple[float, float, float] | None
    spread_mm: float | None                       # stable point's largest move over the errors
    stable_points: tuple                          # ((error, (x, y, z)), ...) O_p, hole frame


def _on_grid(g: HeightGrid, other: HeightGrid) -> np.ndarray:
    """``other``'s basin at ``g``'s cells (nearest cell; False outside ``other``'s window)."""
    h = float(other.xs[1] - other.xs[0])
    jj = np.rint((np.asarray(g.xs) - other.xs[0]) / h).astype(int)
    ii = np.rint((np.asarray(g.ys) - other.ys[0]) / h).astype(int)
    okj = (jj >= 0) & (jj < len(other.xs))
    oki = (ii >= 0) & (ii < len(other.ys))
    out = other.basin[np.clip(ii, 0, len(other.ys) - 1)[:, None], np.clip(jj, 0, len(other.xs) - 1)[None, :]]
    return out & oki[:, None] & okj[None, :]


def _room(mask: np.ndarray, h: float, axis_cell: tuple[int, int]) -> tuple[float, str]:
    """The capture ``mask`` leaves: about the axis start (its distance to the mask's outside
    less a cell) when that start is in it, else the widest inscribed disc less two cells."""
    from arie_cli.cspace.plan import distance_to_outside

    if not mask.any():
        return 0.0, "no start"
    i, j = axis_cell
    if 0 <= i < mask.shape[0] and 0 <= j < mask.shape[1] and mask[i, j]:
        d = distance_to_outside(mask) * h
        r = float(d[i, j]) - h
        if r > h:
            return min(r, float(d.max()) - h), "the hole axis"
    xs = h * np.arange(mask.shape[1])          # the disc's radius depends on the spacing only
    ys = h * np.arange(mask.shape[0])
    return inscribed_disc(HeightGrid(xs, ys, None, mask))[0], "the basin's widest part"


def over_errors(nominal: RegionTest, test_at: Callable[[tuple[float, float, float]], RegionTest],
                errors, need_mm: float) -> Robustness:
    """See the module doc. ``test_at(error)`` is the R^3 test at the nominal orientation turned
    by ``error``; ``need_mm`` the capture the position uncertainty needs."""
    g = nominal.grid
    if not errors or g is None:
        return Robustness(0, None, None if g is None else g.basin, nominal.capture_radius_mm,
                          None, 0.0 if errors == () else None, ())
    h = float(g.xs[1] - g.xs[0])
    lo = nominal.lowest_offset_mm
    axis_cell = (int(round((-lo[1] - g.ys[0]) / h)), int(round((-lo[0] - g.xs[0]) / h)))
    sp0 = np.asarray(nominal.stable_point_mm, dtype=float)
    mask = np.asarray(g.basin, dtype=bool).copy()
    own, points, spread, bad = [], [], 0.0, []
    for e in errors:
        t = test_at(e)
        if t.stable_point_mm is not None:
            sp = tuple(float(v) for v in t.stable_point_mm)
            points.append((tuple(e), sp))
            if all(math.isfinite(v) for v in sp):
                spread = max(spread, float(np.linalg.norm(np.asarray(sp) - sp0)))
        if not t.exists:
            bad.append((e, t.reason))
            continue
        b = _on_grid(g, t.grid)
        own.append((e, b))
        mask &= b
    if bad:
        e, why = bad[0]
        return Robustness(len(errors), f"at {len(bad)} of the {len(errors)} orientation errors the "
                          f"region is no ARIE (the first, {fmt_error(e)} (dw, dp, dr): {why})", None,
                          None, tuple(e), spread, tuple(points))
    worst, about = _room(mask, h, axis_cell)
    # the limiting error: the one whose own basin (with the nominal one) leaves the least room
    rooms = [(_room(np.asarray(g.basin, dtype=bool) & b, h, axis_cell)[0], e) for e, b in own]
    limiting = min(rooms, key=lambda r: r[0])[1]
    failed = None
    if worst < need_mm:
        failed = (f"over the {len(errors)} orientation errors within the uncertainty the starts that "
                  f"reach the stable point at every one leave {worst:.3f} mm about {about}, less "
                  f"than the {need_mm:.3f} mm the position uncertainty needs (limited by the error "
                  f"{fmt_error(limiting)})")
    return Robustness(len(errors), failed, mask, worst, tuple(limiting), spread, tuple(points))
