"""The room an inserted peg has to lean in its bore (the simulator's "inserted" verdict), against
closed forms."""

from __future__ import annotations

import math

import pytest

from arie_cli.cspace.testing import polygon_section, round_section
from arie_cli.pipeline import load_pair
from arie_cli.sim.executor import _tilt_room_deg, translation_room_mm


def test_translation_room_of_the_bore_closed_forms():
    """The diameter of the offsets that keep the peg's section inside the bore's: round, 2 (R - r);
    a square of width difference c, its diagonal sqrt(2) c; an equilateral triangle of inradius
    difference d, the side 2 sqrt(3) d of the triangle of offsets."""
    assert translation_room_mm(round_section(9.75), round_section(9.80)) == pytest.approx(0.05, abs=1e-12)
    c = 0.07 * math.cos(math.pi / 4) * 2.0                                 # width difference of the squares
    assert translation_room_mm(polygon_section(4, 6.0), polygon_section(4, 6.07)) == pytest.approx(
        math.sqrt(2.0) * c, abs=1e-9)
    d = (4.12 - 4.0) * math.cos(math.pi / 3)                               # inradius difference
    assert translation_room_mm(polygon_section(3, 4.0), polygon_section(3, 4.12)) == pytest.approx(
        2.0 * math.sqrt(3.0) * d, abs=1e-9)


def test_the_library_square_leans_along_its_diagonal(parts_dir):
    """10.00 in 10.10 over 15 mm: atan(sqrt(2) 0.1 / 15) = 0.540 deg, where the width difference
    alone (the verdict before) allowed 0.382 deg and called pegs at full depth "jammed"; the
    wall guides it above the lifted far corner of its end face, w sin(phi) up (w = the
    diagonal, 14.14 mm): atan(sqrt(2) 0.1 / (15 - w sin 0.540 deg)) = 0.545 deg."""
    pair = load_pair(parts_dir / "square" / "peg.step", parts_dir / "square" / "hole.step")
    gap, w = math.sqrt(2.0) * 0.1, math.sqrt(2.0) * 10.0
    want = math.degrees(math.atan2(gap, 15.0 - w * math.sin(math.atan2(gap, 15.0))))
    assert _tilt_room_deg(pair, -15.0) == pytest.approx(want, abs=2e-4)


def _brute_room(peg, radius, half=0.2, n=1201):
    """Independent: the offsets on a grid that keep every peg vertex inside the circle, and the
    largest distance between two of them (to the grid spacing)."""
    import numpy as np
    from scipy.spatial import ConvexHull

    v = np.asarray(peg.outline, dtype=float)[:, :2]
    g = np.linspace(-half, half, n)
    x, y = np.meshgrid(g, g)
    p = np.stack([x.ravel(), y.ravel()], axis=1)
    ok = np.all(np.linalg.norm(p[:, None, :] + v[None, :, :], axis=2) <= radius, axis=1)
    q = p[ok]
    h = q[ConvexHull(q).vertices]
    d = h[:, None, :] - h[None, :, :]
    return float(np.sqrt((d ** 2).sum(-1)).max()), 2.0 * half / (n - 1)


def test_polygon_peg_in_a_round_bore_room_closed_form_and_grid():
    """A square of circumradius r in a bore of radius R leans widest along an edge normal:
    2 (sqrt(R^2 - r^2/2) - r / sqrt 2) (0.1052 mm for a 6.00 square in an 8.56 bore, where the
    diagonal alone gives 2 (R - r) = 0.0747 and called pegs at full depth leaning 0.52 deg
    "jammed"); a triangle and a hexagon against a grid of offsets."""
    R, r = 4.28, 3.0 * math.sqrt(2.0)
    want = 2.0 * (math.sqrt(R * R - r * r / 2.0) - r / math.sqrt(2.0))
    assert translation_room_mm(polygon_section(4, r), round_section(2 * R)) == pytest.approx(want, abs=1e-9)
    for n, circ, bore_d, phase in ((3, 4.5, 9.10, 0.0), (6, 5.0, 10.12, 0.0), (4, 4.0, 8.2, 17.0), (5, 3.0, 6.1, 5.0)):
        peg = polygon_section(n, circ, phase)
        got = translation_room_mm(peg, round_section(bore_d))
        brute, h = _brute_room(peg, bore_d / 2.0)
        assert got == pytest.approx(brute, abs=2.0 * h), (n, got, brute)
        assert got > bore_d - 2.0 * circ - 1e-12           # at least the room along a corner
    assert translation_room_mm(polygon_section(4, 4.2), round_section(8.3)) == 0.0   # does not fit
