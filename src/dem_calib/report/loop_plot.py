"""Residuals of every measurement before and after the loop added an effect."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure


def _label(p: dict) -> str:
    cond = ",".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in p["conditions"].items())
    return f"{p['test']}.{p['response']}" + (f"\n[{cond}]" if cond else "") + (" (held out)" if p["held_out"] else "")


def residual_plot(loop: dict) -> Figure:
    """Scaled residuals (measured - simulated) / noise, before and after, per measurement;
    the band is +-2 (what noise alone gives about 95 % of the time)."""
    before = loop["error_before"]["per_measurement"]
    after = loop["error_after"]["per_measurement"]
    z = lambda rows: np.array([np.nan if p["z"] is None else p["z"] for p in rows])
    y = np.arange(len(before))
    fig = Figure(figsize=(8.27, 0.5 * len(before) + 2.5))
    ax = fig.add_subplot()
    ax.barh(y + 0.2, z(before), height=0.4, label="calibrated model")
    if loop.get("chosen"):
        ax.barh(y - 0.2, z(after), height=0.4, label=f"with {loop['chosen']}")
    ax.axvspan(-2, 2, color="0.9", zorder=0)
    ax.axvline(0, color="k", linewidth=1)
    ax.set_yticks(y, [_label(p) for p in before], fontsize=7)
    ax.invert_yaxis()  # the campaign's order, top down
    ax.set(xlabel="scaled residual (measured - simulated) / noise",
           title=f"misfit chi2 = {loop['misfit']['statistic']:.1f} on {loop['misfit']['df']} df, "
                 f"p = {loop['misfit']['p']:.3g}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
