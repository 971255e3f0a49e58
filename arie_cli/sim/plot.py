"""The ``--plot`` figure: one trial's O_p x, y, z and contact forces against time (the paper's
Fig. 8), and the success summary per strategy with its Wilson 95 % interval."""

from __future__ import annotations

import io

from arie_cli.sim.executor import Series
from arie_cli.sim.montecarlo import Summary


def render_png(series: Series | None, title: str, summaries: dict[str, Summary]) -> bytes:
    """PNG bytes of the figure. ``series``: the recorded trial (None: summary only)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.0, 8.0), dpi=100)
    gs = fig.add_gridspec(3, 1, height_ratios=(1.0, 1.0, 0.7), hspace=0.45)
    ax_p, ax_f, ax_s = (fig.add_subplot(gs[i]) for i in range(3))
    if series is not None and series.t_s:
        a = series.arrays()
        t = a["t_s"]
        for k, name in enumerate("xyz"):
            ax_p.plot(t, a["op_mm"][:, k], label=f"O_p {name}")
        ax_p.set_ylabel("position (mm)")
        ax_p.legend(loc="best", fontsize=8)
        for k, name in enumerate(("Fx", "Fy", "Fz")):
            ax_f.plot(t, a["force_n"][:, k], label=name, linewidth=0.8)
        ax_f.plot(t, a["force_mag_n"], label="|F|", color="black", linewidth=1.0)
        ax_f.set_ylabel("contact force (N)")
        ax_f.legend(loc="best", fontsize=8)
    else:
        for ax in (ax_p, ax_f):
            ax.text(0.5, 0.5, "no recorded trial", ha="center", va="center", transform=ax.transAxes)
    ax_p.set_title(title, fontsize=10)
    ax_f.set_xlabel("time (s)")
    names = list(summaries)
    ratios = [100.0 * summaries[n].ratio for n in names]
    lo = [100.0 * (summaries[n].ratio - summaries[n].wilson95[0]) for n in names]
    hi = [100.0 * (summaries[n].wilson95[1] - summaries[n].ratio) for n in names]
    ax_s.barh(names, ratios, xerr=[lo, hi], color="#4C72B0", capsize=4)
    for i, n in enumerate(names):
        s = summaries[n]
        # inside the bar when it is wide enough to hold the label, else just past its end
        inside = 100.0 * s.ratio >= 12.0
        ax_s.text(1.0 if inside else 100.0 * s.ratio + 1.0, i + (0.0 if inside else 0.25),
                  f"{s.successes}/{s.trials}", va="center", ha="left",
                  color="white" if inside else "black", fontsize=9)
    ax_s.set_xlim(0, 100)
    ax_s.set_xlabel("inserted (%), Wilson 95 % interval")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()
