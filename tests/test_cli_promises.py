"""The command line's promises (README): a usage error prints click's usage message and exits 2;
every other failure is one line ``arie: error: ...`` with a non-zero exit, no traceback unless
``--debug``, and no partial output. Every test runs the INSTALLED entry point in a subprocess
(typer's CliRunner goes round ``cli.main``, which is where these promises are kept).

Signals and concurrent runs: tests/test_cli_promises_signals.py.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from entry_point import arie_exe

ROOT = Path(__file__).resolve().parent.parent
CRANK = ROOT / "parts" / "crankshaft"
TARGETS = "tp,karel,json"
NAMES = ["CRANKSHA.json", "CRANKSHA.kl", "CRANKSHA.ls"]


def run(*args, env: dict | None = None, timeout: float = 300, **kw) -> subprocess.CompletedProcess:
    full_env = dict(os.environ)
    full_env.pop("SOURCE_DATE_EPOCH", None)
    full_env.pop("ARIE_DEBUG", None)
    full_env.update(env or {})
    kw.setdefault("stdout", subprocess.PIPE)
    kw.setdefault("stderr", subprocess.PIPE)
    return subprocess.run([arie_exe(), *map(str, args)], text=True, env=full_env, timeout=timeout,
                          **kw)


def one_line_error(r: subprocess.CompletedProcess, *words: str, code: int | None = None) -> str:
    """Assert: non-zero exit (or ``code``), exactly one stderr line ``arie: error: ...``
    holding ``words``, no traceback; returns the line."""
    assert r.returncode != 0, (r.returncode, r.stderr)
    if code is not None:
        assert r.returncode == code, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("arie: error: "), lines[0]
    assert "internal error" not in lines[0]
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def listing(d: Path) -> list[str]:
    return sorted(os.listdir(d)) if d.is_dir() else []


def crank_compile(out: Path, *extra, env=None) -> subprocess.CompletedProcess:
    return run("compile", CRANK / "peg.step", CRANK / "hole.step", "-o", out, "--targets", TARGETS,
               *extra, env=env)


@pytest.fixture(scope="module")
def program(tmp_path_factory) -> Path:
    """The crankshaft's JSON program, compiled once for this module."""
    out = tmp_path_factory.mktemp("prog")
    r = crank_compile(out)
    assert r.returncode == 0, r.stderr
    return out / "CRANKSHA.json"


# --- 1. usage errors: click's usage message, exit 2, never an "internal error" -----------------

USAGE_ERRORS = [
    [],                                                     # bare arie: the help, exit 2
    ["nosuch"],                                             # unknown command
    ["--bogus", "parts"],                                   # unknown root option
    ["analyze"],                                            # missing argument
    ["analyze", "--bogus", "x.stl"],                        # unknown option
    ["analyze", "x.stl", "--tilt", "abc"],                  # wrong type (float)
    ["compile"],
    ["compile", "x.stl", "--bogus"],
    ["compile", "x.stl", "--friction", "lots"],
    ["simulate"],
    ["simulate", "x.json", "--trials", "abc"],              # wrong type (int)
    ["simulate", "x.json", "--bogus"],
    ["lint"],                                               # lint: 1 means "errors found"
    ["lint", "--bogus", "x.ls"],
    ["lint", "--max-name", "abc", "x.ls"],
    ["parts", "--bogus"],
    ["parts", "crankshaft", "extra"],                       # too many arguments
    ["schema", "--bogus"],
    ["schema", "extra"],
]


@pytest.mark.parametrize("args", USAGE_ERRORS, ids=lambda a: " ".join(a) or "(bare)")
def test_usage_error_is_usage_message_and_exit_2(args, tmp_path):
    r = run(*args, cwd=tmp_path)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Usage:" in r.stderr, r.stderr
    assert "internal error" not in r.stderr
    assert "Traceback" not in r.stderr
    assert r.stdout == ""
    if args:
        assert "Error:" in r.stderr, r.stderr
    assert listing(tmp_path) == []


@pytest.mark.parametrize("args", [["--debug", "schema"], ["schema", "--debug"],
                                  ["parts", "--debug", "crankshaft"], ["parts", "crankshaft", "--debug"]])
def test_debug_is_accepted_anywhere(args):
    r = run(*args)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip()


def test_debug_after_the_command_shows_the_traceback(tmp_path):
    r = run("analyze", tmp_path / "nope.stl", tmp_path / "hole.stl", "--debug")
    assert r.returncode == 2
    assert "Traceback" in r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith("arie: error: ")


def test_help_still_exits_0():
    r = run("--help")
    assert r.returncode == 0 and "Usage:" in r.stdout


# --- 1. unreadable input files ---------------------------------------------------------------

def test_directory_given_as_a_file(tmp_path):
    d = tmp_path / "part.stl"
    d.mkdir()
    one_line_error(run("analyze", d, CRANK / "hole.stl"), str(d), "directory", code=2)


def _fake_unreadable(tmp_path: Path, path: Path) -> dict:
    """An environment in which ``path`` cannot be opened (EACCES): chmod 000 for a normal
    user; as root (who reads anything) a sitecustomize makes open() refuse that one path."""
    if os.geteuid() != 0:
        path.chmod(0)
        return {}
    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(
        "import builtins, errno, io, os\n"
        f"_p = os.path.realpath({str(path)!r})\n"
        "_open = builtins.open\n"
        "def _deny(f, *a, **k):\n"
        "    if isinstance(f, (str, os.PathLike)) and os.path.realpath(f) == _p:\n"
        "        raise PermissionError(errno.EACCES, 'Permission denied', str(f))\n"
        "    return _open(f, *a, **k)\n"
        "builtins.open = _deny\n"
        "io.open = _deny\n")
    return {"PYTHONPATH": str(site) + os.pathsep + os.environ.get("PYTHONPATH", "")}


@pytest.mark.parametrize("name", ["peg.stl", "peg.step"])
def test_unreadable_input_file(tmp_path, name):
    p = tmp_path / name
    shutil.copy(CRANK / name, p)
    env = _fake_unreadable(tmp_path, p)
    r = run("analyze", p, CRANK / "hole.step", env=env)
    one_line_error(r, str(p), "Permission denied", code=2)


# --- 4. --force onto a directory: fails before touching anything ------------------------------

def test_force_onto_a_directory_touches_nothing(tmp_path):
    out = tmp_path / "out"
    assert crank_compile(out).returncode == 0
    (out / "CRANKSHA.json").unlink()
    (out / "CRANKSHA.json").mkdir()
    before = {n: ((out / n).read_bytes(), (out / n).stat().st_ino)
              for n in ("CRANKSHA.ls", "CRANKSHA.kl")}
    r = crank_compile(out, "--force", "--date", "2030-01-02")
    one_line_error(r, str(out / "CRANKSHA.json"), "directory", code=2)
    assert ".tmp" not in r.stderr
    assert listing(out) == NAMES
    for n, (data, ino) in before.items():
        assert (out / n).read_bytes() == data and (out / n).stat().st_ino == ino, n
    assert (out / "CRANKSHA.json").is_dir()


def test_without_force_an_existing_file_is_refused_and_kept(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "CRANKSHA.kl").write_text("mine\n")
    r = crank_compile(out)
    one_line_error(r, str(out / "CRANKSHA.kl"), "exists; use --force", code=2)
    assert listing(out) == ["CRANKSHA.kl"] and (out / "CRANKSHA.kl").read_text() == "mine\n"


def test_write_error_names_the_target_not_a_temporary(tmp_path):
    """A file size limit (RLIMIT_FSIZE) fails the 68 KB JSON program but not the small .ls/.kl:
    the message names DIR/NAME.json, and nothing is left."""
    resource = pytest.importorskip("resource")
    out = tmp_path / "out"

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))

    r = run("compile", CRANK / "peg.stl", CRANK / "hole.stl", "-o", out, "--targets", TARGETS,
            preexec_fn=limit)      # STL: OpenCASCADE's own temporary files stay out of it
    line = one_line_error(r, str(out / "CRANKSHA.json"), "cannot write", code=2)
    assert ".tmp" not in line
    assert listing(out) == []


def test_output_folder_below_a_file(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    r = crank_compile(f / "sub")
    one_line_error(r, str(f), code=2)


# --- 6. standard output on a full device or a closed pipe -------------------------------------

@pytest.mark.parametrize("args", [["parts"], ["parts", "--json"], ["schema"],
                                  ["analyze", "--json", "--features-only",
                                   str(CRANK / "peg.step"), str(CRANK / "hole.step")]],
                         ids=lambda a: " ".join(a[:2]))
def test_stdout_on_a_full_device(args):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with open("/dev/full", "w") as full:
        r = run(*args, stdout=full)
    one_line_error(r, "<stdout>", "No space left on device", code=2)


@pytest.mark.parametrize("args", [["parts"], ["parts", "--json"], ["schema"]])
def test_stdout_closed_pipe_is_no_traceback(args):
    rfd, wfd = os.pipe()
    os.close(rfd)                          # the reader is gone before anything is written
    try:
        r = run(*args, stdout=wfd)
    finally:
        os.close(wfd)
    assert r.returncode != 0
    assert r.stderr == "", r.stderr        # no traceback, no "Exception ignored"


def test_stdout_closed_fd_is_one_line():
    r = subprocess.run([arie_exe(), "schema"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                       text=True, timeout=120, preexec_fn=lambda: os.close(1))
    one_line_error(r, "<stdout>", code=2)


# --- 6. SOURCE_DATE_EPOCH and --date ----------------------------------------------------------

@pytest.mark.parametrize("value", ["99999999999999", "-5", "abc", "1e3", "3124224000"])
def test_bad_source_date_epoch(tmp_path, value):
    out = tmp_path / "out"
    r = crank_compile(out, env={"SOURCE_DATE_EPOCH": value})
    one_line_error(r, "SOURCE_DATE_EPOCH", code=2)
    assert listing(out) == []


def test_bad_source_date_epoch_does_not_break_other_commands():
    """numpy's f2py (loaded by scipy) calls int(SOURCE_DATE_EPOCH) on import."""
    r = run("analyze", "--features-only", CRANK / "peg.step", CRANK / "hole.step",
            env={"SOURCE_DATE_EPOCH": "abc"})
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""


def test_good_source_date_epoch_is_the_header_date(tmp_path):
    r = crank_compile(tmp_path / "o", env={"SOURCE_DATE_EPOCH": "1700000000"})
    assert r.returncode == 0, r.stderr
    assert "DATE 23-11-14  TIME 22:13:20" in (tmp_path / "o" / "CRANKSHA.ls").read_text()


@pytest.mark.parametrize("date", ["2024-02-31", "2023-02-29", "2024-13-01", "2024-04-31",
                                  "2024-02-29 24:00:00", "2024-01-01 12:60", "1969-12-31",
                                  "2100-01-01", "yesterday"])
def test_bad_date(tmp_path, date):
    out = tmp_path / "out"
    r = crank_compile(out, "--date", date)
    one_line_error(r, "date", code=2)
    assert listing(out) == []


def test_leap_day_is_a_date(tmp_path):
    r = crank_compile(tmp_path / "o", "--date", "2024-02-29 23:59:59")
    assert r.returncode == 0, r.stderr
    assert "DATE 24-02-29  TIME 23:59:59" in (tmp_path / "o" / "CRANKSHA.ls").read_text()


# --- 6. a JSON program given to simulate is validated -----------------------------------------

def _push(d: dict) -> int:
    return next(i for i, s in enumerate(d["steps"]) if s["kind"] == "push")


BAD_PROGRAMS = {
    "nan_speed": (lambda d: d["steps"][0].__setitem__("speed_mm_s", float("nan")),
                  "steps[0].speed_mm_s", "finite"),
    "inf_force": (lambda d: d["steps"][_push(d)].__setitem__("force_cap_n", float("inf")),
                  "force_cap_n", "finite"),
    "nan_pose": (lambda d: d["steps"][0]["target"].__setitem__("x_mm", float("nan")),
                 "steps[0].target.x_mm", "finite"),
    "nan_pair": (lambda d: d["pair"]["peg"].__setitem__("length_mm", float("-inf")),
                 "pair.peg.length_mm", "finite"),
    "zero_push_speed": (lambda d: d["steps"][_push(d)].__setitem__("speed_mm_s", 0),
                        ".speed_mm_s", "> 0"),
    "negative_cell_speed": (lambda d: d["cell"].__setitem__("push_speed_mm_s", -2.0),
                            "cell.push_speed_mm_s", "> 0"),
    "zero_force_cap": (lambda d: d["steps"][_push(d)].__setitem__("force_cap_n", 0.0),
                       "force_cap_n", "> 0"),
    "string_speed": (lambda d: d["steps"][0].__setitem__("speed_mm_s", "fast"),
                     "steps[0].speed_mm_s", "number"),
}


@pytest.mark.parametrize("case", sorted(BAD_PROGRAMS))
def test_bad_json_program_to_simulate(program, tmp_path, case):
    mutate, field, why = BAD_PROGRAMS[case]
    d = json.loads(program.read_text())
    mutate(d)
    p = tmp_path / f"{case}.json"
    p.write_text(json.dumps(d))             # writes NaN / Infinity as JSON's extensions
    r = run("simulate", p, "--trials", "1", "-q", "--strategy", "arie", timeout=120)
    one_line_error(r, str(p), field, why, code=2)


def test_simulate_prints_no_pybullet_banner(program):
    r = run("simulate", program, "--trials", "1", "-q", "--strategy", "arie", timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stderr == "", r.stderr         # no "pybullet build time: ..."


# --- 8. STL: corrupt binary, inches read as mm ------------------------------------------------

def test_binary_stl_with_a_wrong_triangle_count(tmp_path):
    data = bytearray((CRANK / "peg.stl").read_bytes())
    n = int.from_bytes(data[80:84], "little")
    data[80:84] = (n + 7).to_bytes(4, "little")
    p = tmp_path / "peg.stl"
    p.write_bytes(bytes(data))
    line = one_line_error(run("analyze", p, CRANK / "hole.stl"), str(p), "corrupt binary STL", code=2)
    assert "ModuleNotFoundError" not in line


def test_truncated_binary_stl(tmp_path):
    p = tmp_path / "peg.stl"
    p.write_bytes((CRANK / "peg.stl").read_bytes()[:-30])
    one_line_error(run("analyze", p, CRANK / "hole.stl"), str(p), "truncated or corrupt binary STL",
                   code=2)


def test_ascii_stl_with_a_latin1_name_is_read(tmp_path):
    """trimesh decodes non-UTF-8 ASCII STL with charset_normalizer (a declared dependency)."""
    trimesh = pytest.importorskip("trimesh")
    m = trimesh.load(CRANK / "peg.stl")
    text = trimesh.exchange.stl.export_stl_ascii(m)
    p = tmp_path / "peg.stl"
    p.write_bytes(text.replace("solid", "solid caf\xe9 pi\xe8ce", 1).encode("latin-1"))
    r = run("analyze", "--features-only", "--json", p, CRANK / "hole.stl")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["peg"]["layers"]


@pytest.fixture(scope="module")
def inch_pair(tmp_path_factory) -> tuple[Path, Path]:
    trimesh = pytest.importorskip("trimesh")
    d = tmp_path_factory.mktemp("inch")
    for n in ("peg", "hole"):
        m = trimesh.load(CRANK / f"{n}.stl")
        m.apply_scale(1 / 25.4)
        m.export(d / f"{n}.stl")
    return d / "peg.stl", d / "hole.stl"


def test_inch_stl_read_as_mm_gets_a_units_hint(inch_pair, tmp_path):
    peg, hole = inch_pair
    r = run("compile", peg, hole, "-o", tmp_path / "o", "--targets", TARGETS)
    line = one_line_error(r, "mm across", "--units inch")
    assert listing(tmp_path / "o") == []
    ok = run("compile", peg, hole, "-o", tmp_path / "o", "--targets", TARGETS, "--units", "inch")
    assert ok.returncode == 0, ok.stderr
    assert "--units inch" in line


def test_no_units_hint_when_the_units_were_given(inch_pair, tmp_path):
    peg, hole = inch_pair
    r = run("compile", peg, hole, "-o", tmp_path / "o", "--targets", TARGETS, "--units", "mm")
    line = one_line_error(r)
    assert "--units inch" not in line


# --- 8. numpy's RuntimeWarning (inf - inf in the region test) ---------------------------------

@pytest.mark.slow
def test_no_numpy_runtime_warning_on_stderr():
    r = run("analyze", ROOT / "parts" / "input_shaft" / "pair.stl", "--tilt", "1", timeout=600)
    assert r.returncode == 0, r.stderr
    assert "RuntimeWarning" not in r.stderr and r.stderr == "", r.stderr


def test_a_chamfered_non_convex_bore_is_named_as_unsupported(tmp_path):
    """The analysis does not model a mouth chamfer on a non-convex bore (the bevels' ridges at
    the re-entrant corners): one line naming the hole file and the feature, exit 2 (not the
    'no ARIE subspace' of an analysed pair), no output folder."""
    from arie_cli.cad.library import LibraryPart, part_files
    from arie_cli.cad.shapes import Box, Chamfer, HolePart, Peg, Prism, cross

    part = LibraryPart("cross_ch", "cross 12/3 in 12.08/3.08, 0.2 mm chamfer", "", Peg((Prism(cross(12.0, 3.0), 30.0),)),
                       HolePart(Box(30.0, 30.0, 20.0), (Prism(cross(12.08, 3.08), 15.0),), through=False,
                                mouth_chamfer=Chamfer(0.2, 0.2)))
    for rel, data in part_files(part).items():
        (tmp_path / Path(rel).name).write_bytes(data)
    out = tmp_path / "out"
    r = run("compile", tmp_path / "peg.step", tmp_path / "hole.step", "-o", out)
    line = one_line_error(r, str(tmp_path / "hole.step"), "mouth chamfer of a non-convex bore", code=2)
    assert "no ARIE subspace" not in line
    assert not out.exists()
