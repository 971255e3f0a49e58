"""scene.shrunk_pieces_obj_text: the per-process memo returns the text computed from the pieces."""

from __future__ import annotations

import numpy as np

from arie_cli.cspace.testing import round_pair
from arie_cli.sim import scene as sc


def test_memo_is_the_text_of_the_shrunk_pieces_and_follows_its_inputs():
    pair = round_pair(9.75, 9.80, depth=12.0)
    pieces = sc.hole_pieces(pair.hole, pair.clearance_mm)
    sc._SHRUNK_OBJ.clear()
    fresh = sc.pieces_obj_text([sc.shrink_convex(p, 0.001) for p in pieces])
    assert sc.shrunk_pieces_obj_text(pieces, 0.001) == fresh
    assert sc.shrunk_pieces_obj_text(pieces, 0.001) == fresh              # from the memo
    assert len(sc._SHRUNK_OBJ) == 1
    # another margin or a moved piece is another text, not the remembered one
    assert sc.shrunk_pieces_obj_text(pieces, 0.002) == sc.pieces_obj_text(
        [sc.shrink_convex(p, 0.002) for p in pieces])
    moved = [p + np.array([0.0, 0.0, -1e-6]) if k == 3 else p for k, p in enumerate(pieces)]
    assert sc.shrunk_pieces_obj_text(moved, 0.001) != fresh
    assert len(sc._SHRUNK_OBJ) == 3
