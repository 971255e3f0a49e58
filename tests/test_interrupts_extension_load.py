"""A Ctrl-C that lands while an extension module is being loaded outside ``import``.

arie_cli.ingest.glb loads cascadio's compiled translator with importlib's loaders (not through
``builtins.__import__``, so arie_cli.interrupts' import wrapper does not see it). A
``KeyboardInterrupt`` raised inside the extension's initialisation deallocated the half-made
module and the process died of SIGSEGV in cascadio's module dealloc (1 of ~50 interrupted
compiles under load; core dump traced to ``module_from_spec`` in ``glb._translator``). The load
now runs with signals deferred: the interrupt is raised after the module is loaded and
registered. Each check runs in a fresh interpreter, where cascadio._core is not loaded yet.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

pytest.importorskip("cascadio")

# A SIGINT sent to the process itself as importlib starts to create the module: Python runs
# the handler at the next bytecode boundary, i.e. before the real module_from_spec runs.
SCRIPT = textwrap.dedent("""
    import os, signal, sys, importlib.util
    from arie_cli import interrupts
    interrupts.install()
    real = importlib.util.module_from_spec
    def interrupted(spec):
        os.kill(os.getpid(), signal.SIGINT)
        return real(spec)
    importlib.util.module_from_spec = interrupted
    from arie_cli.ingest import glb
    assert "cascadio._core" not in sys.modules
    try:
        glb._translator()
    except interrupts.Interrupted as e:
        core = sys.modules.get("cascadio._core")
        print("interrupted", e.signum, hasattr(core, "to_glb_bytes"))
    else:
        print("not interrupted")
""")


def test_a_ctrl_c_during_the_translator_load_is_raised_after_it():
    r = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert r.returncode == 0, (r.returncode, r.stderr)
    # raised once the translator is loaded and registered (without the deferral it came before:
    # "interrupted 2 False")
    assert r.stdout.split() == ["interrupted", "2", "True"], r.stdout + r.stderr


def test_the_lazy_lint_checkers_import_through_the_wrapper():
    """arie_cli.lint loads its TP checker on first use through ``builtins.__import__`` (so the
    import wrapper defers a Ctrl-C in it like in any other import), not importlib.import_module."""
    script = textwrap.dedent("""
        import builtins, sys
        seen = []
        real = builtins.__import__
        def spy(name, *a, **k):
            seen.append(name)
            return real(name, *a, **k)
        import arie_cli.lint as lint
        builtins.__import__ = spy
        lint.lint_tp
        print("arie_cli.lint.tp" in seen and "arie_cli.lint.tp" in sys.modules)
    """)
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "True", r.stdout + r.stderr
