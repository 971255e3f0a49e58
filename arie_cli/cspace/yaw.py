"""The yaw probe of a polygon pair: where the peg's yaw in the grip is measured.

Why a probe and not a turn: at the tilted stable point the peg's lowest corner sits in the
mouth's corner, and with the turn about the peg axis free the contact turns the peg until that
corner points down the tilt (the depth against yaw of the (theta_z, z) subspace is least there).
With a cross-tilt error dp of the peg in the grip (about the axis square to the tilt) "down the
tilt" is turned too: the turn found is the yaw error plus about dp / tan(theta) (the lowest
corner of the end face lies along the projection of -Z_h onto it: sin(theta) (phi + dr) =
dp cos(theta) to first order). At the 19.2 deg the library square needs, dp = 1.5 deg moves it
by 4.3 deg (the grip's compliance straightens part of dp: 1.3 dp measured in simulation),
against the 0.58 deg of yaw a 10.00 square fits a 10.10 one at. The mirror image of the probe
through the tilt plane (tilt -theta, the opposite corner) finds the yaw error with the opposite
cross-tilt term, so the mean of the two is the yaw error alone -- exactly for a pair that is its
own mirror image through that plane, which is what :func:`probe_plan` requires.

:func:`mirror_symmetric(section, axis)`, :func:`probe_plan(pair, entry, axis, approach_xy)`.
Hole frame, mm / deg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from arie_cli.features.model import PairFeatures, Section

_SYM_TOL_MM = 1e-6      # outline vertices are exact to ~1e-9 mm (features); a mirror image within this is one


@dataclass(frozen=True)
class Probe:
    """One probe: the tilt (signed, about the stage's axis), where to aim O_p (x, y) before the
    push and the stable point O_p (x, y, z) the push ends at (hole frame)."""

    tilt_deg: float
    approach_xy_mm: tuple[float, float]
    stable_mm: tuple[float, float, float]
    bias_deg: float = 0.0


def _mirror(p, axis: str):
    """Reflection through the tilt plane: tilt about X_h -> y flips; about Y_h -> x flips."""
    return (p[0], -p[1]) + tuple(p[2:]) if axis == "x" else (-p[0], p[1]) + tuple(p[2:])


def mirror_symmetric(section: Section, axis: str) -> bool:
    """The section is its own mirror image through the reflection that maps a tilt of +theta
    about ``axis`` to -theta (about X_h: y -> -y; about Y_h: x -> -x), to ``_SYM_TOL_MM``."""
    if section.kind == "round":
        return tuple(section.center_mm) == _mirror(tuple(section.center_mm), axis)
    if section.kind != "convex_polygon" or not section.outline:
        return False
    cx, cy = _mirror(tuple(section.center_mm), axis)
    if math.hypot(cx - section.center_mm[0], cy - section.center_mm[1]) > _SYM_TOL_MM:
        return False
    pts = [tuple(v) for v in section.outline]
    for v in pts:
        m = _mirror(v, axis)
        if min(math.hypot(m[0] - q[0], m[1] - q[1]) for q in pts) > _SYM_TOL_MM:
            return False
    return True


def probe_bias_deg(yaw_deg, z_mm, uncertainty_deg: float, tilt_deg: float, friction: float,
                   lever_mm: float) -> tuple[float | None, str]:
    """The turn (deg) to give the probe at +theta about the peg axis so that the peg's yaw
    error starts on a side of the corner's V that turns it, from the depth against yaw at
    +theta (``yaw_deg``, ``z_mm``: the (theta_z, z) curve; its mirror is the -theta probe's).

    The V turns the peg where the push's generalised torque about the axis, F |dz/dyaw|, beats
    the contacts' friction, at most mu F ``lever_mm`` (the peg's circumradius): a slope above
    mu x lever (mm/rad). The slope of each side is its mean over ``uncertainty_deg`` from the
    minimum. Both sides steep (a corner that meets the mouth's corner square, the square's):
    no turn. One side only (the triangle's corner meets the mouth's askew): start on the steep
    side by the yaw error plus the largest cross-tilt term, u (1 + 1 / tan theta). Neither:
    ``None`` (the V turns nothing)."""
    y = [float(v) for v in yaw_deg]
    z = [float(v) for v in z_mm]
    k = min(range(len(z)), key=z.__getitem__)
    u = float(uncertainty_deg)

    def slope(sign: int) -> float:
        target = y[k] + sign * u
        best = min(range(len(y)), key=lambda i: abs(y[i] - target))
        if best == k or (y[best] - y[k]) * sign <= 0:
            return 0.0
        return (z[best] - z[k]) / math.radians(abs(y[best] - y[k]))

    need = friction * lever_mm
    left, right = slope(-1), slope(+1)
    turns = (left > need, right > need)
    what = (f"depth against yaw falls {left:.2f} mm/rad from below and {right:.2f} mm/rad from above the "
            f"minimum; the V turns the peg above mu x circumradius = {need:.2f} mm/rad")
    if all(turns):
        return 0.0, what + ": both sides, no start turn"
    if not any(turns):
        return None, what + ": neither side"
    b = u * (1.0 + 1.0 / math.tan(math.radians(abs(tilt_deg))))
    b = -b if turns[0] else b
    return b, what + f": start {b:+.2f} deg, on the steep side by u (1 + 1 / tan theta)"


def probe_plan(pair: PairFeatures, stable_mm, tilt_deg: float, axis: str,
               approach_xy_mm, bias_deg: float = 0.0) -> tuple[tuple[Probe, ...], str]:
    """The two mirrored probes of a polygon peg in a polygon bore, from the first stage's stable
    point at ``tilt_deg`` about ``axis`` and its aim point; ``((), reason)`` when the pair has no
    mirror image through the tilt plane (then the mean would not cancel the cross-tilt term)."""
    peg, bore = pair.peg.layers[0].section, (pair.hole.layers[0].section if pair.hole.layers else pair.hole.section)
    if peg.kind == "round" or bore.kind == "round":
        return (), "no yaw probe: a round peg or bore has no corner to find the yaw on"
    if peg.kind != "convex_polygon" or bore.kind != "convex_polygon":
        return (), ("no yaw probe: it is made for a convex polygon pair (a corner into the mouth's corner); "
                    "the yaw error of this non-convex pair is not removed by it")
    if not (mirror_symmetric(peg, axis) and mirror_symmetric(bore, axis)):
        return (), (f"no yaw probe: the peg's or the bore's outline is not its own mirror image through the "
                    f"tilt plane (tilt about {axis}), so the mirrored probe would not cancel the cross-tilt "
                    "term; the yaw error is not removed")
    s = tuple(float(v) for v in stable_mm)
    a = tuple(float(v) for v in approach_xy_mm)
    main = Probe(float(tilt_deg), (a[0], a[1]), s, float(bias_deg))
    mirrored = Probe(-float(tilt_deg), _mirror(a, axis), _mirror(s, axis), -float(bias_deg) + 0.0)
    reason = (f"yaw probe: the corner pushed into the mouth's corner at +-{abs(tilt_deg):.2f} deg about {axis} "
              "with the turn about the peg axis free; the mean of the two turns is the yaw error (the "
              "cross-tilt term, about dp / tan(theta), changes sign with the mirror)")
    # the mirrored probe first: the second ends above the stage's own push, which follows
    return (mirrored, main), reason


__all__ = ["Probe", "mirror_symmetric", "probe_plan"]
