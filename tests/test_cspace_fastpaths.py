"""The z* kernel's shortcuts against the direct computations they replace, exactly (they are
selections and comparisons, no arithmetic of their own):

* the height map's candidate selection (cspace.heightmap): the local minima of sampled curve
  values and each column's few smallest of them (np.roll comparisons; a stable argsort);
* the non-convex polygon's point-in-polygon test with its sure discs (cspace.exact): shapely's
  answer at every point, on and near the boundary too."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import arie_cli.cspace.exact as ex
import arie_cli.cspace.heightmap  # noqa: F401  (the module; the package exports a function of that name)

hm = sys.modules["arie_cli.cspace.heightmap"]


def _sets(vals: np.ndarray, n: int) -> list[set]:
    order = np.argsort(vals, axis=0, kind="stable")[:n]
    return [set(order[:, j].tolist()) for j in range(vals.shape[1])]


def _cases():
    rng = np.random.default_rng(12)
    for rows in (1, 2, 3, 5, 48, 257):
        for cols in (1, 7, 300):
            v = rng.integers(0, 6, size=(rows, cols)).astype(float)   # many ties
            v[rng.random(v.shape) < 0.3] = np.inf                     # misses
            v[:, :1] = np.inf                                          # a column no piece reaches
            if cols > 2 and rows > 2:
                v[:, 1] = np.inf
                v[rows // 2, 1] = -1.5                                 # one finite value only
            yield v
            yield rng.normal(size=(rows, cols))                        # no ties


@pytest.mark.parametrize("k", range(12))
def test_local_minima_are_the_rolled_comparisons(k):
    v = list(_cases())[k]
    prev, nxt = np.roll(v, 1, axis=0), np.roll(v, -1, axis=0)
    expect = np.where((v <= prev) & (v <= nxt), v, np.inf)
    got = hm._local_minima(v)
    assert got.shape == expect.shape
    assert np.array_equal(got, expect)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 6])
def test_smallest_is_a_stable_argsorts_first_rows(n):
    for v in _cases():
        if n >= v.shape[0]:
            continue
        masked = hm._local_minima(v)
        before = masked.copy()
        got = hm._smallest(masked, n)
        assert got.shape == (n, v.shape[1])
        assert np.array_equal(masked, before)                         # the input is left as it was
        assert [set(got[:, j].tolist()) for j in range(v.shape[1])] == _sets(masked, n)


def test_smallest_by_argmin_after_the_finite_values_run_out():
    # one finite value at row 3, the rest +inf: the stable order goes on with rows 0, 1, 2
    col = np.full((9, 1), np.inf)
    col[3, 0] = 2.0
    got = hm._smallest_by_argmin(col, 4)
    assert set(got[:, 0].tolist()) == {3, 0, 1, 2}
    # all +inf: the first rows
    got = hm._smallest_by_argmin(np.full((9, 2), np.inf), 3)
    assert [set(got[:, j].tolist()) for j in range(2)] == [{0, 1, 2}] * 2


def _smallest_by_argmin_before(masked: np.ndarray, n: int) -> np.ndarray:
    """heightmap._smallest_by_argmin as it was before its passes ran on a transposed copy."""
    work = masked.copy()
    cols = np.arange(masked.shape[1])
    out = np.empty((n, masked.shape[1]), dtype=np.intp)
    for i in range(n):
        k = np.argmin(work, axis=0)
        if i:
            taken = (out[:i] == k[None, :]).any(axis=0)
            if taken.any():
                tc = np.nonzero(taken)[0]
                free = ~(np.arange(i + 1)[:, None, None] == out[None, :i, tc]).any(axis=1)
                k[tc] = np.argmax(free, axis=0)
        out[i] = k
        if i + 1 < n:
            work[k, cols] = np.inf
    return out


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_smallest_by_argmin_is_the_one_before(n):
    """The transposed passes pick the same rows in the same order as the passes along axis 0
    (ties, +inf runs, NaN and single rows included)."""
    rng = np.random.default_rng(31)
    cases = list(_cases())
    ties = np.round(rng.random((48, 300)) * 4) / 4
    ties[:, :40] = np.inf
    ties[5:9, 50:60] = np.nan
    cases += [ties, np.full((7, 3), np.inf), rng.random((256, 1)), rng.random((3, 500))]
    for v in cases:
        if n >= v.shape[0]:
            continue
        with np.errstate(invalid="ignore"):
            masked = hm._local_minima(v)
        before = masked.copy()
        got = hm._smallest_by_argmin(masked, n)
        assert np.array_equal(masked, before, equal_nan=True)          # the input is left as it was
        assert np.array_equal(got, _smallest_by_argmin_before(masked, n))


def _keyway(n: int = 90) -> np.ndarray:
    """A round bore of radius 6 with a 2 mm wide keyway out to x = 7.5 (CCW, non-convex)."""
    half = math.asin(1.0 / 6.0)
    a = np.linspace(half, 2 * math.pi - half, n)         # from (6 cos h, 1) round to (6 cos h, -1)
    return np.vstack([np.column_stack([6 * np.cos(a), 6 * np.sin(a)]), [[7.5, -1.0], [7.5, 1.0]]])


@pytest.mark.parametrize("shape", ["keyway", "l_shape"])
def test_point_in_polygon_with_sure_discs_is_shapelys(shape):
    if shape == "keyway":
        poly, centre = _keyway(), (0.0, 0.0)
    else:                                  # the centre outside the polygon: no inner disc
        poly = np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 4], [0, 4]], dtype=float)
        centre = (2.0, 2.0)
    if ex.signed_area(poly) < 0:
        poly = poly[::-1]
    curve = ex.Curve(centre, None, poly)
    assert not ex.is_convex(poly)
    rng = np.random.default_rng(5)
    x = rng.uniform(-9, 9, 20_000)
    y = rng.uniform(-9, 9, 20_000)
    # the corners, edge midpoints and points 1e-12 mm either side of the edges
    e = np.roll(poly, -1, axis=0) - poly
    n = np.column_stack([e[:, 1], -e[:, 0]]) / np.hypot(*e.T)[:, None]
    mid = poly + 0.5 * e
    extra = np.vstack([poly, mid, mid + 1e-12 * n, mid - 1e-12 * n])
    x, y = np.concatenate([x, extra[:, 0]]), np.concatenate([y, extra[:, 1]])
    x, y = x[:20_000 + len(extra) // 2 * 2].reshape(2, -1), y[:20_000 + len(extra) // 2 * 2].reshape(2, -1)
    got = curve.contains(x, y)                                    # a 2-d array of points
    prepared = ex._prepared_polygon(poly)
    expect = ex._points_in_polygon(x, y, prepared).reshape(np.shape(got))
    assert got.dtype == bool and np.array_equal(got, expect)
    r_in = curve._sure_discs[2]
    assert (r_in > 5.9) if shape == "keyway" else (r_in == 0.0)
    # a scalar point
    assert bool(curve.contains(np.float64(0.5), np.float64(0.5))) == bool(
        ex._points_in_polygon(np.array([0.5]), np.array([0.5]), prepared)[0])


def test_capture_bisection_skips_rays_whose_bracket_is_a_point():
    """With friction, a ray whose first cell (the axis start) is a stuck start outside the basin
    has the bracket [0, 0]: bisecting it changes nothing, so z* is not evaluated and the edge is
    0 (the value the ten bisection steps would leave)."""
    from arie_cli.cspace.region import HeightGrid, _capture_radius

    class NoZ:
        def zstar(self, *a, **k):
            raise AssertionError("z* evaluated for brackets that are points")

    xs = ys = np.linspace(-1.0, 1.0, 21)
    basin = np.ones((21, 21), dtype=bool)
    basin[10, 10] = False                       # the axis start (lo_off 0: O_p = L_p)
    stuck = np.zeros_like(basin)
    stuck[10, 10] = True
    cap, capped = _capture_radius(NoZ(), HeightGrid(xs, ys, np.zeros((21, 21)), basin), stuck,
                                  (0.0, 0.0, 0.0), 0.3)
    assert cap == 0.0 and not capped


def _minnorm_whole_grid(u, d):
    """The min-norm slope over every cell of the grid (the computation before the flat cells
    were left out), for comparison."""
    tol = 1e-9
    best = np.full(d.shape[1:], np.inf)
    zero_in = (d >= -tol).all(axis=0)

    def feasible(gx, gy):
        return ((u[:, 0, None, None] * gx[None] + u[:, 1, None, None] * gy[None]) <= d + tol).all(axis=0)
    for k in range(len(u)):
        gx, gy = d[k] * u[k, 0], d[k] * u[k, 1]
        best = np.where(feasible(gx, gy) & (d[k] < 1e299), np.minimum(best, np.abs(d[k])), best)
    for k in range(len(u)):
        for m in range(k + 1, len(u)):
            det = u[k, 0] * u[m, 1] - u[k, 1] * u[m, 0]
            if abs(det) < 1e-9:
                continue
            gx = (d[k] * u[m, 1] - d[m] * u[k, 1]) / det
            gy = (u[k, 0] * d[m] - u[m, 0] * d[k]) / det
            ok = feasible(gx, gy) & (d[k] < 1e299) & (d[m] < 1e299)
            best = np.where(ok, np.minimum(best, np.hypot(gx, gy)), best)
    return np.where(zero_in | ~np.isfinite(best), 0.0, best)


def test_minnorm_slope_on_the_cells_off_the_flat_is_the_whole_grids():
    from arie_cli.cspace.region import _minnorm_slope

    ang = np.arange(8) * math.pi / 4
    u = np.column_stack([np.cos(ang), np.sin(ang)])
    # z* of a cone (slope 0.4 about (0.3, -0.2)) with a flat top beyond radius 1 and a crease
    # along x = 0: the one-sided differences of the 8 neighbours on a grid, as _grid_basin forms them
    h = 0.05
    xs = np.arange(-1.5, 1.5 + 1e-9, h)
    gx, gy = np.meshgrid(xs, xs)
    z = np.minimum(0.4 * np.hypot(gx - 0.3, gy + 0.2) + 0.2 * np.abs(gx), 0.6)
    pad = np.pad(z, 1, constant_values=np.inf)
    d = np.empty((8,) + z.shape)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                nb = pad[1 + di:1 + di + z.shape[0], 1 + dj:1 + dj + z.shape[1]]
                k8 = int(round(math.atan2(di, dj) / (math.pi / 4))) % 8
                d[k8] = np.where(np.isfinite(nb), (nb - z) / (h * math.hypot(di, dj)), 1e300)
    got = _minnorm_slope(u, d)
    assert (got == 0).mean() > 0.3                       # the flat top is left out ...
    assert np.array_equal(got, _minnorm_whole_grid(u, d))  # ... and nothing else changes
    # at (-0.3, -0.2), off the crease, the apex and the flat: the gradient is (-0.4 - 0.2, 0),
    # slope 0.6 (one-sided differences over a cell: within 0.05)
    i, j = int(np.argmin(np.abs(xs + 0.2))), int(np.argmin(np.abs(xs + 0.3)))
    assert abs(got[i, j] - 0.6) <= 0.05
    rng = np.random.default_rng(9)
    d2 = rng.normal(size=(8, 13, 17))
    d2[:, :4] = np.abs(d2[:, :4])                         # some cells with 0 in P
    d2[3, 5:7] = 1e300                                    # neighbours off the grid
    assert np.array_equal(_minnorm_slope(u, d2), _minnorm_whole_grid(u, d2))


def test_golden_min_is_the_textbook_section_search():
    """heightmap._golden_min against the golden-section search written out plainly (both
    inner points formed every step, as before they were shared): the same values bit for bit;
    and the minimum of a parabola to the search's own bracket after its steps."""
    from arie_cli.cspace.exact import GOLD
    from arie_cli.tolerances import CSPACE_GOLDEN_ITERS

    def plain(f, lo, hi, start):
        a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
        c = b - GOLD * (b - a)
        d = a + GOLD * (b - a)
        fc, fd = f(c), f(d)
        best = np.minimum(start, np.minimum(fc, fd))
        for _ in range(CSPACE_GOLDEN_ITERS):
            left = fc < fd
            b = np.where(left, d, b)
            a = np.where(left, a, c)
            nc = np.where(left, b - GOLD * (b - a), d)
            nd = np.where(left, c, a + GOLD * (b - a))
            new = np.where(left, nc, nd)
            fnew = f(new)
            fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
            c, d = nc, nd
            best = np.minimum(best, fnew)
        return best

    rng = np.random.default_rng(4)
    centre = rng.uniform(-1, 2, 500)
    f = lambda t: np.abs(np.sin(3 * t - centre)) + 0.1 * (t - centre) ** 2   # noqa: E731
    lo, hi = rng.uniform(-2, 0, 500), rng.uniform(0.5, 3, 500)
    start = np.full(500, np.inf)
    assert np.array_equal(hm._golden_min(f, lo, hi, start), plain(f, lo, hi, start))
    q = lambda t: (t - 0.3) ** 2 + 1.0                                            # noqa: E731
    width = (1.0 - -1.0) * GOLD ** (CSPACE_GOLDEN_ITERS + 1)
    got = hm._golden_min(q, np.array([-1.0]), np.array([1.0]), np.array([np.inf]))[0]
    assert 1.0 <= got <= 1.0 + width ** 2


def test_wrap_unit_is_np_mod_one_bit_for_bit():
    """exact.wrap_unit (s - floor(s)) against np.mod(s, 1.0) on random values near the curve
    parameters, large and tiny ones, random bit patterns and the special values."""
    rng = np.random.default_rng(21)
    special = np.array([0.0, -0.0, 1.0, -1.0, 2.0, -2.0, 0.5, -0.5, 1e-300, -1e-300, 5e-324, -5e-324,
                        -1e-17, -1e-16, 1 - 2 ** -53, -(1 - 2 ** -53), 2.0 ** 52, -2.0 ** 52 - 0.5,
                        2.0 ** 53, -2.0 ** 53, 2.0 ** 60, -2.0 ** 60, np.inf, -np.inf, np.nan])
    bits = rng.integers(-2 ** 62, 2 ** 62, 200_000).view(np.float64)
    for s in (rng.uniform(-3, 3, 500_000), rng.uniform(-1e-3, 1e-3, 100_000),
              rng.standard_normal(100_000) * 1e6, bits, special, rng.uniform(-2, 2, (17, 4, 9))):
        with np.errstate(invalid="ignore"):
            want, got = np.mod(s, 1.0), ex.wrap_unit(s)
        assert got.shape == want.shape
        same = (got.view(np.int64) == want.view(np.int64)) | (np.isnan(got) & np.isnan(want))
        assert same.all(), s[~same][:5]


@pytest.mark.parametrize("part", ["crankshaft", "keyed_shaft", "triangle"])
def test_coarse_heightmap_searches_both_candidates_as_one(part, parts_dir, monkeypatch):
    """The coarse z* searches its two candidate brackets as the rows of one golden-section
    search; searched one after the other (the second from the first's minimum, as before) the
    height map is the same bit for bit -- and so is the fine one, which does not search them."""
    from arie_cli.pipeline import load_pair

    d = parts_dir / part
    if not (d / "peg.step").exists():
        pytest.skip("part library not built")
    pair = load_pair(d / "peg.step", d / "hole.step")
    xs, ys = np.linspace(-1.2, 1.1, 23), np.linspace(-0.9, 1.3, 19)
    o = hm.Orientation("x", 9.0, 4.0, (0.3, -0.2, 0.4))
    new = hm.heightmap(pair, o, xs, ys)
    batched = hm._golden_min

    def one_after_the_other(f, lo, hi, start):
        if np.ndim(lo) == 1:                    # another caller's single search
            return batched(f, lo, hi, start)
        best = start
        for r in range(lo.shape[0]):
            best = batched(f, lo[r], hi[r], best)
        return best[None, :]

    monkeypatch.setattr(hm, "_golden_min", one_after_the_other)
    old = hm.heightmap(pair, o, xs, ys)
    assert np.isfinite(new).any()
    assert np.array_equal(new.view(np.int64), old.view(np.int64))
