"""The z* kernel against brute force: each curve's minimum of B sampled 100,000 times along the
curve (a lower bound of the exact minimum's z*, within the dense spacing x the slope above it).

The kernel leaves out what cannot change the maximum (pieces whose shadow cannot reach a
curve, terms whose bound is below z* so far); these tests check that nothing it leaves out was
a contact: its z* is never below the brute-force value by more than 1e-6 mm, nor above it by
more than the dense sampling's own error (1e-3 mm)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from arie_cli.cspace import Orientation, Scene
from arie_cli.cspace.testing import make_pair, polygon_section, round_pair, round_section, stepped_pair
from arie_cli.features.model import Section

DENSE = 100_000


def _dense_zstar(scene: Scene, qx: np.ndarray, qy: np.ndarray) -> np.ndarray:
    out = np.full(len(qx), -np.inf)
    s = np.arange(DENSE) / DENSE
    for curve, h in scene.hole.curves:
        x, y = curve.point(s)
        for i in range(len(qx)):
            out[i] = max(out[i], h - float(scene.peg.lower_sep(x, y, qx[i], qy[i]).min()))
    scene._extreme_terms(qx, qy, True, out)       # the peg's corners and end circles
    return out


def _points(scene: Scene, n: int, spread: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    low = scene.peg.lowest_point()
    r = spread * scene.hole.mouth.rmax
    return rng.uniform(-r, r, n) - low[0], rng.uniform(-r, r, n) - low[1]


def _check(scene: Scene, qx, qy):
    z = scene.zstar(qx, qy, fine=True)
    ref = _dense_zstar(scene, qx, qy)
    both = np.isfinite(ref)
    assert np.array_equal(np.isfinite(z), both)
    d = z[both] - ref[both]
    assert d.min() >= -1e-6, f"z* misses a contact by {-d.min() * 1e3:.4f} um"
    assert d.max() <= 1e-3


def _keyed(radius: float, key_half: float, key_depth: float, n: int = 200) -> Section:
    """A tessellated circle with a rectangular key (outward) of half-width ``key_half`` at +X."""
    a0 = math.asin(key_half / radius)
    arc = [(radius * math.cos(a), radius * math.sin(a))
           for a in np.linspace(a0, 2 * math.pi - a0, n)]
    x_out = radius * math.cos(a0) + key_depth
    pts = [(x_out, key_half)] + arc[1:-1] + [(radius * math.cos(a0), -key_half), (x_out, -key_half)]
    pts = [(radius * math.cos(a0), key_half)] + pts
    pts = pts[1:] + pts[:1]
    return Section(kind="nonconvex", circumradius_mm=x_out, outline=tuple(pts))


def test_keyway_contacts_are_found(parts_dir):
    """The library's keyed shaft at 10 deg: the keyway's long sides (2.4 and 4.1 mm among the
    ring's 0.16 mm edges) are sampled as densely as the ring; sampled at their ends and middle
    only, a contact of the key along them lay between two samples (z* was 70 um low here)."""
    from arie_cli.pipeline import load_pair

    part = parts_dir / "keyed_shaft"
    if not (part / "peg.step").exists():
        pytest.skip("part library not built")
    pair = load_pair(part / "peg.step", part / "hole.step")
    scene = Scene.from_pair(pair, Orientation("x", 10.0))
    _check(scene, *_points(scene, 99, 1.3, 1))


@pytest.mark.parametrize("pair, orientation", [
    (round_pair(9.75, 9.80, chamfer=(0.5, 0.5)), Orientation("x", 19.2)),
    (stepped_pair([7.91, 10.43, 13.17], [6.4, 12.7, 9.3], 13.62, chamfer=(0.9, 0.9)),
     Orientation("x", 12.0)),
    pytest.param(make_pair([polygon_section(4, 4.8)], [30.0], [polygon_section(4, 4.9, 45.0)],
                           [15.0], through=False), Orientation("x", 15.0),
                 marks=pytest.mark.xfail(strict=True, reason=(
                     "known, not from the pruning (the kernel before it gives the same value): "
                     "a contact along a run of the curve shorter than its sample spacing (24 a "
                     "side here) is not bracketed by any sample; z* is 47 um low at one point"))),
    (make_pair([round_section(7.9)], [20.0], [round_section(8.0), round_section(6.0)], [5.0, 10.0]),
     Orientation("y", 8.0, 20.0)),
    (make_pair([_keyed(5.95, 1.9, 1.0)], [30.0], [_keyed(6.0, 2.0, 1.05)], [20.0]),
     Orientation("y", 7.0, 13.0)),
])
def test_left_out_terms_were_not_contacts(pair, orientation):
    scene = Scene.from_pair(pair, orientation)
    _check(scene, *_points(scene, 40, 1.3, 2))
    _check(scene, *_points(scene, 30, 0.1, 3))         # clustered, as a stable-point search asks
