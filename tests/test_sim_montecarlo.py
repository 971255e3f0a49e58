"""Monte Carlo bookkeeping, the executor's verdicts and `arie simulate` end to end (small runs)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from arie_cli.cspace.testing import round_pair
from arie_cli.sim.baseline import intuitive_strategy, required_depth
from arie_cli import ir
from arie_cli.sim.executor import Executor, InitialError, TrialResult, nominal_duration_s, run_trial
from arie_cli.sim.montecarlo import FAILURE_MODES, draw_error, summarize, wilson_interval
from arie_cli.sim.settings import SimSettings
from arie_cli.synthesis import strategy_for


def test_wilson_interval_matches_published_values():
    # Wilson score interval, z = 1.96 (Newcombe 1998, Table I and standard tables)
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == (pytest.approx(0.2366, abs=1e-4), pytest.approx(0.7634, abs=1e-4))
    lo, hi = wilson_interval(50, 50)
    assert lo == pytest.approx(0.9287, abs=1e-4) and hi == 1.0
    lo, hi = wilson_interval(31, 50)
    assert lo < 0.62 < hi


def test_errors_depend_on_seed_and_index_only():
    a = [draw_error(5, i, 1.5, 0.5) for i in range(50)]
    b = [draw_error(5, i, 1.5, 0.5) for i in reversed(range(50))][::-1]
    assert a == b
    assert draw_error(6, 0, 1.5, 0.5) != a[0]
    for e in a:
        assert max(abs(e.dx_mm), abs(e.dy_mm), abs(e.dz_mm)) <= 0.5
        assert max(abs(e.dw_deg), abs(e.dp_deg)) <= 1.5
        assert e.dr_deg == 0.0                       # round pegs: no yaw error
    assert any(draw_error(5, i, 1.5, 0.5, yaw=True).dr_deg != 0.0 for i in range(3))
    # uniform within the bound: the extremes are reached, the mean is near 0
    xs = [draw_error(1, i, 1.5, 0.5).dx_mm for i in range(400)]
    assert max(xs) > 0.45 and min(xs) < -0.45 and abs(sum(xs) / len(xs)) < 0.05


def _result(verdict, t=None, f=1.0, where=""):
    return TrialResult(verdict, 5.0, t, f, 0.0, (0.0, 0.0, 0.0), 0.0, InitialError(), stopped_at=where)


def test_summary_says_where_the_failures_stopped():
    s = summarize([_result("inserted", 4.0, where="depth_check (stage 1)"),
                   _result("jammed", where="rotate_back (stage 1)"),
                   _result("jammed", where="rotate_back (stage 1)"),
                   _result("slipped_off", where="depth_check (stage 2)")])
    assert s.to_dict()["stopped_at"] == {"jammed at rotate_back (stage 1)": 2,
                                         "slipped_off at depth_check (stage 2)": 1}


def test_summary_counts_modes_and_median_of_successes():
    s = summarize([_result("inserted", 4.0, 3.0), _result("inserted", 6.0, 9.0), _result("jammed", f=20.0),
                   _result("inserted", 5.0), _result("slipped_off")])
    d = s.to_dict()
    assert set(d) == {"trials", "successes", "failures", "stopped_at", "max_force_n", "median_time_s"}
    assert d["trials"] == 5 and d["successes"] == 3
    assert d["failures"] == {m: (1 if m in ("jammed", "slipped_off") else 0) for m in FAILURE_MODES}
    assert d["max_force_n"] == 20.0 and d["median_time_s"] == 5.0


def _short_pair(chamfer=None):
    # a generous pair in a short bore keeps each trial to a second or two
    return round_pair(9.6, 9.8, depth=4.0, peg_length=20.0, chamfer=chamfer)


def test_rotation_turns_about_the_tcp_and_lasts_as_long_as_the_move():
    """A rotate-back step turns the peg about O_p (the program's TCP), not about the grip point
    40 mm up: in free space, 10 deg back to 0 leaves O_p within 10 um laterally (a turn about
    the grip would swing it 40 sin 10 deg = 6.9 mm). A pose 3 mm lower makes the move last
    3 mm / 2 mm/s = 1.5 s or 10 deg / 5 deg/s = 2 s, whichever is longer."""
    pair = round_pair(11.94, 12.00, depth=15.0, peg_length=40.0)
    strat = strategy_for(pair)
    ex = Executor(strat, SimSettings(friction=0.1), InitialError())
    try:
        start = ir.Pose.from_tilt(0.0, 0.0, 30.0, "x", 10.0, 0.0)
        ex.teleport(start)
        ex.wrist.set_float(True, True)
        t0 = ex.t
        ex._rotate([ir.Pose.from_tilt(0.0, 0.0, 27.0, "x", 0.0, 0.0)], 5.0, 20.0)
        assert ex.t - t0 == pytest.approx(max(10.0 / 5.0, 3.0 / 2.0), abs=2e-3)
        for _ in range(round(0.5 / ex.settings.time_step_s)):   # the compliant grip's lag (0.2 mm at O_p) settles
            ex.step()
        st = ex.wrist.state()
        assert abs(st.op_mm[0]) < 0.01 and abs(st.op_mm[1]) < 0.01
        assert st.tilt_deg < 0.05
        t1 = ex.t
        ex._rotate([ir.Pose.from_tilt(0.0, 0.0, 20.0, "x", 2.0, 0.0)], 5.0, 20.0)
        assert ex.t - t1 == pytest.approx(7.0 / 2.0, abs=2e-3)     # 7 mm at 2 mm/s > 0.4 s
    finally:
        ex.scene.close()


def test_error_free_arie_trial_inserts_in_the_programs_nominal_time():
    """No robot error: the ARIE program inserts, and the contact phase lasts what the program's
    speeds say (pushes, rotate-back moves as long as their turn or translation, the final push)
    within 10 %."""
    strat = strategy_for(round_pair(11.94, 12.00, depth=15.0, peg_length=30.0))
    r = run_trial(strat, SimSettings(friction=0.1), InitialError())
    assert r.verdict == "inserted", r.message
    assert r.time_to_insert_s == pytest.approx(nominal_duration_s(strat), rel=0.1)


def test_intuitive_aligned_inserts_and_offset_slips_off():
    arie = strategy_for(_short_pair())
    base = intuitive_strategy(arie)
    z, _ = required_depth(arie)
    assert [type(s).__name__ for s in base.steps][:4] == ["Approach", "SlowDown", "SoftFloatOn", "Push"]
    ok = run_trial(base, SimSettings(), InitialError())
    assert ok.verdict == "inserted", ok.message
    assert ok.final_op_mm[2] <= z + SimSettings().depth_tol_mm
    assert ok.time_to_insert_s is not None and ok.time_to_insert_s > 0
    assert ok.max_penetration_mm < 0.002
    off = run_trial(base, SimSettings(), InitialError(dy_mm=0.4))
    assert off.verdict == "slipped_off", off.message
    assert off.final_op_mm[2] == pytest.approx(0.0, abs=0.01)


def test_chamfer_turns_the_same_offset_into_an_insertion():
    arie = strategy_for(_short_pair(chamfer=(0.6, 0.6)))
    r = run_trial(intuitive_strategy(arie), SimSettings(), InitialError(dy_mm=0.4))
    assert r.verdict == "inserted", r.message


ROOT = Path(__file__).resolve().parent.parent


def _cli(*args, cwd=None):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "arie_cli", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=600, env=env)


@pytest.fixture(scope="module")
def program(tmp_path_factory):
    path = tmp_path_factory.mktemp("prog") / "SHORT.json"
    path.write_text(strategy_for(_short_pair(chamfer=(0.6, 0.6)), name="SHORT").to_json())
    return path


def test_cli_json_is_deterministic_and_has_the_issue_keys(program, tmp_path):
    args = ("simulate", str(program), "--trials", "2", "--seed", "3", "--strategy", "intuitive",
            "--uncertainty-deg", "0.3", "--uncertainty-mm", "0.3", "--json", "-q")
    a = _cli(*args)
    assert a.returncode == 0, a.stderr
    d = json.loads(a.stdout)
    assert set(d) == {"strategy", "seed", "settings"} and d["seed"] == 3
    assert set(d["strategy"]) == {"intuitive"}
    s = d["strategy"]["intuitive"]
    assert set(s) == {"trials", "successes", "failures", "stopped_at", "max_force_n", "median_time_s"}
    assert sum(s["stopped_at"].values()) == 2 - s["successes"]
    assert s["trials"] == 2 and 0 <= s["successes"] <= 2
    assert sum(s["failures"].values()) == 2 - s["successes"]
    b = _cli(*args, "--workers", "2")
    assert b.returncode == 0, b.stderr
    assert b.stdout == a.stdout                      # same seed, same numbers, any worker count


def test_cli_plot_and_text(program, tmp_path):
    png = tmp_path / "fig.png"
    r = _cli("simulate", str(program), "--trials", "1", "--strategy", "intuitive", "--uncertainty-deg", "0",
             "--uncertainty-mm", "0", "--plot", str(png), "-q")
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "intuitive" in r.stdout and "Wilson 95 %" in r.stdout and "1 / 1" in r.stdout
    again = _cli("simulate", str(program), "--trials", "1", "--strategy", "intuitive", "--plot", str(png), "-q")
    assert again.returncode != 0 and "exists" in again.stderr and "Traceback" not in again.stderr


@pytest.mark.parametrize("args, needle", [
    (("simulate", "nope.json"), "no such file"),
    (("simulate", "{prog}", "--strategy", "sideways"), "unknown --strategy"),
    (("simulate", "{bad}"), "bad.json"),
    (("simulate", "{prog}", "--plot", "x.svg"), "PNG"),
])
def test_cli_bad_input_is_one_line(program, tmp_path, args, needle):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "arie-program", "format_version": 1, "steps": [')
    args = [a.format(prog=program, bad=bad) for a in args]
    r = _cli(*args, cwd=tmp_path)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("arie: error:") and needle in lines[0], r.stderr
    assert r.stdout == ""



@pytest.mark.parametrize("args, needle", [
    (("simulate", "{prog}", "--trials", "0"), "Invalid value for '--trials': 0 is outside [1, 100000]"),
    (("simulate", "{prog}", "--trials", "1000000000"), "Invalid value for '--trials': 1000000000 is outside"),
    (("simulate", "{prog}", "--seed", "-1"), "Invalid value for '--seed': -1 is outside [0, 4294967295]"),
    (("simulate", "{prog}", "--friction", "-1"), "Invalid value for '--friction': -1 is outside [0, 2)"),
    (("simulate", "{prog}", "--workers", "0"), "Invalid value for '--workers': 0 is outside [1, 256]"),
    (("simulate", "{prog}", "--uncertainty-mm", "inf"), "Invalid value for '--uncertainty-mm': inf is not a finite"),
])
def test_cli_option_out_of_range_is_a_usage_error(program, tmp_path, args, needle):
    r = _cli(*[a.format(prog=program) for a in args], cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert "Usage: arie simulate" in r.stderr and needle in r.stderr and "internal error" not in r.stderr
    assert r.stdout == ""


def test_a_program_is_simulated_with_the_uncertainty_it_was_designed_for(tmp_path):
    from arie_cli.options import DesignOptions

    opts = DesignOptions(uncertainty_deg=0.4, uncertainty_mm=0.2)
    path = tmp_path / "P.json"
    path.write_text(strategy_for(_short_pair(chamfer=(0.6, 0.6)), opts, name="P").to_json())
    r = _cli("simulate", str(path), "--trials", "1", "--strategy", "intuitive", "--json", "-q")
    assert r.returncode == 0, r.stderr
    st = json.loads(r.stdout)["settings"]
    assert (st["uncertainty_deg"], st["uncertainty_mm"]) == (0.4, 0.2)
    assert st["designed_for"] == opts.to_dict()
    # design options belong to a pair, not to a program that is designed already
    bad = _cli("simulate", str(path), "--tilt", "20", "-q")
    assert bad.returncode == 2 and "designed already" in bad.stderr, bad.stderr


def test_a_pair_is_designed_for_the_uncertainty_it_is_simulated_with(monkeypatch, tmp_path):
    """`arie simulate PEG HOLE --uncertainty-mm U` compiles the program for U (and the given
    friction), unless --design-uncertainty-mm says otherwise."""
    import arie_cli.pipeline as pipeline
    import arie_cli.synthesis as synthesis
    from arie_cli.sim import simulate

    seen = []

    class Stop(Exception):
        pass

    def fake_strategy_for(pair, options=None, **_kw):
        seen.append(options)
        raise Stop

    monkeypatch.setattr(pipeline, "load_pair", lambda *a, **k: _short_pair())
    monkeypatch.setattr(synthesis, "strategy_for", fake_strategy_for)
    with pytest.raises(Stop):
        simulate(tmp_path / "peg.stl", tmp_path / "hole.stl", trials=1, uncertainty_deg=0.7, uncertainty_mm=0.9,
                 friction=0.2)
    assert (seen[-1].uncertainty_deg, seen[-1].uncertainty_mm, seen[-1].friction) == (0.7, 0.9, 0.2)
