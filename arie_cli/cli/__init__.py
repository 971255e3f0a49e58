"""The `arie` command line: typer commands only. Logic lives in the pipeline packages.

Each command lives in its own module of this package and registers itself on ``app``.
Only :func:`main` turns failures into a message and an exit code:

* a usage error (unknown option or command, missing argument, a value of the wrong type, bare
  ``arie``): click's usage message and ``Error: ...`` on stderr, exit 2 -- whichever click
  raised it (typer >= 0.29 ships its own copy, whose exceptions are not ``click``'s);
* :class:`arie_cli.errors.ArieError`: one line ``arie: error: <file>: <problem>``, its exit
  code (no traceback unless ``--debug``, which is accepted anywhere on the command line);
* SIGINT / SIGTERM (:mod:`arie_cli.interrupts`): one line ``arie: interrupted``, exit 130 / 143;
* a full or closed standard output: one line (a closed pipe: silent), exit 2 (141 for a pipe);
* anything else: one line ``arie: internal error: ...``, exit 1.
"""

from __future__ import annotations

import os
import sys

from arie_cli import interrupts


def _is_the_program() -> bool:
    """Is this process the `arie` program (console script or ``python -m arie_cli``)? Not in
    a worker process that multiprocessing spawned from it (it re-imports the main module)."""
    main_mod = sys.modules.get("__main__")
    if getattr(main_mod, "__name__", "") == "__mp_main__":
        return False
    mp = sys.modules.get("multiprocessing")
    if mp is not None and getattr(mp, "parent_process", lambda: None)() is not None:
        return False
    spec = getattr(main_mod, "__spec__", None)
    if spec is not None and str(getattr(spec, "name", "")).startswith("arie_cli"):
        return True
    return os.path.basename(sys.argv[0] if sys.argv else "").removesuffix(".exe") == "arie"


if _is_the_program():
    # before typer, rich and the rest are imported: a Ctrl-C from here on is held during
    # imports and raised inside main(), never as a traceback out of an import
    interrupts.install(hold=True)

import copy  # noqa: E402
import traceback  # noqa: E402

import typer  # noqa: E402

from arie_cli.errors import ArieError, with_hint  # noqa: E402

app = typer.Typer(
    name="arie",
    help="Strategy compiler for sensorless robotic peg-in-hole assembly (ARIE).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="Show full tracebacks on errors "
                                                      "(accepted anywhere on the line)."),
) -> None:
    """Strategy compiler for sensorless robotic peg-in-hole assembly (ARIE)."""


# Command modules register themselves on `app` when imported.
from arie_cli.cli import parts as _parts  # noqa: E402,F401
from arie_cli.cli import analyze as _analyze  # noqa: E402,F401
from arie_cli.cli import lint as _lint  # noqa: E402,F401
from arie_cli.cli import compile as _compile  # noqa: E402,F401
from arie_cli.cli import schema as _schema  # noqa: E402,F401
from arie_cli.cli import simulate as _simulate  # noqa: E402,F401
from arie_cli.cli import report as _report  # noqa: E402,F401
from arie_cli.cli import sweep as _sweep  # noqa: E402,F401


def _app_for(args: list[str]) -> typer.Typer:
    """The app that runs ``args``. typer builds the click command of every registered command
    on each run (their signatures and parameters, ~10 ms); when the first argument names a
    command, a copy of ``app`` registering that command alone is run instead. A command's
    parsing, help and usage messages are its own, so they do not change; anything else (no
    command, an option first, an unknown name) runs the whole ``app``."""
    from typer.main import get_command_name

    first = args[0] if args else ""
    chosen = [c for c in app.registered_commands
              if not first.startswith("-") and
              (c.name or get_command_name(c.callback.__name__)) == first]
    if len(chosen) != 1:
        return app
    one = copy.copy(app)
    one.registered_commands = chosen
    return one


def _exception_classes() -> tuple[tuple[type, ...], tuple[type, ...], tuple[type, ...]]:
    """(click exceptions with ``show()``, exit signals, aborts) of typer's own click copy, of
    typer itself and of the real click, whichever are importable -- the real click's only if it
    is loaded: an exception of click's comes from a loaded click, and :func:`_run` asks while
    it matches one, so click (5 ms) is not imported to look for exceptions nothing raised."""
    shown: list[type] = []
    exits: list[type] = [typer.Exit]
    aborts: list[type] = [typer.Abort]
    for modname in ("typer._click.exceptions", "click.exceptions"):
        if modname.startswith("click") and modname not in sys.modules:
            continue
        try:
            mod = __import__(modname, fromlist=["ClickException"])
        except ImportError:
            continue
        for name, bucket in (("ClickException", shown), ("Exit", exits), ("Abort", aborts)):
            cls = getattr(mod, name, None)
            if isinstance(cls, type) and cls not in bucket:
                bucket.append(cls)
    te = getattr(typer, "exceptions", None)
    for name, bucket in (("Exit", exits), ("Abort", aborts)):
        cls = getattr(te, name, None)
        if isinstance(cls, type) and cls not in bucket:
            bucket.append(cls)
    return tuple(shown), tuple(exits), tuple(aborts)


def _split_debug(args: list[str]) -> tuple[list[str], bool]:
    """Remove every ``--debug`` before a ``--`` separator: it is a global flag, accepted before
    or after the command."""
    out: list[str] = []
    debug = False
    for i, a in enumerate(args):
        if a == "--":
            out.extend(args[i:])
            break
        if a == "--debug":
            debug = True
        else:
            out.append(a)
    return out, debug


def _say(text: str) -> None:
    """One line on stderr; a broken stderr is ignored (nowhere left to report)."""
    try:
        sys.stderr.write(text + "\n")
        sys.stderr.flush()
    except (OSError, ValueError, AttributeError):
        pass


def _show_usage_error(e) -> None:
    try:
        e.show()
    except (OSError, ValueError):
        pass


def _guard_source_date_epoch(args: list[str]) -> None:
    """numpy's f2py (imported by scipy) runs ``int(SOURCE_DATE_EPOCH)`` when it loads: a value
    like 'abc' would be an internal error in any command. `arie compile` (the one command that
    reads it, for the header date) reports it as a one-line error; the others drop it from
    their own environment (they do not use it)."""
    value = os.environ.get("SOURCE_DATE_EPOCH")
    if value is None:
        return
    try:
        int(value)
        return
    except ValueError:
        pass
    command = next((a for a in args if not a.startswith("-")), None)
    if command == "compile" and not any(a == "--date" or a.startswith("--date=") for a in args):
        from arie_cli.backends.lower import resolve_date

        resolve_date(None)              # raises the ProgramError naming the variable
    del os.environ["SOURCE_DATE_EPOCH"]


def _run(args: list[str], debug: bool) -> int:
    from arie_cli.outputs import StdoutClosed

    try:
        interrupts.release()            # a signal that arrived while the modules loaded
        _guard_source_date_epoch(args)
        rv = _app_for(args)(args=args, prog_name="arie", standalone_mode=False)
        interrupts.check()              # a Ctrl-C that some library swallowed
        if sys.stdout is not None:
            sys.stdout.flush()          # inside: a full disk is reported like any error
        if rv == 130 and interrupts.received() is None:   # typer's KeyboardInterrupt -> 130
            raise KeyboardInterrupt
        return rv if isinstance(rv, int) else 0
    except KeyboardInterrupt:
        interrupts.hold()
        _say("arie: interrupted")
        return interrupts.exit_code()
    except StdoutClosed:
        interrupts.hold()
        return 141                      # like a tool killed by SIGPIPE: no message
    except ArieError as e:
        interrupts.hold()
        if debug:
            traceback.print_exc()
        _say(f"arie: error: {with_hint(e)}")
        return e.exit_code
    # the click classes are looked up while an exception is matched (see _exception_classes)
    except _exception_classes()[1] as e:
        interrupts.hold()
        return int(getattr(e, "exit_code", 1) or 0)
    except _exception_classes()[2]:
        interrupts.hold()
        _say("arie: aborted")
        return 130
    except _exception_classes()[0] as e:
        interrupts.hold()
        _show_usage_error(e)            # usage errors: "Usage: ..." and "Error: ...", exit 2
        return int(getattr(e, "exit_code", 1))
    except Exception as e:  # noqa: BLE001 - the one place that maps unknown failures
        interrupts.hold()
        if debug:
            traceback.print_exc()
        msg = str(e).splitlines()[0] if str(e) else ""
        _say(f"arie: internal error: {type(e).__name__}: {msg} (rerun with --debug for a traceback)")
        return 1


def main(argv: list[str] | None = None) -> None:
    """Run the command line ``argv`` (default ``sys.argv[1:]``) and exit with its code."""
    from arie_cli.outputs import guard_stdout

    in_process = not interrupts.installed()    # a caller's own process: undo it all after
    interrupts.install()
    saved_stdout = sys.stdout
    args, debug = _split_debug(list(sys.argv[1:] if argv is None else argv))
    debug = debug or os.environ.get("ARIE_DEBUG") == "1"
    try:
        guard_stdout()
        code = _run(args, debug)
    except KeyboardInterrupt:           # landed while a failure was being reported
        interrupts.hold()
        _say("arie: interrupted")
        code = interrupts.exit_code()
    interrupts.hold()                   # from here a signal changes nothing: exit as decided
    if sys.stdout is not saved_stdout:
        try:
            sys.stdout.flush()
        except (OSError, ValueError, ArieError):
            pass
        sys.stdout = saved_stdout
    if in_process:
        interrupts.uninstall()
    sys.exit(code)
