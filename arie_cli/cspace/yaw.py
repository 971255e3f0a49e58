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

:func:`mirror_symmetric(section, axis)`, :func:`probe_plan(pair, entry, axis, approach_xy)`;
:func:`mirror_lines_deg(section)` and :func:`half_turn_symmetric(section)` for any polygon outline
(a non-convex pair gets the probes when its tilt plane is a mirror line of both outlines).
Hole frame, mm / deg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from arie_cli.features.model import PairFeatures, Section

_SYM_TOL_MM = 1e-6      # outline vertices are exact to ~1e-9 mm (features); a mirror image within this is one
_YAW_PROBE_XTOL_MM = 1e-4   # the descent's resolution for the probe-reading curve (mm)
_AXIS_TOL_DEG = 5e-4    # half the last digit of an "h<deg>" tilt axis name (ir.tilt_axis_name: 1e-3 deg)


@dataclass(frozen=True)
class Probe:
    """One probe: the tilt (signed, about the stage's axis), where to aim O_p (x, y) before the
    push and the stable point O_p (x, y, z) the push ends at (hole frame)."""

    tilt_deg: float
    approach_xy_mm: tuple[float, float]
    stable_mm: tuple[float, float, float]
    bias_deg: float = 0.0
    yaw_deg: float = 0.0       # the probe's own yaw about the peg axis (its start turn included)


def _mirror(p, axis: str):
    """Reflection through the tilt plane (the vertical plane through the tilt axis, which maps a
    tilt of +theta about it to -theta): about X_h y flips, about Y_h x flips, about "h<a>" the
    reflection about the line at a deg."""
    from arie_cli.ir import tilt_axis_deg

    if axis == "x":
        return (p[0], -p[1]) + tuple(p[2:])
    if axis == "y":
        return (-p[0], p[1]) + tuple(p[2:])
    a = math.radians(tilt_axis_deg(axis))
    c2, s2 = math.cos(2.0 * a), math.sin(2.0 * a)
    return (c2 * p[0] + s2 * p[1], s2 * p[0] - c2 * p[1]) + tuple(p[2:])


def mirror_symmetric(section: Section, axis: str) -> bool:
    """The section is its own mirror image through the reflection that maps a tilt of +theta
    about ``axis`` to -theta (about X_h: y -> -y; about Y_h: x -> -x; about "h<a>": the line at
    a deg through the hole axis): its centre lies on that line (to ``_SYM_TOL_MM``) and the line
    is one of :func:`mirror_lines_deg` to ``_AXIS_TOL_DEG`` (an "h" axis is named to 1e-3 deg);
    any polygon outline, convex or not."""
    from arie_cli.ir import tilt_axis_deg

    c = tuple(float(v) for v in section.center_mm)
    m = _mirror(c, axis)
    if math.hypot(m[0] - c[0], m[1] - c[1]) > _SYM_TOL_MM:
        return False
    if section.kind == "round":
        return True
    a = tilt_axis_deg(axis) % 180.0
    return any(_same_line(a, d) for d in mirror_lines_deg(section))


def _same_line(a: float, b: float) -> bool:
    """Two line directions (deg, mod 180) are one, to ``_AXIS_TOL_DEG``."""
    d = abs(a - b) % 180.0
    return min(d, 180.0 - d) <= _AXIS_TOL_DEG


def _outline_maps_onto_itself(pts, f) -> bool:
    """Every vertex of ``pts`` mapped by ``f`` lands on a vertex, to ``_SYM_TOL_MM``."""
    for v in pts:
        m = f(v)
        if min(math.hypot(m[0] - q[0], m[1] - q[1]) for q in pts) > _SYM_TOL_MM:
            return False
    return True


def mirror_lines_deg(section: Section) -> tuple[float, ...]:
    """The directions (deg from X_h, in [0, 180), rounded to 1e-6) of the lines through the
    section's centre that it is its own mirror image through, for any polygon outline, convex
    or not (a round section: ``()``, it has every line). A mirror line of a polygon passes
    through a vertex or the midpoint of an edge, so those are the candidates; a candidate
    counts when every vertex reflects onto a vertex to ``_SYM_TOL_MM``."""
    pts = [tuple(float(c) for c in v) for v in section.outline]
    if section.kind == "round" or len(pts) < 3:
        return ()
    cx, cy = (float(c) for c in section.center_mm)
    cand = pts + [((a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0) for a, b in zip(pts, pts[1:] + pts[:1])]
    out: list[float] = []
    for px, py in cand:
        if math.hypot(px - cx, py - cy) <= _SYM_TOL_MM:
            continue
        a = math.atan2(py - cy, px - cx)
        c2, s2 = math.cos(2.0 * a), math.sin(2.0 * a)

        def refl(v, c2=c2, s2=s2):
            x, y = v[0] - cx, v[1] - cy
            return (cx + c2 * x + s2 * y, cy + s2 * x - c2 * y)

        deg = round(math.degrees(a) % 180.0, 6) % 180.0
        if all(abs(deg - d) > 1e-3 and abs(abs(deg - d) - 180.0) > 1e-3 for d in out) and \
                _outline_maps_onto_itself(pts, refl):
            out.append(deg)
    return tuple(sorted(out))


def half_turn_symmetric(section: Section) -> bool:
    """The section is its own image under a half turn about its centre, (x, y) -> 2 c - (x, y)
    (a round section is), to ``_SYM_TOL_MM``."""
    if section.kind == "round":
        return True
    pts = [tuple(float(c) for c in v) for v in section.outline]
    if not pts:
        return False
    cx, cy = (float(c) for c in section.center_mm)
    return _outline_maps_onto_itself(pts, lambda v: (2.0 * cx - v[0], 2.0 * cy - v[1]))


def _symmetry_words(peg: Section, bore: Section, axis: str) -> str:
    """What the symmetry test says about a non-convex pair and the tilt plane about ``axis``."""
    from arie_cli.ir import tilt_axis_deg

    a = tilt_axis_deg(axis) % 180.0
    peg_lines = mirror_lines_deg(peg)
    common = [d for d in mirror_lines_deg(bore) if any(_same_line(d, e) for e in peg_lines)]
    on = mirror_symmetric(peg, axis) and mirror_symmetric(bore, axis)
    lines = ", ".join(f"{d:.3f}" for d in common) + " deg" if common else "none"
    half = half_turn_symmetric(peg) and half_turn_symmetric(bore)
    return (f"the tilt plane (axis {axis}, {a:.3f} deg) is {'' if on else 'not '}a mirror line of the pair "
            f"(common mirror lines of peg and bore: {lines}; a half turn about the hole axis "
            f"{'maps' if half else 'does not map'} both onto themselves)")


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


def slow_side(yaw_deg, z_mm, span_deg: float, need_mm_rad: float) -> tuple[float, float, float]:
    """``(descending, rising, ratio)``: from the turn 0 of a depth-against-turn curve (``yaw_deg``,
    ``z_mm``: deg, mm) the mean slope (mm/rad) over ``span_deg`` on the side the depth falls
    (the way the push turns the peg) and on the other side (its magnitude), and the ratio of
    their excesses over the friction bound ``need_mm_rad``, (descending - need) / (rising - need)
    (1.0 for a V whose sides are alike, or where no side falls; <= 0 where the descending side does
    not beat friction; 0.0 when the rising side does not).

    The push turns the peg at a rate that grows with that excess (the torque F |dz/dyaw| less
    the contacts' mu F lever): a small ratio is a side that creeps while the other turns fast."""
    y = [float(v) for v in yaw_deg]
    z = [float(v) for v in z_mm]
    k0 = min(range(len(y)), key=lambda i: abs(y[i]))

    def side(sign: int) -> float:
        target = y[k0] + sign * float(span_deg)
        j = min(range(len(y)), key=lambda i: abs(y[i] - target))
        if j == k0 or (y[j] - y[k0]) * sign <= 0:
            return 0.0
        return (z[j] - z[k0]) / math.radians(abs(y[j] - y[k0]))

    left, right = side(-1), side(+1)
    desc, rise = (left, right) if left < right else (right, left)
    if desc >= 0.0:
        return 0.0, min(left, right), 1.0          # no side falls: the push does not turn the peg
    desc, rise = -desc, abs(rise)
    if rise <= need_mm_rad:
        return desc, rise, 0.0
    return desc, rise, (desc - need_mm_rad) / (rise - need_mm_rad)


def weakest_rise(yaw_deg, z_mm) -> tuple[float, float]:
    """The smallest local slope (mm/rad) of each side of a depth-against-turn curve, walking
    outward from its lowest sample (below the minimum, above it): the interval beside the lowest
    sample is left out (it may hold the true minimum between two samples, where the slope is
    anything from 0 up). inf for a side with no such interval. A side whose weakest slope does
    not beat the friction bound has a shelf or a reversal: a probe started beyond it does not turn
    back to the minimum (unseen cross_h: under the cross-tilt one side rises 0.32, jumps, then falls
    at -1.07 mm/rad -- the mean slope over the span, 24.6, hides it)."""
    y = [float(v) for v in yaw_deg]
    z = [float(v) for v in z_mm]
    k = min(range(len(z)), key=lambda i: z[i])

    def side(step: int) -> float:
        idx = list(range(k, -1, -1)) if step < 0 else list(range(k, len(y)))
        slopes = [(z[b] - z[a]) / math.radians(abs(y[b] - y[a])) for a, b in zip(idx[:-1], idx[1:])]
        return min(slopes[1:]) if len(slopes) > 1 else math.inf

    return side(-1), side(+1)


def probe_reading(pair: PairFeatures, axis: str, tilt_deg: float, yaw_deg: float, stable_xy_mm,
                  uncertainty_deg: float, friction: float, lever_mm: float,
                  bias_deg: float = 0.0) -> tuple[str, float, str]:
    """How the two mirrored probes' turns are read: ``("mean" | "largest", hold_s, reason)``.

    Probes given a start turn (``bias_deg``, :func:`probe_bias_deg`: a one-sided V, the
    triangle's) start on the steep side by construction: the mean, the hold
    ``YAW_PROBE_DWELL_S``. Otherwise:

    The analysis' depth against the turn at the +theta probe's pose with the worst cross-tilt
    error in the grip (u (|cos| + |sin|) about the horizontal axis square to the tilt axis,
    errors drawn per axis within +-u) and no yaw error. Where both sides of that V beat the
    friction bound alike (the convex square's corner: the cross-tilt shifts the whole V, by about
    dp / tan(theta)), the mean of the mirrored probes is the yaw error (the shift changes sign
    with the mirror): ``"mean"``, the hold ``YAW_PROBE_DWELL_S``. Where the side the cross-tilt
    makes the peg descend is much less steep than the other (its excess over friction below
    ``YAW_PROBE_SLOW_RATIO`` of the other's: a non-convex pair whose two arms each turn one side
    of the V, one arm lifted), a probe started there creeps away from the yaw (or stays), slowly
    and for as long as it is held, while the mirrored probe starts on its steep side and turns
    fast to the V's knee, which stays at the yaw whatever the cross-tilt: the turn of the larger
    magnitude is the yaw error, read after the short hold ``YAW_PROBE_KNEE_DWELL_S`` that lets a
    steep side finish but not a creep (unseen cross_a, mean after 4 s: 10/20; largest after 2 s:
    20/20; measured in the simulator with the probes' solver converged, see tolerances). The same
    reading where a side of that V has a shelf or a reversal (:func:`weakest_rise` not above the
    friction bound) whatever the mean slopes say (unseen cross_h: mean 13/20, largest 18/20)."""
    import numpy as np

    from arie_cli.cspace.exact import HoleModel, PegModel
    from arie_cli.cspace.heightmap import Orientation, Scene
    from arie_cli.cspace.region import descend
    from arie_cli.ir import tilt_axis_deg
    from arie_cli.tolerances import YAW_PROBE_DWELL_S, YAW_PROBE_KNEE_DWELL_S, YAW_PROBE_SLOW_RATIO

    if bias_deg != 0.0:
        return "mean", YAW_PROBE_DWELL_S, ("the probes start turned onto the V's steep side: the mean of the two "
                                           "turns is the yaw error")
    u = float(uncertainty_deg)
    phi = math.radians(tilt_axis_deg(axis) + 90.0 - float(yaw_deg))   # the cross axis in the peg frame
    c = u * (abs(math.cos(phi)) + abs(math.sin(phi)))
    err = (c * math.cos(phi), c * math.sin(phi), 0.0)
    hole, peg = HoleModel.from_features(pair.hole), PegModel.from_features(pair.peg)
    start = np.array([float(v) for v in stable_xy_mm[:2]])
    n = 6
    turns = [u * k / n for k in range(-n, n + 1)]
    zs = []
    for t in turns:
        sc = Scene(hole, peg, Orientation(axis, float(tilt_deg), float(yaw_deg) + t, err))
        zs.append(float(descend(sc, start, 0.0, xtol=_YAW_PROBE_XTOL_MM)[1]))
    need = float(friction) * float(lever_mm)
    desc, rise, ratio = slow_side(turns, zs, u, need)
    what = (f"with a cross-tilt of {c:.2f} deg in the grip the probe's V falls {desc:.2f} mm/rad on the side the "
            f"peg turns to and rises {rise:.2f} mm/rad on the other (friction bound mu x circumradius "
            f"{need:.2f} mm/rad; excess ratio {ratio:.2f})")
    if not all(math.isfinite(v) for v in zs):
        return "mean", YAW_PROBE_DWELL_S, what + ": the mean of the two turns is the yaw error"
    weak = min(weakest_rise(turns, zs))
    larger = (f"the turn of the larger magnitude (the probe that met its steep side, which ends at the yaw) is "
              f"the yaw error, read after {YAW_PROBE_KNEE_DWELL_S:g} s")
    if ratio < YAW_PROBE_SLOW_RATIO:
        return "largest", YAW_PROBE_KNEE_DWELL_S, (
            what + f": below {YAW_PROBE_SLOW_RATIO:g}, that side creeps; " + larger)
    if weak <= need:
        return "largest", YAW_PROBE_KNEE_DWELL_S, (
            what + f"; but one side of that V does not keep rising from its minimum (a local slope of {weak:.2f} "
            f"mm/rad, not above the friction bound): a probe started beyond it does not turn back; " + larger)
    return "mean", YAW_PROBE_DWELL_S, what + ": the mean of the two turns is the yaw error"


def probes_possible(pair: PairFeatures, axis: str) -> bool:
    """Mirrored yaw probes can be planned for a tilt about ``axis``: a polygon peg in a polygon
    bore, each its own mirror image through the tilt plane (:func:`probe_plan` decides with it;
    the analysis asks it before it looks for a tilt whose (theta_z, z) region is an ARIE)."""
    peg, bore = pair.peg.layers[0].section, (pair.hole.layers[0].section if pair.hole.layers else pair.hole.section)
    if peg.kind == "round" or bore.kind == "round":
        return False
    return mirror_symmetric(peg, axis) and mirror_symmetric(bore, axis)


def probe_plan(pair: PairFeatures, stable_mm, tilt_deg: float, axis: str,
               approach_xy_mm, bias_deg: float = 0.0, yaw_deg: float = 0.0) -> tuple[tuple[Probe, ...], str]:
    """The two mirrored probes of a polygon peg in a polygon bore, from the first stage's stable
    point at ``tilt_deg`` about ``axis`` and its aim point; ``((), reason)`` when the pair has no
    mirror image through the tilt plane (then the mean would not cancel the cross-tilt term).

    The main probe is held at ``yaw_deg`` (the V's minimum) turned by ``bias_deg``; the mirrored
    one at the mirror image of that yaw, -(yaw_deg + bias_deg): the outlines are their own mirror
    images at yaw 0 (:func:`probes_possible` tests them as they are), and the mirror through the
    tilt plane maps a yaw to its negative. (Held at +yaw_deg - bias_deg instead, as before, the
    mirrored probe started 2 yaw_deg off its mirror image and the mean read yaw_deg too much: a
    chamfered triangle whose V's minimum is at -1.00 deg read +1.00 deg with no yaw error.)"""
    peg, bore = pair.peg.layers[0].section, (pair.hole.layers[0].section if pair.hole.layers else pair.hole.section)
    if peg.kind == "round" or bore.kind == "round":
        return (), "no yaw probe: a round peg or bore has no corner to find the yaw on"
    convex = peg.kind == "convex_polygon" and bore.kind == "convex_polygon"
    if not probes_possible(pair, axis):
        if not convex:
            return (), (f"no yaw probe: for this non-convex pair {_symmetry_words(peg, bore, axis)}, so the "
                        "mirrored probe would not cancel the cross-tilt term; its yaw error is not removed")
        return (), (f"no yaw probe: the peg's or the bore's outline is not its own mirror image through the "
                    f"tilt plane (tilt about {axis}), so the mirrored probe would not cancel the cross-tilt "
                    "term; the yaw error is not removed")
    s = tuple(float(v) for v in stable_mm)
    a = tuple(float(v) for v in approach_xy_mm)
    turn = float(yaw_deg) + float(bias_deg)
    main = Probe(float(tilt_deg), (a[0], a[1]), s, float(bias_deg), turn)
    mirrored = Probe(-float(tilt_deg), _mirror(a, axis), _mirror(s, axis), -float(bias_deg) + 0.0, -turn + 0.0)
    what = ("the corner pushed into the mouth's corner" if convex else
            f"the part that enters first pushed into the mouth (non-convex: {_symmetry_words(peg, bore, axis)})")
    reason = (f"yaw probe: {what} at +-{abs(tilt_deg):.2f} deg about {axis} "
              "with the turn about the peg axis free; the mean of the two turns is the yaw error (the "
              "cross-tilt term, about dp / tan(theta), changes sign with the mirror)")
    # the mirrored probe first: the second ends above the stage's own push, which follows
    return (mirrored, main), reason


__all__ = ["Probe", "half_turn_symmetric", "mirror_lines_deg", "mirror_symmetric", "probe_plan", "probe_reading",
           "probes_possible", "slow_side", "weakest_rise"]
