"""The verification at a glance: each measurement beside what the calibrated model gave."""

from __future__ import annotations

from typing import Callable

import numpy as np
from matplotlib.figure import Figure


def verification_plot(checks: list[dict], unit_of: Callable[[str, str], str]) -> Figure:
    """One panel per verified measurement: the measured value with its +-std band (grey)
    and tolerance (dashed), the simulated seeds (dots) and their mean +- std (black)."""
    n = len(checks)
    fig = Figure(figsize=(min(7.2, 2.6 * n + 1.2), 4.2))   # scaled onto the page by layout
    for k, c in enumerate(checks):
        ax = fig.add_subplot(1, n, k + 1)
        measured, std, tol = c["measured"], c.get("measured_std"), c.get("tolerance")
        if std:
            ax.axhspan(measured - std, measured + std, color="0.88", zorder=0, label="measured +- std")
        ax.axhline(measured, color="C3", lw=1.5, label="measured")
        if tol:
            for edge in (measured - tol, measured + tol):
                ax.axhline(edge, color="C3", ls="--", lw=0.8)
        sims = np.asarray(c.get("simulated") or [], dtype=float)
        if len(sims):
            ax.plot(np.linspace(-0.15, 0.15, len(sims)) if len(sims) > 1 else [0.0], sims, "o", color="C0",
                    ms=4, label="simulated seeds")
            sd = c.get("simulated_std") or 0.0
            ax.errorbar([0.45], [c["simulated_mean"]], yerr=[sd], fmt="s", color="k", capsize=4,
                        label="mean +- std")
        unit = unit_of(c["test"], c["response"])
        ax.set(xlim=(-0.6, 0.8), xticks=[], ylabel=f"{c['response']} ({unit})" if unit not in ("1", "") else c["response"])
        met = {True: "met", False: "NOT met", None: "checked only"}[c.get("met")]
        ax.set_title(f"{c['test']}\n{met}" + (" [held out]" if c.get("held_out") else ""), fontsize=9)
        ax.tick_params(labelsize=8)
        ax.yaxis.label.set_size(8)
    fig.axes[0].legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig
