"""`arie lint`: strict checkers for FANUC TP (.ls) and KAREL (.kl) programs.

``lint_tp(text, path=...)`` and ``lint_karel(text, path=..., include_dirs=...)`` return lists of
:class:`Diagnostic`; :func:`lint_file` reads a file and picks the checker by its extension
(.ls and .kl files are checked as they are read, with :func:`lint_tp_lines` and
:func:`lint_karel_lines`).
"""

from __future__ import annotations

from pathlib import Path

from arie_cli.errors import InputError
from arie_cli.lint.diagnostic import Diagnostic, has_errors

__all__ = ["Diagnostic", "has_errors", "lint_file", "lint_karel", "lint_karel_lines", "lint_tp",
           "lint_tp_lines"]

# The TP and KAREL checkers load on first use: `arie compile` imports this package only for the
# URScript parser (arie_cli.lint.urscript_syntax, for the manifest), which needs neither.
_LAZY = {"lint_karel": "arie_cli.lint.karel", "lint_karel_lines": "arie_cli.lint.karel",
         "lint_tp": "arie_cli.lint.tp", "lint_tp_lines": "arie_cli.lint.tp"}


def __getattr__(name: str):
    if name in _LAZY:
        # through builtins.__import__ (not importlib.import_module), so that arie_cli.interrupts
        # defers a Ctrl-C landing in the import as it does for every other one
        return getattr(__import__(_LAZY[name], fromlist=[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def lint_file(path: str | Path, *, max_name: int | None = None,
              contact_speed_mm_s: float | None = None, karel_name_chars: int | None = None,
              include_dirs: tuple[str | Path, ...] = (), max_r: int | None = None,
              max_pr: int | None = None, macros: tuple[str, ...] = ()) -> list[Diagnostic]:
    """Read ``path`` and check it (.ls/.LS -> TP, .kl/.KL -> KAREL, .script -> URScript with
    :func:`arie_cli.lint.urscript.lint_urscript`, which takes ``contact_speed_mm_s`` too).

    Raises InputError for a missing, unreadable or non-text file or an unknown extension.
    ``include_dirs`` adds directories searched for KAREL %INCLUDE files (the file's own
    directory and its ``include/`` and ``../include/`` neighbours are always searched).
    The other options are those of :func:`lint_tp` and :func:`lint_karel` (``name_chars``).
    """
    p = Path(path)
    ext = p.suffix.lower()
    if ext not in (".ls", ".kl", ".script"):
        raise InputError("unknown program type (expected a .ls or .kl file, or a URScript .script file)", p)
    try:
        if ext in (".ls", ".kl"):
            # TP and KAREL programs are checked as they are read, line by line; a first pass
            # over the bytes rejects a binary file before any finding is made
            with open(p, "rb") as f:
                while chunk := f.read(1 << 20):
                    if b"\0" in chunk:
                        raise InputError("binary file, not an ASCII program (a .tp or .pc "
                                         "file?)", p)
            with open(p, encoding="latin-1", newline="") as f:
                if ext == ".ls":
                    from arie_cli.lint.tp import lint_tp_lines

                    return lint_tp_lines(f, path=str(p), max_name=max_name, max_r=max_r,
                                         max_pr=max_pr, contact_speed_mm_s=contact_speed_mm_s,
                                         macros=macros)
                dirs = tuple(Path(d) for d in include_dirs) + (
                    p.parent, p.parent / "include", p.parent.parent / "include")
                from arie_cli.lint.karel import lint_karel_lines

                return lint_karel_lines(f, path=str(p), include_dirs=dirs,
                                        name_chars=karel_name_chars)
        data = p.read_bytes()
    except FileNotFoundError:
        raise InputError("no such file", p) from None
    except IsADirectoryError:
        raise InputError("is a directory, not a program file", p) from None
    except OSError as e:
        raise InputError(f"cannot read: {e.strerror or e}", p) from None
    if b"\0" in data:
        raise InputError("binary file, not an ASCII program (a .tp or .pc file?)", p)
    if ext == ".script":               # URScript: UTF-8 (PolyScope labels), else Latin-1
        from arie_cli.lint.urscript import lint_urscript

        try:
            script = data.decode("utf-8")
        except UnicodeDecodeError:
            script = data.decode("latin-1")
        return lint_urscript(script, path=str(p), contact_speed_mm_s=contact_speed_mm_s)
    raise AssertionError(ext)       # .ls and .kl are read above
