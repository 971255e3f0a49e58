"""The library call behind `arie simulate`: load or synthesise the strategy, run the trials of
each requested strategy, summarise, and optionally write the plot."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

from arie_cli import ir
from arie_cli import tolerances as tol
from arie_cli.errors import InputError
from arie_cli.options import RANGES, DesignOptions
from arie_cli.sim.baseline import intuitive_strategy
from arie_cli.sim.montecarlo import Summary, run_trials
from arie_cli.sim.settings import SimSettings


@dataclass(frozen=True)
class Report:
    """Summaries per strategy plus what produced them."""

    summaries: dict[str, Summary]
    seed: int
    settings: dict
    source: str

    def to_dict(self) -> dict:
        """``{"strategy": {name: summary}, "seed": S, "settings": {...}}`` (the issue's keys)."""
        return {"strategy": {k: v.to_dict() for k, v in self.summaries.items()},
                "seed": self.seed, "settings": self.settings}

    def text(self) -> str:
        st = self.settings
        lines = [f"arie simulate: {self.source}",
                 f"  {st['trials']} trials per strategy, seed {self.seed}, errors uniform within "
                 f"+-{st['uncertainty_deg']:g} deg and +-{st['uncertainty_mm']:g} mm, "
                 f"friction {st['friction']:g}, force cap {st['force_cap_n']:g} N",
                 f"  {'strategy':<10} {'inserted':>10} {'ratio':>7}  {'Wilson 95 %':<15} "
                 f"{'max force':>10} {'median time':>12}  failures"]
        for name, s in self.summaries.items():
            lo, hi = s.wilson95
            fails = ", ".join(f"{k} {v}" for k, v in s.failures.items() if v) or "none"
            med = "-" if s.median_time_s is None else f"{s.median_time_s:.2f} s"
            lines.append(f"  {name:<10} {s.successes:>4} / {s.trials:<3} {100 * s.ratio:>6.1f}%  "
                         f"[{100 * lo:5.1f}, {100 * hi:5.1f}] % {s.max_force_n:>8.2f} N "
                         f"{med:>12}  {fails}")
        for name, s in self.summaries.items():
            if s.stopped_at:
                lines.append(f"  {name} failures stopped in: "
                             + ", ".join(f"{k} x{v}" for k, v in s.stopped_at.items()))
        return "\n".join(lines)


def load_strategy(part: Path, hole: Path | None, design: DesignOptions) -> ir.Strategy:
    """A JSON program as written, or the ARIE strategy synthesised for PEG [HOLE] and ``design``."""
    part = Path(part)
    if part.suffix.lower() == ".json":
        if hole is not None:
            raise InputError("a JSON program already holds the hole; give no HOLE file", hole)
        try:
            text = part.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise InputError("no such file", part) from None
        except (OSError, UnicodeDecodeError) as e:
            raise InputError(f"cannot read: {getattr(e, 'strerror', None) or e}", part) from None
        return ir.Strategy.from_json(text, path=str(part))
    from arie_cli.pipeline import load_pair
    from arie_cli.synthesis import strategy_for

    pair = load_pair(part, hole, units=design.units, peg_end=design.peg_end)
    return strategy_for(pair, design)


def simulate(part: Path, hole: Path | None = None, *, trials: int = 20, seed: int = 0,
             strategies: tuple[str, ...] = ("arie", "intuitive"),
             uncertainty_deg: float | None = None, uncertainty_mm: float | None = None,
             friction: float | None = None, design: DesignOptions | None = None,
             workers: int = 1, iterations: int | None = None, plot: Path | None = None,
             force: bool = False, progress: Callable[[str, int], None] | None = None) -> Report:
    """Run ``trials`` trials of each strategy; ``progress(name, done)`` after each trial.

    The robot's errors are drawn within ``uncertainty_deg`` / ``uncertainty_mm``; None: the
    uncertainty the program was designed for (a JSON program's recorded options), else the
    defaults. A pair (PEG [HOLE]) is designed with ``design``; None: the defaults with the
    simulated uncertainty and ``friction``. ``friction`` None: the program's (what it was
    designed for)."""
    for key, value in (("trials", trials), ("seed", seed), ("workers", workers)):
        RANGES[key].check(value)
    if iterations is not None:
        RANGES["iterations"].check(iterations)
    for key, value in (("uncertainty_deg", uncertainty_deg), ("uncertainty_mm", uncertainty_mm),
                       ("friction", friction)):
        if value is not None:
            RANGES[key].check(value)
    if plot is not None:
        if Path(plot).suffix.lower() != ".png":
            raise InputError("--plot writes a PNG: give a .png file name", plot)
        if Path(plot).exists() and not force:
            from arie_cli.errors import OutputError

            raise OutputError("exists; use --force to overwrite", plot)
    is_program = Path(part).suffix.lower() == ".json"
    if is_program:
        if design is not None:
            raise InputError("a JSON program is designed already: --tilt, --tilt-axis, --units, --peg-end "
                             "and --design-uncertainty-* apply to a pair", part)
        design = DesignOptions()
    elif design is None:
        # design for the errors that are simulated (and the friction), unless told otherwise
        design = DesignOptions(
            friction=tol.DEFAULT_FRICTION if friction is None else friction,
            uncertainty_deg=tol.DEFAULT_UNCERTAINTY_DEG if uncertainty_deg is None else uncertainty_deg,
            uncertainty_mm=tol.DEFAULT_UNCERTAINTY_MM if uncertainty_mm is None else uncertainty_mm)
    arie = load_strategy(part, hole, design)
    made_for = arie.options or DesignOptions()
    if uncertainty_deg is None:
        uncertainty_deg = made_for.uncertainty_deg
    if uncertainty_mm is None:
        uncertainty_mm = made_for.uncertainty_mm
    mu = arie.analysis.friction if friction is None else friction
    settings = SimSettings(friction=mu)
    if iterations is not None:
        settings = replace(settings, solver_iterations=iterations)
    programs = {"arie": arie, "intuitive": intuitive_strategy(arie)}
    summaries: dict[str, Summary] = {}
    for name in strategies:
        done = [0]

        def tick(_i: int, name: str = name) -> None:
            done[0] += 1
            if progress:
                progress(name, done[0])

        summaries[name] = run_trials(programs[name], trials, seed, settings=settings,
                                     uncertainty_deg=uncertainty_deg, uncertainty_mm=uncertainty_mm,
                                     workers=workers, record_first=plot is not None, progress=tick)
    pushes = arie.steps_of(ir.Push)
    info = {"trials": trials, "uncertainty_deg": uncertainty_deg, "uncertainty_mm": uncertainty_mm,
            "friction": mu, "force_cap_n": pushes[0].force_cap_n if pushes else arie.cell.force_cap_n,
            "program": arie.name, "tilt_deg": arie.analysis.tilt_deg,
            "clearance_mm": arie.pair.clearance_mm, "sim": settings.to_dict(),
            "designed_for": made_for.to_dict()}
    report = Report(summaries, seed, info, str(part) + (f" {hole}" if hole else ""))
    if plot is not None:
        from arie_cli.outputs import write_files
        from arie_cli.sim.plot import render_png

        first = strategies[0]
        series = summaries[first].results[0].series
        title = (f"{arie.name}: {first} trial 0 ({summaries[first].results[0].verdict}), "
                 f"clearance {arie.pair.clearance_mm:g} mm")
        write_files({Path(plot): render_png(series, title, summaries)}, force=force)
    return report
