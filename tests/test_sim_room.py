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
    alone (the verdict before) allowed 0.382 deg and called pegs at full depth "jammed"."""
    pair = load_pair(parts_dir / "square" / "peg.step", parts_dir / "square" / "hole.step")
    want = math.degrees(math.atan2(math.sqrt(2.0) * 0.1, 15.0))
    assert _tilt_room_deg(pair, -15.0) == pytest.approx(want, abs=2e-4)
