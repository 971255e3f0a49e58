"""Build feature-model pairs directly (no CAD): for tests, benchmarks and examples.

All dimensions in mm, identity ``to_frame`` (the input frame is the part frame).

* ``round_pair(d_peg, d_hole, depth=20.0, chamfer=None, peg_length=30.0, through=True)``
* ``polygon_pair(n, peg_circumradius, hole_circumradius, depth=20.0, chamfer=None, ...)``
  -- regular n-gon peg in a regular n-gon hole (or ``hole_round=True``: in a round hole).
* ``stepped_pair(diameters, lengths, d_hole, depth=60.0)`` -- a stepped shaft (layers from the
  insertion end upward) into one round bore.
* ``make_pair(peg_layers, hole_layers, ...)`` -- the general builder behind them.
* ``three_point_closed_form(r, R, tilt_deg)`` -- arie.md's closed form of the round peg's
  three-point contact: (z0, y0) of O_p.
* ``critical_tilt_deg(r, R)`` -- acos(r / R), the tilt above which that contact exists.
* ``whitney_wedge_depth_mm(d, D, tilt_deg)`` -- Whitney's rigid two-point wedge depth.

The closed forms are test oracles: production code never calls them (the analysis decides).

``chamfer`` is ``(width_mm, depth_mm)`` of the mouth chamfer.
"""

from __future__ import annotations

import math

from arie_cli.features.model import (
    Chamfer, HoleFeatures, Layer, PairFeatures, PegFeatures, Section,
)

IDENTITY = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0))


def round_section(d: float) -> Section:
    return Section(kind="round", diameter_mm=float(d))


def polygon_section(n: int, circumradius: float, phase_deg: float = 0.0) -> Section:
    """Regular n-gon, first corner at ``phase_deg`` from +X, CCW."""
    ph = math.radians(phase_deg)
    pts = tuple((circumradius * math.cos(ph + 2 * math.pi * k / n),
                 circumradius * math.sin(ph + 2 * math.pi * k / n)) for k in range(n))
    return Section(kind="convex_polygon", vertices=n, circumradius_mm=float(circumradius),
                   inradius_mm=float(circumradius * math.cos(math.pi / n)), outline=pts)


def make_pair(peg_sections: list[Section], peg_lengths: list[float], hole_sections: list[Section],
              hole_lengths: list[float], *, through: bool = True,
              chamfer: tuple[float, float] | None = None,
              top_outline: tuple[tuple[float, float], ...] = ()) -> PairFeatures:
    """General builder: peg layers from the insertion end up, hole layers from the mouth down."""
    z = 0.0
    players = []
    for s, l in zip(peg_sections, peg_lengths):
        players.append(Layer(s, z, z + l))
        z += l
    peg = PegFeatures(kind="nonconvex" if any(s.kind == "nonconvex" for s in peg_sections)
                      else peg_sections[0].kind, layers=tuple(players), axis=(0.0, 0.0, 1.0),
                      insertion_end_mm=(0.0, 0.0, 0.0), to_frame=IDENTITY, source="<model>")
    z = 0.0
    hlayers = []
    for s, l in zip(hole_sections, hole_lengths):
        hlayers.append(Layer(s, z, z - l))
        z -= l
    ch = Chamfer(float(chamfer[0]), float(chamfer[1])) if chamfer else None
    hole = HoleFeatures(kind=hole_sections[0].kind, section=hole_sections[0],
                        layers=tuple(hlayers), depth_mm=-z, through=through, chamfer=ch,
                        top_outline=top_outline, axis=(0.0, 0.0, 1.0),
                        mouth_center_mm=(0.0, 0.0, 0.0), to_frame=IDENTITY, source="<model>")
    convex = all(s.kind != "nonconvex" for s in peg_sections + hole_sections)
    p0, h0 = peg_sections[0], hole_sections[0]
    if p0.kind == "round" and h0.kind == "round":
        clearance = h0.diameter_mm - p0.diameter_mm
    else:
        def inner(sec):
            if sec.kind == "round":
                return sec.diameter_mm / 2
            return sec.inradius_mm if sec.inradius_mm is not None else sec.circumradius_mm

        def outer(sec):
            return sec.diameter_mm / 2 if sec.kind == "round" else sec.circumradius_mm
        same_polygon = p0.kind == h0.kind == "convex_polygon" and p0.vertices == h0.vertices
        clearance = 2.0 * (inner(h0) - (inner(p0) if same_polygon else outer(p0)))
    return PairFeatures(peg=peg, hole=hole, convex=convex, clearance_mm=float(clearance))


def round_pair(d_peg: float, d_hole: float, depth: float = 20.0,
               chamfer: tuple[float, float] | None = None, peg_length: float = 30.0,
               through: bool = True) -> PairFeatures:
    return make_pair([round_section(d_peg)], [peg_length], [round_section(d_hole)], [depth],
                     through=through, chamfer=chamfer)


def polygon_pair(n: int, peg_circumradius: float, hole_circumradius: float, depth: float = 20.0,
                 chamfer: tuple[float, float] | None = None, peg_length: float = 30.0,
                 hole_round: bool = False, through: bool = True) -> PairFeatures:
    hs = round_section(2 * hole_circumradius) if hole_round else polygon_section(n, hole_circumradius)
    return make_pair([polygon_section(n, peg_circumradius)], [peg_length], [hs], [depth],
                     through=through, chamfer=chamfer)


def stepped_pair(diameters: list[float], lengths: list[float], d_hole: float,
                 depth: float = 60.0, through: bool = True,
                 chamfer: tuple[float, float] | None = None) -> PairFeatures:
    return make_pair([round_section(d) for d in diameters], list(lengths),
                     [round_section(d_hole)], [depth], through=through, chamfer=chamfer)


def three_point_closed_form(r: float, big_r: float, tilt_deg: float) -> tuple[float, float]:
    """arie.md: three-point contact of a round peg r tilted about X_h over a round hole R:
    (z0, y0) of the end face's centre, mm."""
    th = math.radians(tilt_deg)
    c, s = math.cos(th), math.sin(th)
    y0 = r / c - big_r
    a, b, cc = 1 / c ** 2 - 1, 2 * y0 / c, r * r + y0 * y0 - big_r * big_r
    v = (-b + math.sqrt(b * b - 4 * a * cc)) / (2 * a)
    z0 = -v * s
    return z0, y0 - z0 * math.tan(th)


def critical_tilt_deg(r: float, big_r: float) -> float:
    """arie.md: a round peg r tilted over a round hole R has a three-point contact only above
    acos(r / R) (deg)."""
    return math.degrees(math.acos(min(1.0, r / big_r)))


def whitney_wedge_depth_mm(d: float, big_d: float, tilt_deg: float) -> float:
    """Whitney (1982): a peg of diameter d held rigidly at ``tilt_deg`` in a bore D stops at the
    insertion depth l = (D - d cos t) / tan t (mm); infinite at zero tilt."""
    th = math.radians(tilt_deg)
    if th <= 1e-12:
        return math.inf
    return max(0.0, (big_d - d * math.cos(th)) / math.tan(th))


def square_diagonal_closed_form(big_r_peg: float, big_r_hole: float, tilt_deg: float) -> tuple[float, float]:
    """A square peg (circumradius R_p, corners on the axes) tilted by ``tilt_deg`` about X_h --
    a diagonal -- over a square mouth like it (circumradius R_h): (z0, y0) of O_p at the stable
    contact, frictionless. Derived here from the three contacts: the peg's side edge through its
    lowest corner passes through the mouth's corner (0, -R_h, 0), and the two lower end-face edges
    cross the mouth plane on the rim's sides x +- y = R_h. Both conditions are linear in (y0, z0):
    z0 = sin t (R_p - 2 R_h cos t / (1 + cos t)),  y0 = R_h - R_p + z0 (1 + cos t) / sin t."""
    th = math.radians(tilt_deg)
    c, s = math.cos(th), math.sin(th)
    z0 = s * (big_r_peg - 2.0 * big_r_hole * c / (1.0 + c))
    return z0, big_r_hole - big_r_peg + z0 * (1.0 + c) / s


def prism_radial_reach(outline, length: float, rot, origin, z_lo: float, z_hi: float = 0.0) -> list[float]:
    """For each edge of a prism peg (its side edges and its end-face edges), the largest distance
    from the hole axis of the edge's part with z_lo <= z <= z_hi (hole frame): where the peg can
    touch a round bore over that depth. Edges with no part in that range are left out.
    ``outline``: (n, 2) peg-frame corners, ``rot``: (3, 3) peg -> hole, ``origin``: O_p."""
    import numpy as np

    p = np.asarray(outline, dtype=float)
    rot = np.asarray(rot, dtype=float)
    o = np.asarray(origin, dtype=float)
    bottom = np.column_stack([p, np.zeros(len(p))]) @ rot.T + o
    top = np.column_stack([p, np.full(len(p), float(length))]) @ rot.T + o
    edges = [(bottom[i], top[i]) for i in range(len(p))]
    edges += [(bottom[i], bottom[(i + 1) % len(p)]) for i in range(len(p))]
    out = []
    for a, b in edges:
        # clip the edge to z_lo <= z <= z_hi; the distance from the axis is convex along a
        # line, so its largest value on the clipped segment is at one of its ends
        za, zb = float(a[2]), float(b[2])
        t0, t1 = 0.0, 1.0
        if abs(zb - za) > 1e-15:
            ta, tb = (z_lo - za) / (zb - za), (z_hi - za) / (zb - za)
            t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
        elif not z_lo <= za <= z_hi:
            continue
        if t0 > t1:
            continue
        ends = [a + t * (b - a) for t in (t0, t1)]
        out.append(float(max(np.hypot(q[0], q[1]) for q in ends)))
    return out


def cross_section(span: float, arm: float, phase_deg: float = 0.0) -> Section:
    """A plus-shaped (cross) section: two bars ``span`` long and ``arm`` wide, the first bar
    along ``phase_deg`` from +X (12 corners, CCW). Non-convex."""
    s, a = span / 2.0, arm / 2.0
    raw = ((-a, -s), (a, -s), (a, -a), (s, -a), (s, a), (a, a),
           (a, s), (-a, s), (-a, a), (-s, a), (-s, -a), (-a, -a))
    ph = math.radians(phase_deg)
    c, sn = math.cos(ph), math.sin(ph)
    pts = tuple((c * x - sn * y, sn * x + c * y) for x, y in raw)
    return Section(kind="nonconvex", vertices=12, circumradius_mm=math.hypot(s, a),
                   inradius_mm=math.hypot(a, a), outline=pts)


def cross_pair(span: float, arm: float, clearance: float, depth: float = 15.0,
               phase_deg: float = 0.0, peg_length: float = 30.0, through: bool = False) -> PairFeatures:
    """A cross peg in a cross hole ``clearance`` larger in span and arm width (mm); the pair's
    clearance is that (twice the gap of the centred outlines, as the part index has it)."""
    import dataclasses

    pair = make_pair([cross_section(span, arm, phase_deg)], [peg_length],
                     [cross_section(span + clearance, arm + clearance, phase_deg)], [depth],
                     through=through)
    return dataclasses.replace(pair, clearance_mm=float(clearance))


def prism_zstar_reference(outline, length: float, rot, mouth, x: float, y: float,
                          z_hi: float = 20.0, tol: float = 1e-9) -> float:
    """z* of a prism peg (``outline`` in the peg frame, any simple polygon, ``length`` up Z_p,
    rotated by ``rot`` peg -> hole) over a straight bore of outline ``mouth`` (hole frame, a
    flat top face at z = 0 around it), with O_p over (x, y): the lowest O_p height at which the
    part of the peg below the mouth plane projects inside the mouth -- computed independently
    of the kernel: the outline in shapely's constrained triangles, each triangle's prism cut
    by the plane z = 0 and projected (hull of its corners below and its edges' crossings), the
    union's vertices outside the mouth measured with shapely, bisection in z to ``tol`` mm.
    Valid while the part below the mouth stays above the bore's bottom."""
    import numpy as np
    import shapely
    from shapely.geometry import MultiPoint, Polygon
    from shapely.ops import unary_union

    poly = Polygon(outline)
    tris = [np.asarray(t.exterior.coords)[:-1] for t in shapely.constrained_delaunay_triangles(poly).geoms]
    m = Polygon(mouth)
    rot = np.asarray(rot, dtype=float)
    corners = []
    for t in tris:
        bot = np.column_stack([t, np.zeros(3)])
        top = np.column_stack([t, np.full(3, float(length))])
        corners.append((bot @ rot.T, top @ rot.T))

    def pen(z: float) -> float:
        parts = []
        o = np.array([x, y, z])
        for bot, top in corners:
            b, tp = bot + o, top + o
            pts = [p[:2] for p in np.vstack([b, tp]) if p[2] <= 0.0]
            edges = [(b[i], b[(i + 1) % 3]) for i in range(3)] + \
                    [(tp[i], tp[(i + 1) % 3]) for i in range(3)] + [(b[i], tp[i]) for i in range(3)]
            for p, q in edges:
                if (p[2] - 0.0) * (q[2] - 0.0) < 0.0:
                    u = p[2] / (p[2] - q[2])
                    pts.append((p + u * (q - p))[:2])
            if len(pts) >= 3:
                h = MultiPoint([tuple(v) for v in pts]).convex_hull
                if h.area > 0:
                    parts.append(h)
        if not parts:
            return 0.0
        out = unary_union(parts).difference(m)
        if out.is_empty:
            return 0.0
        geoms = getattr(out, "geoms", [out])
        return max((m.exterior.distance(shapely.Point(c)) for g in geoms if hasattr(g, "exterior")
                    for c in g.exterior.coords), default=0.0)

    lo, hi = -float(length), float(z_hi)
    if pen(hi) > tol:
        raise ValueError("the peg does not clear the mouth at the highest z")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if pen(mid) <= tol else (mid, hi)
    return hi
