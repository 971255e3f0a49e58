"""Deterministic JSON text, fast: :func:`dumps` is ``json.dumps(obj, indent=2, sort_keys=True,
allow_nan=False)`` character for character.

With an indent the standard library encodes in pure Python, one generator step per value: the
analysis document of a fine mesh (outlines of 10^4 points) took 0.04 s. Here plain JSON values
-- dicts with string keys, lists, tuples, str, int, float, bool, None, each of exactly those
types -- are joined as whole strings, lists of plain numbers in one pass. Anything else (a NaN,
a numpy scalar, a non-string key, a cycle) is handed to ``json.dumps`` itself, so every value
and every error is the standard library's.
"""

from __future__ import annotations

import json
from json.encoder import encode_basestring_ascii

__all__ = ["dumps"]

_INF = float("inf")
_float_repr = float.__repr__
_int_repr = int.__repr__


class _NotPlain(Exception):
    """A value the fast path leaves to ``json.dumps``."""


def dumps(obj) -> str:
    """``json.dumps(obj, indent=2, sort_keys=True, allow_nan=False)``, the same text."""
    try:
        return _encode(obj, "\n")
    except (_NotPlain, RecursionError):
        return json.dumps(obj, indent=2, sort_keys=True, allow_nan=False)


def _number(v) -> str:
    t = type(v)
    if t is float:
        if v != v or v == _INF or v == -_INF:
            raise _NotPlain
        return _float_repr(v)
    if t is int:
        return _int_repr(v)
    raise _NotPlain


_NUMBERS = frozenset((float, int))
_ROWS = frozenset((list, tuple))


def _rows(o, nl: str) -> str | None:
    """A list of equally long, non-empty lists of plain numbers (an outline's points) as the
    text of its items joined, in one formatting pass; None if ``o`` is not such a list."""
    k = len(o[0])
    if k == 0 or set(map(len, o)) != {k} or not _NUMBERS.issuperset(
            map(type, [x for v in o for x in v])):
        return None
    inner = nl + "  "
    row = "[" + inner + ("," + inner).join(["%r"] * k) + nl + "]"
    text = ("," + nl).join(map(row.__mod__, map(tuple, o)))
    if "n" in text:                 # nan, inf: not JSON (allow_nan=False); json says so
        raise _NotPlain
    return text


def _encode(o, nl: str) -> str:
    """``o`` as JSON text; ``nl``: a newline and the indent of the line ``o`` starts on."""
    t = type(o)
    if t is str:
        return encode_basestring_ascii(o)
    if t is float or t is int:
        return _number(o)
    if o is None:
        return "null"
    if o is True:
        return "true"
    if o is False:
        return "false"
    if t is list or t is tuple:
        if not o:
            return "[]"
        inner = nl + "  "
        if _NUMBERS.issuperset(map(type, o)):
            body = map(_number, o)
        elif _ROWS.issuperset(map(type, o)):
            rows = _rows(o, inner)
            if rows is not None:
                return "[" + inner + rows + nl + "]"
            body = (_encode(v, inner) for v in o)
        else:
            body = (_encode(v, inner) for v in o)
        return "[" + inner + ("," + inner).join(body) + nl + "]"
    if t is dict:
        if not o:
            return "{}"
        if not all(type(k) is str for k in o):
            raise _NotPlain
        inner = nl + "  "
        return "{" + inner + ("," + inner).join(
            encode_basestring_ascii(k) + ": " + _encode(v, inner)
            for k, v in sorted(o.items())) + nl + "}"
    raise _NotPlain
