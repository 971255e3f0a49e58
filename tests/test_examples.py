"""Every example in examples/ runs and writes its programs."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

EXAMPLES = {
    "crankshaft.py": ("CRANK", "round", 1),
    "input_shaft.py": ("INSHAFT", "stepped", 1),
    "square_peg.py": ("SQUARE", "convex_polygon", 1),
}


@pytest.mark.parametrize("script", sorted(EXAMPLES))
def test_example_runs(script, tmp_path, parts_dir):
    if not (parts_dir / "index.json").exists():
        pytest.skip("part library not built")
    name, case, stages = EXAMPLES[script]
    env = {k: v for k, v in os.environ.items() if k != "SOURCE_DATE_EPOCH"}
    r = subprocess.run([sys.executable, str(ROOT / "examples" / script), str(tmp_path)], capture_output=True,
                       text=True, timeout=120, cwd=tmp_path, env=env)
    assert r.returncode == 0, r.stderr
    assert sorted(os.listdir(tmp_path)) == sorted(f"{name}{s}" for s in (".json", ".kl", ".ls"))
    doc = json.loads((tmp_path / f"{name}.json").read_text())
    assert doc["analysis"]["case"] == case and len(doc["stages"]) == stages
    assert f"{case} strategy" in r.stdout
    if script == "square_peg.py":
        text = (tmp_path / "SQUARE.ls").read_text()
        assert "UFRAME_NUM=2 ;" in text and "SKIP CONDITION DI[5]=ON ;" in text and "SOFTFLOAT[2] ;" in text


def test_examples_readme_lists_every_script():
    readme = (ROOT / "examples" / "README.md").read_text()
    scripts = sorted(p.name for p in (ROOT / "examples").glob("*.py") if not p.name.startswith("_"))
    assert scripts == sorted(EXAMPLES)
    for s in scripts:
        assert f"`{s}`" in readme
