"""The torque on the picking wheel's teeth through a pass (the study's Figure 11)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..benchtests import film_picking


def tooth_torque_plot(run_dir: Path, s: film_picking.Settings, title: str = "") -> Figure:
    """Top: the torque on each tooth of the first row about its root, full size, against
    full-size time from the start of the pass (Froude: model time / sqrt(k)); below: about
    the axle, per tooth and the wheel's total; with elastic teeth (`tooth_stiffness`), at
    the bottom how far each tooth bent back about its root (deg). Full depth is shaded."""
    series = film_picking.torque_series(run_dir, s)
    t = (series.t - series.t[0]) / math.sqrt(s.scale)
    full = lambda v: film_picking.torque_to_full_size(s, v)                         # noqa: E731
    elastic = s.tooth_stiffness is not None
    fig = Figure(figsize=(8.27, 9.5 if elastic else 7.0))
    axes = fig.subplots(3 if elastic else 2, 1, sharex=True)
    top, bottom = axes[0], axes[1]
    for k in range(s.teeth):
        col = k * s.tooth_rows                                 # the first row's tooth k
        top.plot(t, full(np.where(series.in_soil[:, col], series.root[:, col], np.nan)), lw=1, label=f"tooth {k + 1}")
        bottom.plot(t, full(series.axis[:, col]), lw=0.8)
        if elastic:
            axes[2].plot(t, np.degrees(series.deflection[:, col]), lw=0.8)
    bottom.plot(t, full(series.wheel), color="k", lw=1.2, label="wheel (all teeth)")
    if elastic:
        engaged = series.engaged
        axes[2].set(ylabel=f"bent back about its root, deg\n({s.tooth_stiffness:g} N m/rad)")
        axes[2].text(0.01, 0.97, f"at full depth with its tip in the soil: mean "
                     f"{np.degrees(series.deflection[engaged].mean()):.2g} deg, peak "
                     f"{np.degrees(series.deflection[engaged].max()):.2g} deg",
                     transform=axes[2].transAxes, va="top", fontsize=8)
    for ax in axes:
        span = t[series.working]
        ax.axvspan(span.min(), span.max(), color="0.92", zorder=0)
        ax.axhline(0.0, color="0.5", lw=0.6)
    engaged = series.engaged
    top.set(ylabel="about its root, N m (tip in the soil)")
    top.set_title(title or "Torque on the teeth (full size; shaded: full depth)", fontsize=9)
    top.text(0.01, 0.03, f"a tooth while its tip is in the soil at full depth: mean "
             f"{full(series.root[engaged].mean()):.3g} N m, peak {full(series.root[engaged].max()):.3g} N m",
             transform=top.transAxes, va="bottom", fontsize=8)
    bottom.set(ylabel="about the axle, N m")
    axes[-1].set(xlabel="time from the start of the pass (full size), s")
    top.legend(fontsize=7, ncol=3, loc="upper right")
    bottom.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    return fig
