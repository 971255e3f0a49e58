"""The height map's candidate selection (cspace.heightmap): the local minima of sampled curve
values and each column's few smallest of them, against the direct computations they replace
(np.roll comparisons; a stable argsort). Exact: both are selections, no arithmetic."""

from __future__ import annotations

import sys

import numpy as np
import pytest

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
