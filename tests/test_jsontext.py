"""arie_cli.jsontext.dumps writes the text of json.dumps(indent=2, sort_keys=True,
allow_nan=False), character for character, and fails where it fails."""

import json
import random

import numpy as np
import pytest

from arie_cli.jsontext import dumps


def _reference(obj) -> str:
    return json.dumps(obj, indent=2, sort_keys=True, allow_nan=False)


def _value(rng: random.Random, depth: int = 0):
    kinds = 13 if depth < 4 else 7
    k = rng.randrange(kinds)
    if k == 0:
        return rng.random() * 10.0 ** rng.randint(-30, 30) * rng.choice((1, -1))
    if k == 1:
        return rng.randint(-10 ** 20, 10 ** 20)
    if k == 2:
        return rng.choice((None, True, False, -0.0, 0.0, 0))
    if k == 3:
        return "".join(chr(rng.randrange(0, 0x3000)) for _ in range(rng.randrange(6)))
    if k == 4:
        return [rng.random() for _ in range(rng.randrange(4))]
    if k == 5:
        return 1e300 * rng.random()
    if k == 6:
        return []
    if k == 7:
        return [_value(rng, depth + 1) for _ in range(rng.randrange(4))]
    if k == 8:
        return tuple(_value(rng, depth + 1) for _ in range(rng.randrange(3)))
    if k == 9:
        return {f"k{rng.randrange(50)}": _value(rng, depth + 1) for _ in range(rng.randrange(4))}
    if k == 10:                      # an outline: rows of two or three numbers
        n = rng.choice((2, 3))
        return [[rng.choice((rng.random(), rng.randint(-5, 5))) for _ in range(n)]
                for _ in range(rng.randrange(1, 6))]
    if k == 11:                      # rows that are almost an outline
        rows = [[rng.random(), rng.random()] for _ in range(rng.randrange(1, 4))]
        rows.append(rng.choice(([1.0], [True, 2.0], (3.0, 4.0), [], [[1.0], 2.0], [1.0, None])))
        rng.shuffle(rows)
        return rows
    return {}


def test_same_text_as_json_dumps():
    rng = random.Random(12)
    for _ in range(4000):
        obj = _value(rng)
        assert dumps(obj) == _reference(obj)


def test_analysis_like_document():
    pts = [[round(np.cos(a) * 6.81, 6), round(np.sin(a) * 6.81, 6)]
           for a in np.linspace(0.0, 6.0, 5000).tolist()]
    doc = {"schema_version": 1, "units": "mm", "hole": {"top_outline_mm": pts, "axis": [0.0, 0.0, 1.0],
                                                        "through": True, "chamfer_mm": None},
           "pair": {"notes": ["peg insertion end: smallest end layer", "\u00e9\u2013"]}}
    assert dumps(doc) == _reference(doc)


@pytest.mark.parametrize("bad", [
    [float("nan")], {"a": float("inf")}, [[1.0, float("-inf")]], [[1.0, 2.0], [float("nan"), 1.0]],
    [np.float64(1.5)], [[np.float64(1.5), 2.0]], {1: 2}, {"a": {2.5: 1}}, [np.int64(3)],
    {"a": np.bool_(True)}, [set()], [[1.0, 2.0], [object(), 1.0]],
])
def test_values_json_handles_or_rejects_alike(bad):
    try:
        want = _reference(bad)
    except (TypeError, ValueError) as e:
        with pytest.raises(type(e), match="^" + __import__("re").escape(str(e)) + "$"):
            dumps(bad)
    else:
        assert dumps(bad) == want


def test_cycle_is_json_error():
    c: list = []
    c.append(c)
    with pytest.raises(ValueError, match="Circular reference detected"):
        dumps(c)
