"""One error hierarchy. Only the CLI turns these into exit codes and one-line messages."""

from __future__ import annotations

from pathlib import Path


class ArieError(Exception):
    """An error the user can act on. ``str(err)`` is a one-line message naming the file."""

    exit_code = 2
    about_input = True      # the input hint (:func:`set_input_hint`) applies to it

    def __init__(self, problem: str, path: str | Path | None = None):
        self.problem = problem
        self.path = None if path is None else str(path)
        super().__init__(f"{self.path}: {problem}" if self.path else problem)


class InputError(ArieError):
    """Missing file, unreadable file, not a mesh, wrong units, NaN ..."""


class GeometryError(ArieError):
    """Not watertight, no hole found, ambiguous bodies, peg larger than hole ..."""


class UnsupportedError(GeometryError):
    """A feature of the pair the analysis does not model (it names the feature)."""


class InfeasibleError(ArieError):
    """The analysis found no strategy (no ARIE in any subspace tried)."""

    exit_code = 3


class OutputError(ArieError):
    """Refusing to overwrite, cannot write output."""

    about_input = False


class ProgramError(ArieError):
    """A robot program or JSON program failed to parse or validate."""


# --- a hint about the input that every later error about it carries ---------------------------
_input_hint: str | None = None


def set_input_hint(hint: str | None) -> None:
    """Set (or clear, None) the hint that applies to every error about the parts just read.

    :func:`arie_cli.pipeline.load_pair` sets it when the parts look like inches read as mm (it
    knows the units); the error may come much later (an infeasible analysis), from code that
    does not know the units. ``cli.main`` appends the hint to such errors (:func:`with_hint`).
    """
    global _input_hint
    _input_hint = hint or None


def input_hint() -> str | None:
    return _input_hint


def with_hint(err: ArieError) -> str:
    """``str(err)``, followed by the input hint when one is set and applies to ``err``."""
    msg = str(err)
    if _input_hint and err.about_input and _input_hint not in msg:
        msg = f"{msg} {_input_hint}"
    return msg
