"""The torque on the picking wheel's teeth through a pass (the study's Figure 11)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..benchtests import film_picking


def tooth_torque_plot(run_dir: Path, s: film_picking.Settings, title: str = "") -> Figure:
    """Top: the torque on each tooth of the first row about its root, full size, against
    full-size time from the start of the pass (Froude: model time / sqrt(k)); bottom: about
    the axle, per tooth and the wheel's total. Full depth is shaded."""
    series = film_picking.torque_series(run_dir, s)
    t = (series.t - series.t[0]) / math.sqrt(s.scale)
    full = lambda v: film_picking.torque_to_full_size(s, v)                         # noqa: E731
    fig = Figure(figsize=(8.27, 7.0))
    top, bottom = fig.subplots(2, 1, sharex=True)
    for k in range(s.teeth):
        col = k * s.tooth_rows                                 # the first row's tooth k
        top.plot(t, full(np.where(series.in_soil[:, col], series.root[:, col], np.nan)), lw=1, label=f"tooth {k + 1}")
        bottom.plot(t, full(series.axis[:, col]), lw=0.8)
    bottom.plot(t, full(series.wheel), color="k", lw=1.2, label="wheel (all teeth)")
    for ax in (top, bottom):
        span = t[series.working]
        ax.axvspan(span.min(), span.max(), color="0.92", zorder=0)
        ax.axhline(0.0, color="0.5", lw=0.6)
    engaged = series.engaged
    top.set(ylabel="about its root, N m (tip in the soil)")
    top.set_title(title or "Torque on the teeth (full size; shaded: full depth)", fontsize=9)
    top.text(0.01, 0.03, f"a tooth while its tip is in the soil at full depth: mean "
             f"{full(series.root[engaged].mean()):.3g} N m, peak {full(series.root[engaged].max()):.3g} N m",
             transform=top.transAxes, va="bottom", fontsize=8)
    bottom.set(ylabel="about the axle, N m", xlabel="time from the start of the pass (full size), s")
    top.legend(fontsize=7, ncol=3, loc="upper right")
    bottom.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return fig
