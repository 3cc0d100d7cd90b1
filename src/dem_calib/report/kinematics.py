"""Outputs of `dem-calib kinematics`: the table of design numbers, the trajectories of two
adjacent teeth (the study's Figure 2), and the files kinematics.json, trajectory.csv and
trajectories.png."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from rich import box
from rich.console import Console
from rich.table import Table

from ..kinematics import WheelDesign, trajectories


def _rows(d: WheelDesign) -> list[tuple[str, str, str, str]]:
    """(quantity, equation, value, unit)."""
    mm = lambda v: f"{v * 1e3:.2f}"
    eq9 = "-" if math.isnan(d.protrusion_height_eq9_m) else mm(d.protrusion_height_eq9_m)
    return [
        ("angular speed omega", "2 pi n / 60", f"{d.omega_rad_s:.4f}", "rad/s"),
        ("speed ratio lambda", "5", f"{d.speed_ratio:.4f}", "-"),
        ("loops (lambda > 1)", "1", "yes" if d.loops else "no", ""),
        ("tip speed, min / max", "4", f"{d.tip_speed_min_m_s:.3f} / {d.tip_speed_max_m_s:.3f}", "m/s"),
        ("tip acceleration R omega^2", "3-4", f"{d.tip_acceleration_m_s2:.3f}", "m/s2"),
        ("interval between teeth t", "7", f"{d.tooth_interval_s:.4f}", "s"),
        ("pitch S = v0 t", "6, 8", mm(d.tooth_pitch_m), "mm"),
        (f"protrusion height h0 ({d.rotation}, exact)", "9", mm(d.protrusion_height_m), "mm"),
        ("h0, Eq. 9 as printed (down-cut, small-angle)", "9", eq9, "mm"),
        ("tips must reach h > depth + h0", "10", mm(d.required_penetration_m), "mm"),
    ]


def _depth_check(d: WheelDesign) -> str:
    if d.depth_ok is None:
        return "Eq. 10 not checked: give --penetration h (m) to check h - h0 > depth"
    return (f"Eq. 10: h - h0 = {(d.penetration_m - d.protrusion_height_m) * 1e3:.1f} mm "
            f"{'>' if d.depth_ok else '<='} depth {d.depth_m * 1e3:g} mm: "
            f"{'ok' if d.depth_ok else 'FAILS, the teeth leave film below the ridges'}")


def table_text(d: WheelDesign, width: int = 100) -> str:
    """The design numbers as a plain-text table, inputs in the title, warnings after it."""
    t = Table(title=f"picking wheel: v0 {d.forward_speed_m_s:g} m/s, n {d.rpm:g} rpm, "
                    f"R {d.radius_m:g} m, z {d.teeth}, depth {d.depth_m:g} m, {d.rotation}",
              box=box.SIMPLE)
    for name, justify in (("quantity", "left"), ("Eq.", "left"), ("value", "right"), ("unit", "left")):
        t.add_column(name, justify=justify)
    for row in _rows(d):
        t.add_row(*row)
    console = Console(width=width, color_system=None, highlight=False)
    with console.capture() as cap:
        console.print(t)
    return "\n".join([cap.get().rstrip(), _depth_check(d), *(f"warning: {w}" for w in d.warnings)])


def trajectory_figure(d: WheelDesign) -> Figure:
    """Tooth 1 and tooth 2 over two turns (mm; y up from the tips' lowest point), the soil
    surface at the penetration (the required one without --penetration), the depth to
    clear below it, the lowest junction at height h0 and the pitch S."""
    tr = trajectories(d)
    h = d.penetration_m or d.required_penetration_m
    r, s, h0 = d.radius_m * 1e3, d.tooth_pitch_m * 1e3, d.protrusion_height_m * 1e3
    x = np.concatenate([tr["x1_m"], tr["x2_m"]]) * 1e3
    ylim = (-0.25 * r, 2.3 * r)
    fig = Figure(figsize=(9, 0.8 + 9 * (ylim[1] - ylim[0]) / (x.max() - x.min())), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.plot(tr["x1_m"] * 1e3, tr["y1_m"] * 1e3, label="tooth 1")
    ax.plot(tr["x2_m"] * 1e3, tr["y2_m"] * 1e3, label="tooth 2")
    ax.axhline(h * 1e3, color="0.4", lw=1, label=f"soil surface (h = {h * 1e3:.1f} mm)")
    ax.axhline((h - d.depth_m) * 1e3, color="0.4", lw=1, ls=":",
               label=f"depth to clear ({d.depth_m * 1e3:g} mm)")
    ax.plot([s / 2], [h0], "kx", label=f"lowest junction, h0 = {h0:.1f} mm")
    ax.annotate("", (0, -0.12 * r), (s, -0.12 * r), arrowprops={"arrowstyle": "<->", "lw": 0.8})
    ax.text(s + 0.05 * r, -0.12 * r, f"S = {s:.1f} mm", va="center", fontsize=8)
    ax.set_aspect("equal")
    ax.set(xlabel="x, forward (mm)", ylabel="y above the tips' lowest point (mm)", ylim=ylim,
           title=f"tooth-tip trajectories: v0 {d.forward_speed_m_s:g} m/s, n {d.rpm:g} rpm, "
                 f"R {r:g} mm, z {d.teeth}, lambda {d.speed_ratio:.3f}, {d.rotation}")
    ax.legend(fontsize=7, loc="upper right", ncols=2)
    return fig


def write_kinematics(d: WheelDesign, out: Path) -> list[Path]:
    """OUT/kinematics.json (the numbers), OUT/trajectory.csv (two turns of both teeth, SI)
    and OUT/trajectories.png."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "kinematics.json", out / "trajectory.csv", out / "trajectories.png"]
    paths[0].write_text(json.dumps(d.as_dict(), indent=2) + "\n")
    pd.DataFrame({k: np.round(v, 9) + 0.0 for k, v in trajectories(d).items()}).to_csv(paths[1], index=False)
    trajectory_figure(d).savefig(paths[2], dpi=150)
    return paths
