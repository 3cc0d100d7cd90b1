"""Figures of a fitted response surface and of a screening, for the report.

Every function returns a matplotlib Figure drawn on an Agg canvas (no pyplot state, no
display needed); the caller saves it. Factors are given by letter ('A') or name.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.path import Path
from scipy import stats

from ..analysis import ResponseSurface

from ..numbers import fmt, unit_of


def _figure(**kwargs) -> Figure:
    fig = Figure(figsize=kwargs.pop("figsize", (5.5, 4.5)), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _index(surface: ResponseSurface, factor: str) -> int:
    letters = list(surface.factors)
    if factor in letters:
        return letters.index(factor)
    if factor in surface.names:
        return surface.names.index(factor)
    raise ValueError(f"unknown factor {factor!r}; use one of {letters} or {surface.names}")


def _label(surface: ResponseSurface, i: int) -> str:
    letter = list(surface.factors)[i]
    return f"{letter}: {surface.factors[letter]} (coded)"


def _slice(surface, i, j, at, resolution):
    """Prediction over the [-1, 1] square of factors i, j, the others held at ``at``,
    and the mask of design runs lying on that slice (other factors equal to ``at``)."""
    base = np.zeros(len(surface.names)) if at is None else np.asarray(at, dtype=float)
    u, v = np.meshgrid(np.linspace(-1, 1, resolution), np.linspace(-1, 1, resolution))
    points = np.tile(base, (u.size, 1))
    points[:, i], points[:, j] = u.ravel(), v.ravel()
    others = [m for m in range(len(base)) if m not in (i, j)]
    on = np.all(np.isclose(surface.coded.to_numpy()[:, others], base[others]), axis=1)
    return u, v, surface.predict(points).reshape(u.shape), on


def _label_spots(ax, contours, taken: list, half, margin: float = 0.06, always: bool = False):
    """Per level of `contours`, a label spot on its line, at least `margin` in from the
    axes' edges: of the points where a label box of half-size `half` (axes fractions)
    stays a box's width clear of every `taken` box ((centre, half-size) pairs in axes
    fractions: the markers, the labels placed so far), the one nearest the line's middle;
    else the clearest point, which a level gets only if it overlaps nothing, or `always`.
    Returns (levels, spots in data coordinates) for clabel(manual=...); the chosen boxes
    join `taken`."""
    to_axes = ax.transData + ax.transAxes.inverted()
    half = np.asarray(half, dtype=float)
    levels, spots = [], []
    for level, path in zip(contours.levels, contours.get_paths()):
        vertices = path.vertices if path.codes is None else path.vertices[path.codes != Path.CLOSEPOLY]
        points = to_axes.transform(vertices) if len(vertices) else np.empty((0, 2))
        points = points[np.all((points > margin) & (points < 1 - margin), axis=1)]
        if not len(points):
            continue
        clearance = np.full(len(points), 2.0)
        if taken:
            centres = np.array([c for c, _ in taken])
            reach = half + np.array([h for _, h in taken])
            clearance = np.minimum(2.0, np.min(np.max(np.abs(points[:, None] - centres[None]) / reach[None],
                                                      axis=2), axis=1))
        middle = np.linalg.norm(points - points.mean(axis=0), axis=1)
        k = int(np.lexsort((middle, -clearance))[0])                   # clearest, then nearest mid-line
        if clearance[k] < 1.0 and not always:                          # 1: the boxes touch
            continue
        taken.append((points[k], half))
        levels.append(level)
        spots.append(tuple(to_axes.inverted().transform(points[k])))
    return levels, spots


def _half_box(ax, text: str, size: float) -> tuple[float, float]:
    """Half the size (axes fractions) of the square a label of `text` at font `size` (pt)
    covers at any rotation (labels follow their line): its half length either way."""
    box, half = ax.get_window_extent(), 0.5 * max(len(text) * 0.6, 1.3) * size * ax.figure.dpi / 72.0
    return (half / box.width, half / box.height)


def contour_plot(surface: ResponseSurface, x: str, y: str, at=None, levels: int = 12,
                 resolution: int = 60, response: str = "response", space=None, target: float | None = None,
                 chosen=None) -> Figure:
    """Contours of the prediction over factors x and y (others at coded ``at``, else at
    ``chosen``, else the centre), with the design runs that lie on this slice (the title
    says so when none does). With ``space`` (the design's FactorSpace) the axes are in
    actual units; ``target`` draws the measured value's contour in bold and ``chosen``
    (coded) marks the calibrated point. Contour labels are placed clear of the markers."""
    i, j = _index(surface, x), _index(surface, y)
    held = chosen if at is None else at
    u, v, z, on = _slice(surface, i, j, held, resolution)

    def actual(coded, k):
        if space is None:
            return np.asarray(coded, dtype=float)
        return space.lows[k] + (np.asarray(coded, dtype=float) + 1.0) / 2.0 * (space.highs[k] - space.lows[k])

    ux, vx = actual(u, i), actual(v, j)
    fig = _figure(figsize=(5.5, 5.0))
    ax = fig.add_subplot()
    ax.set(xlim=(ux.min(), ux.max()), ylim=(vx.min(), vx.max()))
    filled = ax.contourf(ux, vx, z, levels=levels, cmap="viridis")
    lines = ax.contour(ux, vx, z, levels=levels, colors="k", linewidths=0.5)
    fig.colorbar(filled, ax=ax, label=response)
    runs = surface.coded.to_numpy()[on]
    rx, ry = actual(runs[:, i], i), actual(runs[:, j], j)
    star = None if chosen is None else (actual(chosen[i], i), actual(chosen[j], j))
    to_axes = ax.transData + ax.transAxes.inverted()
    dot = np.asarray(_half_box(ax, "o", 7))                        # a marker's half size, about 4 pt
    taken = [(p, dot) for p in to_axes.transform(np.column_stack([rx, ry]))] if len(runs) else []
    taken += [] if star is None else [(to_axes.transform([star])[0], 2 * dot)]
    if target is not None and z.min() <= target <= z.max():
        measured = ax.contour(ux, vx, z, levels=[target], colors="white", linewidths=2.2)
        text = f"measured {target:.4g}"
        lv, spots = _label_spots(ax, measured, taken, _half_box(ax, text, 7), always=True)
        if spots:
            ax.clabel(measured, levels=lv, manual=spots, fmt=lambda _: text, fontsize=7)
    lv, spots = _label_spots(ax, lines, taken, _half_box(ax, "00.00", 7))
    if spots:
        ax.clabel(lines, levels=lv, manual=spots, fontsize=7)
    if len(runs):
        ax.scatter(rx, ry, c="red", edgecolors="k", zorder=3, clip_on=False,
                   label=f"design runs on this slice ({len(runs)})")
    if star is not None:
        ax.scatter(*star, marker="*", s=180, c="white", edgecolors="k", zorder=4, clip_on=False,
                   label="calibrated point")
    label = (lambda k: f"{list(surface.factors)[k]}: {surface.names[k]}") if space is not None else \
        (lambda k: _label(surface, k))
    ax.set(xlabel=label(i), ylabel=label(j))
    others = [k for k in range(len(surface.names)) if k not in (i, j)]
    if others:
        base = np.zeros(len(surface.names)) if held is None else np.asarray(held, dtype=float)
        where = "the calibrated point" if at is None and chosen is not None else \
            ("the centre" if held is None else "the values given")
        values = ", ".join(f"{surface.names[k]} {fmt(actual(base[k], k), unit_of(surface.names[k]), True)}"
                           if space is not None else f"{surface.names[k]} {base[k]:.2f} (coded)" for k in others)
        ax.set_title(f"held at {where}: {values}" + ("" if len(runs) else "\nno design run lies on this slice"),
                     fontsize=8, wrap=True)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), fontsize=7, ncols=2, frameon=False)
    return fig


def surface_3d_plot(surface: ResponseSurface, x: str, y: str, at=None, resolution: int = 40,
                    response: str = "response") -> Figure:
    """3D response surface over factors x and y (others at coded ``at``), with the
    observed runs on this slice as points and contours projected below (as in the
    study's Figure 10)."""
    i, j = _index(surface, x), _index(surface, y)
    u, v, z, on = _slice(surface, i, j, at, resolution)
    fig = _figure(figsize=(6.5, 5))
    ax = fig.add_subplot(projection="3d")
    floor = min(z.min(), surface.y.min())
    ax.plot_surface(u, v, z, cmap="viridis", alpha=0.8, linewidth=0)
    ax.contour(u, v, z, zdir="z", offset=floor, cmap="viridis")
    design = surface.coded.to_numpy()[on]
    ax.scatter(design[:, i], design[:, j], surface.y[on], c="red", edgecolors="k", depthshade=False)
    ax.set(xlabel=_label(surface, i), ylabel=_label(surface, j), zlabel=response,
           zlim=(floor, max(z.max(), surface.y.max())))
    return fig


def predicted_vs_actual(surface: ResponseSurface, response: str = "response") -> Figure:
    """Fitted against observed values with the 1:1 line."""
    fig = _figure()
    ax = fig.add_subplot()
    ax.scatter(surface.y, surface.fitted, edgecolors="k")
    ends = [min(surface.y.min(), surface.fitted.min()), max(surface.y.max(), surface.fitted.max())]
    ax.plot(ends, ends, "k--", linewidth=1)
    ax.set(xlabel=f"actual {response}", ylabel=f"predicted {response}",
           title=f"R2 = {surface.r2:.4f}")
    return fig


def normal_probability_plot(surface: ResponseSurface) -> Figure:
    """Residuals against normal quantiles; a straight line means normal errors."""
    fig = _figure()
    ax = fig.add_subplot()
    stats.probplot(surface.residuals, dist="norm", plot=ax)
    ax.set(title="Normal probability plot of residuals", ylabel="residual")
    return fig


def residuals_vs_run_order(surface: ResponseSurface, run_order=None) -> Figure:
    """Residuals in the order the runs were made (default: row order); a trend points to
    drift, e.g. a changed build or machine between runs."""
    order = np.arange(1, len(surface.y) + 1) if run_order is None else np.asarray(run_order)
    sort = np.argsort(order)
    fig = _figure()
    ax = fig.add_subplot()
    ax.plot(order[sort], surface.residuals[sort], "o-")
    ax.axhline(0, color="k", linewidth=1)
    ax.set(xlabel="run order", ylabel="residual")
    return fig


def pareto_chart(effects: pd.DataFrame, alpha: float = 0.05) -> Figure:
    """Bars of |t| per factor from ``dem_calib.doe.screening_effects`` (Pareto order),
    with the two-sided t limit at ``alpha`` for the error df the screening had."""
    fig = _figure()
    ax = fig.add_subplot()
    t = effects["t"].abs().to_numpy()
    colours = np.where(effects["effect"] > 0, "tab:orange", "tab:blue")
    ax.bar(effects["factor"], t, color=colours)
    df_error = effects.attrs.get("df_error")
    if df_error:
        limit = stats.t.isf(alpha / 2, df_error)
        ax.axhline(limit, color="k", linestyle="--", label=f"t limit ({alpha:g}, {df_error} df)")
        ax.legend(fontsize=7)
    ax.set(ylabel="|t| of effect", title="Pareto chart (orange: positive, blue: negative)")
    ax.tick_params(axis="x", rotation=45)
    return fig
