"""A sequential stage along the way: what each run read, what the surrogates said at the
point most likely to verify after every batch, and how the intervals narrowed."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure


def sequence_plot(history: pd.DataFrame, runs: pd.DataFrame, targets: list[tuple[str, str, float, float, str]],
                  names: list[str], lows, highs) -> Figure:
    """`targets`: (label, response column, measured value, tolerance, unit) per measurement.
    One panel per measurement (the runs' readings in run order, the surrogate's mean +- 2 sd
    at the candidate after each batch, the measured value and its tolerance), and one of
    the 95 % interval widths as a fraction of each parameter's range."""
    fig = Figure(figsize=(8.27, 2.6 * (len(targets) + 1)))
    done = runs[runs.status == "done"].drop_duplicates("key").reset_index(drop=True)
    x_batch = history["runs"].to_numpy()
    for k, (label, col, value, tol, unit) in enumerate(targets):
        ax = fig.add_subplot(len(targets) + 1, 1, k + 1)
        readings = done[col] if col in done else pd.Series(dtype=float)
        ax.plot(np.arange(1, len(done) + 1), readings, "o", color="C0", ms=4, label="run's reading")
        if f"{label}.mean" in history:
            mean, sd = history[f"{label}.mean"].to_numpy(), history[f"{label}.sd"].to_numpy()
            ax.errorbar(x_batch, mean, yerr=2 * sd, fmt="s-", color="k", ms=4, capsize=3,
                        label="surrogate at the candidate, mean +- 2 sd")
        ax.axhline(value, color="C3", lw=1.2, label="measured")
        if tol:
            ax.axhspan(value - tol, value + tol, color="C3", alpha=0.12, label="tolerance")
        response = label.rpartition(".")[2]
        ax.set(ylabel=response if unit in ("1", "") else f"{response} ({unit})", xlim=(0.5, max(len(done), 1) + 0.5))
        ax.set_title(label, fontsize=9)
        ax.legend(fontsize=6, loc="best")
        ax.tick_params(labelsize=7)
    ax = fig.add_subplot(len(targets) + 1, 1, len(targets) + 1)
    for n, lo, hi in zip(names, lows, highs):
        if f"{n}.low" in history:
            width = (history[f"{n}.high"] - history[f"{n}.low"]) / (hi - lo)
            ax.plot(x_batch, width, "o-", ms=4, label=n)
    ax.axhline(0.5, color="0.5", ls="--", lw=0.8, label="identified below")
    ax.set(xlabel="runs so far", ylabel="95 % width / range", ylim=(0, 1.05), xlim=(0.5, max(len(done), 1) + 0.5))
    ax.legend(fontsize=6, loc="best")
    ax.tick_params(labelsize=7)
    fig.tight_layout()
    return fig
