"""The controller-options manifest: what each program needs on, or for, its controller.

:func:`requirements(strategy)` returns, for every controller back-end (TP, KAREL, URScript),
the paid options, software versions, offline tools and set-up steps the program it renders
from ``strategy`` needs, as :class:`arie_cli.ir.Requirement` entries; the compiler stores them
in the JSON program (``requires``) and prints the entries of the written programs after the
file list. A need is listed only when the program uses what needs it: the soft-float option
only when the TP program switches soft float on; the UR software version from the built-in
functions the script actually calls (read back with the URScript parser).

Every name below was looked up in documentation, not written from memory; the source of each
is beside it and in ``docs/controller-options.md`` (which also says what was not found: FANUC's
order number of the soft-float option).
"""

from __future__ import annotations

from arie_cli import ir
from arie_cli.errors import ProgramError

# --- sources ---------------------------------------------------------------------------------
# FANUC, ASCII program loading: ".ls is ASCII source, and needs the ASCII Upload (R507) option;
# without it you'll see File Load Error or Option Not Installed" (and ROBOGUIDE's translator as
# the way round it).
SRC_ASCII_UPLOAD = "https://github.com/Kevin28576/fanuc/wiki/Controller-Setup-Loading-the-Driver"
# "The controller compiles the .LS on upload; this needs the ASCII program loader option".
SRC_ASCII_LOADER = "https://glama.ai/mcp/servers/qiuyekai/roboguide-mcp/tools/upload_program"
# FANUC KAREL: "Fanuc controllers must have the following modules enabled: R632 - KAREL".
SRC_KAREL_OPTION = "https://github.com/torayeff/fanucpy/blob/main/fanuc.md"
# ROBOGUIDE: "Search KAREL and select R632", then build the .kl in ROBOGUIDE's editor.
SRC_KAREL_ROBOGUIDE = "https://gist.github.com/Shawn-Armstrong/6523676f1cf25e6373c2f27e487e86ad"
# FANUC's own KAREL Reference Manual (MARRCRLRF04071E, R-30iA V7.30), a public copy.
SRC_KAREL_MANUAL = "https://pdfcoffee.com/r-30ia-karel-reference-manual-ver730marrcrlrf04071e-revb-pdf-free.html"
# Soft float: the paper's robot "needs a soft-float function and a force cap" (Sec. V); the name
# as FANUC users write it ("soft-float", set up per payload) in a FANUC-user knowledge base.
# FANUC's order number of the option was not found in the documentation searched.
SRC_SOFT_FLOAT_PAPER = "https://doi.org/10.1109/TMECH.2017.2705180"
SRC_SOFT_FLOAT_KB = ("https://industrialmonitordirect.com/blogs/knowledgebase/"
                     "fanuc-m20ia-palletizing-bin-alignment-deviation-fix")
# Universal Robots: force_mode's parameters (script manual, PolyScope X 10.7, G5).
SRC_UR_FORCE_MODE = ("https://www.universal-robots.com/manuals/EN/HTML/SW10_7/Content/prod-scriptmanual/G5/"
                     "force_mode_task_frame_selection_vector.htm")
# PolyScope 5.20 user manual, Force node: force mode is a standard program node; end_force_mode().
SRC_UR_FORCE_NODE = ("https://www.universal-robots.com/manuals/EN/HTML/SW5_20/Content/prod-usr-man/software/"
                     "PolyScope/content/Template/commandtab_force_en.htm")
# UR's client library, UrDriver::zeroFTSensor(): "Zeroing the Force-Torque sensor is only
# available for e-Series robots (Major version >= 5)".
SRC_UR_ZERO_FTSENSOR = "https://github.com/UniversalRobots/Universal_Robots_Client_Library/blob/master/src/ur/ur_driver.cpp"
# "The URScript Programming Language" for the e-Series (G5), a public copy of UR's manual.
SRC_UR_SCRIPT_MANUAL = "https://1library.net/document/yrjeod7q-the-urscript-programming-language-g.html"

# The URScript built-ins the UR back-end may call, by what they need. A call the table does not
# know fails the manifest (a test renders every library part): a new function needs its entry.
UR_FORCE_MODE_FUNCTIONS = ("force_mode", "end_force_mode")
UR_E_SERIES_FUNCTIONS = ("zero_ftsensor",)
UR_CORE_FUNCTIONS = ("movel", "pose_trans", "pose_inv", "pose_add", "get_actual_tcp_pose", "norm", "sleep",
                     "textmsg", "popup")


def _file(strategy: ir.Strategy, target: str) -> str:
    from arie_cli.backends import TARGET_SUFFIX

    return f"{strategy.name}{TARGET_SUFFIX[target]}"


def _tp(strategy: ir.Strategy) -> list[ir.Requirement]:
    from arie_cli.backends import lower as lw

    prog = lw.lower(strategy)
    f = _file(strategy, "tp")
    out = [ir.Requirement("tp", f, "FANUC", "option", "ASCII Upload (R507)",
                          f"loading {f}: the controller translates the ASCII .ls program when it loads it "
                          "(without the option, translate it to .tp offline, e.g. in ROBOGUIDE)",
                          f"{SRC_ASCII_UPLOAD}; {SRC_ASCII_LOADER}")]
    conditions = sorted({op.condition for op in prog.ops if isinstance(op, lw.SoftFloat)})
    if conditions:
        used = ", ".join(f"SOFTFLOAT[{c}]" for c in conditions)
        out.append(ir.Requirement("tp", f, "FANUC", "option", "Soft Float function",
                                  f"{used}, FOLLOW UP and SOFTFLOAT END (x/y float and the capped push)",
                                  f"{SRC_SOFT_FLOAT_PAPER}; {SRC_SOFT_FLOAT_KB}"))
        cap = min(_force(strategy), 100.0)
        out.append(ir.Requirement("tp", f, "FANUC", "setup",
                                  f"soft float condition{'s' if len(conditions) > 1 else ''} "
                                  f"{', '.join(str(c) for c in conditions)} set up on the controller",
                                  f"{used}: the floating axes and a softness that keeps the push at or "
                                  f"below {cap:g} N, with the payload set",
                                  SRC_SOFT_FLOAT_KB))
    yaw = sorted({op.condition for op in prog.ops if isinstance(op, lw.YawFloat)})
    if yaw:
        used = ", ".join(f"SOFTFLOAT[{c}]" for c in yaw)
        out.append(ir.Requirement("tp", f, "FANUC", "setup",
                                  f"soft float condition{'s' if len(yaw) > 1 else ''} "
                                  f"{', '.join(str(c) for c in yaw)} set up on the controller for the yaw probe",
                                  f"{used}: Cartesian soft float in the tool frame, x, y, z and the rotation "
                                  "about the tool's Z soft, the rotations about the tool's X and Y stiff, "
                                  f"the push at or below {min(_force(strategy), 100.0):g} N; the probe reads the "
                                  "turn as the change of J6 (PR[]=JPOS), so the tool frame's Z must be parallel "
                                  f"to J6's axis (cell tool_z_along_j6 = {strategy.cell.tool_z_along_j6:+d}), and "
                                  "keeps it with Tool_Offset",
                                  SRC_SOFT_FLOAT_KB))
    return out


def _force(strategy: ir.Strategy) -> float:
    from arie_cli.backends.lower import step_force

    return step_force(strategy)


def _karel(strategy: ir.Strategy) -> list[ir.Requirement]:
    f = _file(strategy, "karel")
    pc = f[:-3] + ".pc"
    return [ir.Requirement("karel", f, "FANUC", "option", "KAREL (R632)",
                           f"running {pc}, the translated {f}",
                           f"{SRC_KAREL_OPTION}; {SRC_KAREL_ROBOGUIDE}"),
            ir.Requirement("karel", f, "FANUC", "tool", "KAREL translator (ktrans, in ROBOGUIDE or OLPC)",
                           f"translating {f} into {pc} before loading it: the controller loads p-code, "
                           "not KAREL source",
                           f"{SRC_KAREL_ROBOGUIDE}; {SRC_KAREL_MANUAL}")]


def ur_calls(script: str) -> list[str]:
    """The built-in functions a URScript text calls (names not defined in it), sorted."""
    from arie_cli.lint.urscript_syntax import Call, Name, parse
    from arie_cli.lint.urscript import _all_exprs, _calls

    module, diags = parse(script)
    if diags:
        raise ProgramError(f"manifest: the URScript program does not parse: {diags[0].message}")
    names = {c.func.id for e in _all_exprs(module.body) for c in _calls(e) if isinstance(c, Call)
             and isinstance(c.func, Name)}
    return sorted(names - set(module.defs))


def _urscript(strategy: ir.Strategy) -> list[ir.Requirement]:
    from arie_cli.backends.urscript import emit_urscript

    try:
        script = emit_urscript(strategy)
    except ProgramError:
        return []                       # the UR back-end cannot render this strategy
    f = _file(strategy, "urscript")
    called = ur_calls(script)
    known = set(UR_FORCE_MODE_FUNCTIONS) | set(UR_E_SERIES_FUNCTIONS) | set(UR_CORE_FUNCTIONS)
    unknown = [c for c in called if c not in known]
    if unknown:
        raise ProgramError(f"manifest: no controller requirement is recorded for URScript {unknown[0]}()")
    out: list[ir.Requirement] = []
    e_series = [c for c in called if c in UR_E_SERIES_FUNCTIONS]
    if e_series:
        out.append(ir.Requirement("urscript", f, "Universal Robots", "software",
                                  "e-Series controller with PolyScope 5.0 or later",
                                  ", ".join(f"{c}()" for c in e_series) + ": tares the built-in wrist "
                                  "force/torque sensor before force mode (UR's client library offers it "
                                  "from major version 5 only)",
                                  SRC_UR_ZERO_FTSENSOR))
    fm = [c for c in called if c in UR_FORCE_MODE_FUNCTIONS]
    if fm:
        out.append(ir.Requirement("urscript", f, "Universal Robots", "software",
                                  "force mode (built into URScript and PolyScope: no URCap, no licence)",
                                  ", ".join(f"{c}()" for c in fm) + ": the soft float in x, y, z with the "
                                  "orientation held and the push capped",
                                  f"{SRC_UR_FORCE_MODE}; {SRC_UR_FORCE_NODE}"))
    core = [c for c in called if c in UR_CORE_FUNCTIONS]
    if core:
        out.append(ir.Requirement("urscript", f, "Universal Robots", "software",
                                  "URScript core functions (in every e-Series script manual)",
                                  ", ".join(f"{c}()" for c in core), SRC_UR_SCRIPT_MANUAL))
    return out


def requirements(strategy: ir.Strategy) -> tuple[ir.Requirement, ...]:
    """What the TP, KAREL and URScript programs of ``strategy`` need (see the module doc)."""
    return tuple(_tp(strategy) + _karel(strategy) + _urscript(strategy))


def manifest_lines(requires: tuple[ir.Requirement, ...], files: list[str]) -> list[str]:
    """Lines for the terminal: the needs of each of ``files`` (names, in order); a data file (the
    JSON program) needs nothing on a controller."""
    lines = ["requires (controller options and software of the written programs):"]
    for name in files:
        mine = [r for r in requires if r.file == name]
        if not mine:
            lines.append(f"  {name}: nothing on a controller (data for arie simulate and other tools)")
            continue
        for r in mine:
            lines.append(f"  {name}: {r.vendor} {r.kind}: {r.item} -- for {r.needed_for} [source: {r.source}]")
    return lines


__all__ = ["requirements", "manifest_lines", "ur_calls"]
