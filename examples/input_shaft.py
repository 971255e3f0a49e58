"""RV reducer task 2 (Li & Qiao 2017, Sec. V): the stepped input shaft (22.5 / 26.5 / 29.5 mm
from the bottom) into the case's 30 mm bore at ONE tilt, as in the paper: the narrow layers
hang in the bore, the push finds the stable contact with the 26.5 mm layer across the mouth,
and the rotate-back carries the peg through the later contacts (the analysis prints why it
chose the tilt; a stage per layer is its fallback).

    python examples/input_shaft.py [OUT_DIR]
"""

import sys

from _common import run

if __name__ == "__main__":
    run("input_shaft", "INSHAFT", sys.argv[1:])
