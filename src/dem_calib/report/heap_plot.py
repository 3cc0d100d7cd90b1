"""Heap profile figure for the report: surface points and fitted slopes of every sector."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from ..responses.angle_of_repose import HeapAngle  # noqa: E402


def lab_line(heap: HeapAngle, reading: str, angle_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """(radius, height) in mm of the lab's angle drawn on the heap: for the height angle
    atan(H/R98) a cone from the toe (R98), for the slope through the sectors' mean fit at
    the middle of the fit range; above the plate only."""
    if reading == "height_angle":
        r0, h0 = heap.r98 * 1e3, 0.0
    else:
        r0 = float(np.mean(heap.fit_range)) * 1e3
        h0 = float(np.mean([s.intercept * 1e3 + s.slope * r0 for s in heap.sectors]))
    r = np.linspace(0.0, heap.r98 * 1e3, 40)
    h = h0 - (r - r0) * np.tan(np.radians(angle_deg))
    return r[h >= 0], h[h >= 0]


def plot_heap_profile(heap: HeapAngle, ax=None, title: str | None = None,
                      measured: tuple[str, float] | None = None) -> Figure:
    """Plot radius vs height above the plate (mm) per sector with its fitted line.

    Draws on `ax` if given (returning its figure), else on a new figure. The dashed
    verticals mark the fit range; the legend gives angle +- spread, H and R98.
    `measured` (reading, degrees) draws the lab's angle beside the simulated heap
    (`lab_line`).
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4))
    else:
        fig = ax.figure
    r_fit = np.array(heap.fit_range) * 1e3
    for i, s in enumerate(heap.sectors):
        color = f"C{i % 10}"
        label = f"{s.theta_deg[0]:.0f}-{s.theta_deg[1]:.0f} deg: {s.angle_deg:.1f}"
        ax.plot(np.array(s.r) * 1e3, np.array(s.height) * 1e3, ".", color=color, ms=4, label=label)
        ax.plot(r_fit, s.intercept * 1e3 + s.slope * r_fit, "-", color=color, lw=1)
    for r in r_fit:
        ax.axvline(r, color="0.6", ls="--", lw=0.8)
    if measured is not None:
        r, h = lab_line(heap, *measured)
        ax.plot(r, h, "k-", lw=2.0, alpha=0.6, label=f"lab {measured[0]}: {measured[1]:.1f}")
    ax.set_xlabel("radius from heap axis (mm)")
    ax.set_ylabel("surface height above plate (mm)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.set_title(title or "heap profile")
    ax.text(
        0.98, 0.97,
        f"angle {heap.angle_deg:.1f} ± {heap.angle_std_deg:.1f} deg\n"
        f"H {heap.height * 1e3:.1f} mm, R98 {heap.r98 * 1e3:.1f} mm\n"
        f"atan(H/R98) {heap.height_angle_deg:.1f} deg",
        transform=ax.transAxes, ha="right", va="top", fontsize=8,
    )
    ax.legend(fontsize=6, loc="lower left", title="sector: angle (deg)", title_fontsize=6)
    return fig


def plot_heap_side(heap: HeapAngle, atoms, ax=None, title: str | None = None,
                   measured: tuple[str, float] | None = None) -> Figure:
    """A side view of the settled heap: the grains of a slab through its axis (x - axis
    against height, mm; `atoms` has x, y, z, radius in m), with the lab's angle drawn on
    both sides (`lab_line`) when `measured` (reading, degrees) is given."""
    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 3.2))
    else:
        fig = ax.figure
    r = atoms.radius.to_numpy()
    slab = np.abs(atoms.y.to_numpy() - heap.axis[1]) < 2.0 * float(np.median(r))
    x = (atoms.x.to_numpy()[slab] - heap.axis[0]) * 1e3
    z = atoms.z.to_numpy()[slab] * 1e3
    ax.scatter(x, z, s=(2.0 * r[slab] * 1e3) ** 2 * 4, c=z, cmap="copper", linewidths=0)
    if measured is not None:
        r_lab, h_lab = lab_line(heap, *measured)
        for side in (-1, 1):
            ax.plot(side * r_lab, h_lab, "k--", lw=1.2)
        ax.text(0.02, 0.95, f"dashed: lab {measured[0]} {measured[1]:.1f} deg", transform=ax.transAxes,
                fontsize=7, va="top")
    ax.set_aspect("equal")
    ax.set_ylim(bottom=0)
    ax.set_xlabel("distance from heap axis (mm)")
    ax.set_ylabel("height (mm)")
    ax.set_title(title or "settled heap, side view", fontsize=9)
    return fig
