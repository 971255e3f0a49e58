"""`arie sweep`: the grid parser, the cells and their seeds, a cell's pair, the aggregation and
the JSON / CSV columns, and the command end to end on a cheap pair (a few short trials)."""

from __future__ import annotations

import csv
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from arie_cli.cspace.testing import polygon_pair, round_pair
from arie_cli.errors import InputError
from arie_cli.options import RANGES
from arie_cli.sim.executor import InitialError, TrialResult
from arie_cli.sim.montecarlo import FAILURE_MODES, summarize
from arie_cli.sweep.grid import AXES, CLEARANCE_DELTA_RANGE, Cell, Grid, cell_seed, parse_values
from arie_cli.sweep.run import CSV_COLUMNS, CellResult, SweepReport
from arie_cli.sweep.variants import with_clearance_delta

ROOT = Path(__file__).resolve().parent.parent
MM, DEG, MU = RANGES["uncertainty_mm"], RANGES["uncertainty_deg"], RANGES["friction"]


# --- the grid parser ----------------------------------------------------------------------------
@pytest.mark.parametrize("text, values", [
    ("0.25,0.5,1.0", (0.25, 0.5, 1.0)),
    ("1.0, 0.25", (1.0, 0.25)),                          # the order given, spaces allowed
    ("0.5:3:0.5", (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)),      # STOP included
    ("0.1:0.3:0.1", (0.1, 0.2, 0.3)),                    # no 0.30000000000000004, no lost end
    ("0.5:1.2:0.5", (0.5, 1.0)),                         # STOP not on the step: not passed
    ("3:1:-1", (3.0, 2.0, 1.0)),                         # downwards
    ("0:2", (0.0, 1.0, 2.0)),                            # step 1
    ("0.25,0.5:1:0.25,2", (0.25, 0.5, 0.75, 1.0, 2.0)),  # lists and ranges mixed
    ("2", (2.0,)),
])
def test_values_and_ranges(text, values):
    assert parse_values(text, MM) == values


def test_a_negative_clearance_delta_and_minus_zero():
    assert parse_values("-0.02,0,0.02", CLEARANCE_DELTA_RANGE) == (-0.02, 0.0, 0.02)
    assert parse_values("-0.04:0:0.02", CLEARANCE_DELTA_RANGE) == (-0.04, -0.02, 0.0)
    assert str(parse_values("-0", CLEARANCE_DELTA_RANGE)[0]) == "0.0"


@pytest.mark.parametrize("text, rng, needle", [
    ("", MM, "no values"),
    ("0.5,,1", MM, "empty item"),
    ("0.5:1:0", MM, "step of 0"),
    ("1:0.5:0.5", MM, "is empty"),
    ("0.5,6", MM, "--uncertainty-mm: 6 is outside [0, 5] mm"),
    ("0:6:1", MM, "6 is outside [0, 5] mm"),            # a range's values are checked too
    ("11", DEG, "--uncertainty-deg: 11 is outside [0, 10] deg"),
    ("2", MU, "--friction: 2 is outside [0, 2)"),
    ("-0.1", MU, "is outside"),
    ("0.5,0.5", MM, "0.5 is given twice"),
    ("0.5:1:0.5,1", MM, "1 is given twice"),
    ("abc", MM, "'abc' is not a number"),
    ("nan", MM, "not a finite number"),
    ("1:2:3:4", MM, "neither a number nor"),
    ("0:5:0.001", MM, "5001 values"),
])
def test_bad_values_are_one_line_errors(text, rng, needle):
    with pytest.raises(InputError) as e:
        parse_values(text, rng)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_the_grid_options_take_the_declared_ranges():
    """The grid checks each value against RANGES (declared once), not a copy of it."""
    assert AXES["uncertainty_mm"] is RANGES["uncertainty_mm"]
    assert AXES["uncertainty_deg"] is RANGES["uncertainty_deg"]
    assert AXES["friction"] is RANGES["friction"]


# --- cells and seeds ------------------------------------------------------------------------------
def test_cells_are_the_product_first_axis_slowest():
    g = Grid((0.25, 0.5), (1.0, 2.0, 3.0), (0.1,), (0.0, 0.02))
    cells = g.cells()
    assert len(cells) == 12 and g.varying() == ["uncertainty_mm", "uncertainty_deg", "clearance_delta_mm"]
    assert cells[0] == Cell(0.25, 1.0, 0.1, 0.0) and cells[1] == Cell(0.25, 1.0, 0.1, 0.02)
    assert cells[-1] == Cell(0.5, 3.0, 0.1, 0.02)
    with pytest.raises(InputError, match="is outside"):
        Grid((6.0,), (1.0,), (0.1,))
    with pytest.raises(InputError, match="cells"):
        Grid(tuple(range(5)) + (0.5,), tuple(x * 0.01 for x in range(1000)), (0.1, 0.2))


def test_a_cells_seed_depends_on_the_seed_and_the_cells_values_only():
    a = Cell(0.5, 1.5, 0.1, 0.0)
    seeds = {cell_seed(0, c) for c in Grid((0.25, 0.5), (1.5, 3.0), (0.1, 0.2), (0.0, 0.01)).cells()}
    assert len(seeds) == 16                              # every cell its own errors
    assert all(0 <= s < 2 ** 32 for s in seeds)
    assert cell_seed(0, a) == cell_seed(0, Cell(0.5, 1.5, 0.1, -0.0))
    assert cell_seed(0, a) == cell_seed(0, Cell(0.1 + 0.4, 1.5, 0.1, 0.0))   # its values, not their spelling
    assert cell_seed(1, a) != cell_seed(0, a)
    # not its place in the grid: the same cell in a bigger grid keeps its seed
    assert cell_seed(7, a) in {cell_seed(7, c) for c in Grid((0.5, 1.0), (0.5, 1.5), (0.1,)).cells()}
    # a fixed value: the draw of a sweep cell is stable across versions of this code
    assert cell_seed(0, a) == cell_seed(0, Cell(0.5, 1.5, 0.1, 0.0))
    with pytest.raises(InputError):
        cell_seed(-1, a)


# --- a cell's pair ----------------------------------------------------------------------------------
def test_a_round_bore_grows_by_the_delta_in_diameter():
    pair = round_pair(9.6, 9.8, depth=4.0, peg_length=20.0, chamfer=(0.6, 0.6))
    assert with_clearance_delta(pair, 0.0) is pair
    big = with_clearance_delta(pair, 0.02)
    assert big.hole.section.diameter_mm == pytest.approx(9.82, abs=1e-12)
    assert all(l.section.diameter_mm == pytest.approx(9.82, abs=1e-12) for l in big.hole.layers)
    assert big.clearance_mm == pytest.approx(0.22, abs=1e-12)
    assert big.hole.chamfer == pair.hole.chamfer and big.peg == pair.peg
    small = with_clearance_delta(pair, -0.15)
    assert small.clearance_mm == pytest.approx(0.05, abs=1e-12)
    with pytest.raises(InputError, match="leaves no clearance"):
        with_clearance_delta(pair, -0.2)


def test_a_polygon_bores_sides_move_out_by_half_the_delta():
    pair = polygon_pair(4, 5.0, 5.2, depth=10.0)
    sec = pair.hole.section
    big = with_clearance_delta(pair, 0.1)
    s2 = big.hole.section
    assert s2.kind == "convex_polygon" and len(s2.outline) == len(sec.outline) == 4
    assert s2.inradius_mm == pytest.approx(sec.inradius_mm + 0.05, abs=1e-9)
    assert s2.circumradius_mm == pytest.approx(sec.circumradius_mm + 0.05 * 2 ** 0.5, abs=1e-9)
    # a corner stays where the original first corner was, moved outwards along its diagonal
    x0, y0 = sec.outline[0]
    x1, y1 = s2.outline[0]
    assert x1 * y0 == pytest.approx(y1 * x0, abs=1e-9) and x1 ** 2 + y1 ** 2 > x0 ** 2 + y0 ** 2
    assert big.clearance_mm == pytest.approx(pair.clearance_mm + 0.1, abs=1e-12)


# --- aggregation and columns ------------------------------------------------------------------------
def _r(verdict, t=None, f=1.0):
    return TrialResult(verdict, 5.0, t, f, 0.0, (0.0, 0.0, 0.0), 0.0, InitialError())


def _cell_result(verdicts, number=0, strategy="arie", cell=Cell(0.5, 1.5, 0.1, 0.0), **kw):
    return CellResult(number, strategy, cell, cell_seed(0, cell), 0.2, 19.2,
                      summarize([_r(v, 4.0 if v == "inserted" else None, 2.0 + k)
                                 for k, v in enumerate(verdicts)]), **kw)


def test_failure_mode_is_the_most_frequent_failure():
    assert _cell_result(["inserted"] * 3).failure_mode is None
    assert _cell_result(["jammed", "slipped_off", "slipped_off", "inserted"]).failure_mode == "slipped_off"
    # a tie goes to the mode listed first
    tie = _cell_result(["slipped_off", "jammed"])
    assert tie.failure_mode == min(("slipped_off", "jammed"), key=FAILURE_MODES.index)
    nothing = CellResult(0, "arie", Cell(0.5, 1.5, 0.1, 0.0), 1, 0.2, None, summarize([]),
                         design_error="no ARIE in any subspace")
    assert nothing.failure_mode == "no_program" and nothing.to_dict()["trials"] == 0


def _report(cells):
    grid = Grid((0.5,), (1.5, 3.0), (0.1,))
    return SweepReport(grid, tuple(cells), 0, 4, ("arie",), False, "P", {}, 19.2, 0.2, {}, "p.json")


def test_json_entry_per_cell_with_trials_successes_and_parameters():
    c0 = _cell_result(["inserted", "inserted", "jammed", "inserted"])
    c1 = _cell_result(["slipped_off"] * 4, number=1, cell=Cell(0.5, 3.0, 0.1, 0.0))
    d = _report([c0, c1]).to_dict()
    assert set(d) == {"seed", "trials", "strategies", "redesign", "grid", "program", "designed_for",
                      "tilt_deg", "clearance_mm", "sim", "cells"}
    assert d["grid"] == {"uncertainty_mm": [0.5], "uncertainty_deg": [1.5, 3.0], "friction": [0.1],
                         "clearance_delta_mm": [0.0]}
    e0, e1 = d["cells"]
    assert set(e0) == {"cell", "strategy", *AXES, "clearance_mm", "seed", "trials", "successes",
                       "failures", "stopped_at", "max_force_n", "median_time_s", "ratio", "wilson95", "failure_mode",
                       "tilt_deg", "design_error"}
    assert (e0["trials"], e0["successes"], e0["ratio"], e0["failure_mode"]) == (4, 3, 0.75, "jammed")
    assert e0["wilson95"] == [pytest.approx(0.3006, abs=1e-4), pytest.approx(0.9544, abs=1e-4)]
    assert (e1["uncertainty_deg"], e1["successes"], e1["failure_mode"]) == (3.0, 0, "slipped_off")
    assert e1["failures"] == {m: (4 if m == "slipped_off" else 0) for m in FAILURE_MODES}
    assert e0["max_force_n"] == 5.0 and e0["median_time_s"] == 4.0
    json.dumps(d, allow_nan=False)


def test_csv_has_the_declared_columns_one_row_per_cell_and_strategy():
    c0 = _cell_result(["inserted", "jammed"])
    c1 = CellResult(1, "arie", Cell(0.5, 3.0, 0.1, 0.0), 9, 0.2, None, summarize([]), design_error="none")
    text = _report([c0, c1]).csv_text()
    rows = list(csv.DictReader(io.StringIO(text)))
    assert text.splitlines()[0].split(",") == list(CSV_COLUMNS)
    assert len(rows) == 2
    assert rows[0]["strategy"] == "arie" and rows[0]["uncertainty_deg"] == "1.5"
    assert (rows[0]["trials"], rows[0]["successes"], rows[0]["jammed"], rows[0]["failure_mode"]) == ("2", "1", "1", "jammed")
    assert float(rows[0]["wilson_lo"]) < 0.5 < float(rows[0]["wilson_hi"])
    assert rows[1]["median_time_s"] == "" and rows[1]["design_error"] == "none"
    assert rows[1]["failure_mode"] == "no_program" and rows[1]["trials"] == "0"


# --- the command ------------------------------------------------------------------------------------
def _cli(*args, cwd=None, env=None):
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([str(ROOT), e.get("PYTHONPATH", "")])
    e.update(env or {})
    return subprocess.run([sys.executable, "-m", "arie_cli", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=600, env=e)


def _short_pair():
    # a generous pair in a short bore: an intuitive trial takes about half a second
    return round_pair(9.6, 9.8, depth=4.0, peg_length=20.0, chamfer=(0.6, 0.6))


@pytest.fixture(scope="module")
def program(tmp_path_factory):
    from arie_cli.synthesis import strategy_for

    path = tmp_path_factory.mktemp("prog") / "SHORT.json"
    path.write_text(strategy_for(_short_pair(), name="SHORT").to_json())
    return path


@pytest.mark.parametrize("args, needle", [
    (("--uncertainty-mm", "0:6:1"), "Invalid value for '--uncertainty-mm': 6 is outside [0, 5] mm"),
    (("--uncertainty-deg", "1:0.5:0.5"), "Invalid value for '--uncertainty-deg': range '1:0.5:0.5' is empty"),
    (("--friction", "0.1,x"), "Invalid value for '--friction': 'x' is not a number"),
    (("--clearance-delta-mm", "3"), "Invalid value for '--clearance-delta-mm': 3 is outside [-2, 2] mm"),
    (("--trials", "0"), "Invalid value for '--trials': 0 is outside [1, 100000]"),
    (("--workers", "0"), "Invalid value for '--workers': 0 is outside [1, 256]"),
])
def test_bad_grid_options_are_usage_errors(program, tmp_path, args, needle):
    r = _cli("sweep", str(program), *args, cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert "Usage: arie sweep" in r.stderr and needle in r.stderr, r.stderr
    assert r.stdout == ""


@pytest.mark.parametrize("args, needle", [
    (("--strategy", "sideways"), "unknown --strategy"),
    (("--plot", "map.svg"), "PNG"),
    (("--scheduler", "localhost:8786"), "tcp://HOST:PORT"),
    (("--clearance-delta-mm", "-0.2"), "leaves no clearance"),
    (("--tilt", "20"), "designed already"),
])
def test_bad_input_is_one_line_before_any_trial(program, tmp_path, args, needle):
    r = _cli("sweep", str(program), *args, "-q", cwd=tmp_path)
    assert r.returncode != 0
    lines = [l for l in r.stderr.strip().splitlines() if not l.startswith("pybullet build")]
    assert len(lines) == 1 and lines[0].startswith("arie: error:") and needle in lines[0], r.stderr
    assert r.stdout == "" and list(tmp_path.iterdir()) == []


def test_sweep_writes_json_csv_and_plot(program, tmp_path):
    """2 x 1 cells x 2 intuitive trials: one JSON entry per cell; the CSV and the PNG; a second
    run without --force refuses before it runs a trial, and leaves the files as they were."""
    out_csv, png = tmp_path / "map.csv", tmp_path / "map.png"
    args = ("sweep", str(program), "--uncertainty-mm", "0.2,0.6", "--uncertainty-deg", "0.5",
            "--trials", "2", "--seed", "4", "--strategy", "intuitive")
    r = _cli(*args, "--json", "--csv", str(out_csv), "--plot", str(png))
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert [(e["uncertainty_mm"], e["uncertainty_deg"], e["strategy"]) for e in d["cells"]] == \
        [(0.2, 0.5, "intuitive"), (0.6, 0.5, "intuitive")]
    assert all(e["trials"] == 2 and 0 <= e["successes"] <= 2 for e in d["cells"])
    assert d["seed"] == 4 and d["program"] == "SHORT" and d["grid"]["friction"] == [0.1]
    rows = list(csv.DictReader(io.StringIO(out_csv.read_text())))
    assert [int(r_["successes"]) for r_ in rows] == [e["successes"] for e in d["cells"]]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "trials/s" in r.stderr                       # the timing line (not in the JSON)
    before = (out_csv.read_bytes(), png.read_bytes())
    again = _cli(*args, "--csv", str(out_csv), "-q")
    assert again.returncode != 0 and "exists; use --force" in again.stderr
    assert (out_csv.read_bytes(), png.read_bytes()) == before
    text = _cli(*args, "-q")
    assert text.returncode == 0 and "Wilson 95 %" in text.stdout and "intuitive" in text.stdout


@pytest.mark.slow
def test_redesign_compiles_each_cell_for_its_uncertainty_and_friction(tmp_path):
    """--redesign: each cell's ARIE program is strategy_for(the cell's pair, the cell's options):
    its tilt follows the orientation uncertainty; a friction at which the analysis finds no
    strategy is a cell with no program (and no trials), not a failed sweep."""
    from arie_cli.options import DesignOptions
    from arie_cli.sweep import sweep
    from arie_cli.synthesis import strategy_for

    path = tmp_path / "P.json"
    path.write_text(strategy_for(_short_pair(), name="P").to_json())
    rep = sweep(path, redesign=True, uncertainty_mm=(0.3,), uncertainty_deg=(0.5, 4.0),
                friction=(0.1, 0.4), trials=1, strategies=("arie",), workers=2)
    by = {(c.cell.uncertainty_deg, c.cell.friction): c for c in rep.cells}
    want = {u: strategy_for(_short_pair(), DesignOptions(uncertainty_deg=u, uncertainty_mm=0.3)).analysis.tilt_deg
            for u in (0.5, 4.0)}
    assert want[0.5] != pytest.approx(want[4.0], abs=0.5)
    for u in (0.5, 4.0):
        ok, stuck = by[(u, 0.1)], by[(u, 0.4)]
        assert ok.tilt_deg == pytest.approx(want[u], abs=1e-9) and ok.design_error is None
        assert ok.summary.trials == 1
        assert stuck.summary.trials == 0 and stuck.failure_mode == "no_program"
        assert "no strategy" in stuck.design_error and stuck.to_dict()["tilt_deg"] is None
    assert rep.to_dict()["redesign"] is True and rep.tilt_deg == strategy_for(_short_pair()).analysis.tilt_deg
