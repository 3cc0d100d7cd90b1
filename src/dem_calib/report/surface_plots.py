"""Figures of a fitted response surface and of a screening, for the report.

Every function returns a matplotlib Figure drawn on an Agg canvas (no pyplot state, no
display needed); the caller saves it. Factors are given by letter ('A') or name.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy import stats

from dem_calib.analysis import ResponseSurface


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


def contour_plot(surface: ResponseSurface, x: str, y: str, at=None, levels: int = 12,
                 resolution: int = 60, response: str = "response", space=None, target: float | None = None,
                 chosen=None) -> Figure:
    """Contours of the prediction over factors x and y (others at coded ``at``, else at
    ``chosen``, else the centre), with the design runs that lie on this slice. With
    ``space`` (the design's FactorSpace) the axes are in actual units; ``target`` draws the
    measured value's contour in bold and ``chosen`` (coded) marks the calibrated point."""
    i, j = _index(surface, x), _index(surface, y)
    u, v, z, on = _slice(surface, i, j, chosen if at is None else at, resolution)

    def actual(coded, k):
        if space is None:
            return np.asarray(coded, dtype=float)
        return space.lows[k] + (np.asarray(coded, dtype=float) + 1.0) / 2.0 * (space.highs[k] - space.lows[k])

    ux, vx = actual(u, i), actual(v, j)
    fig = _figure()
    ax = fig.add_subplot()
    filled = ax.contourf(ux, vx, z, levels=levels, cmap="viridis")
    ax.clabel(ax.contour(ux, vx, z, levels=levels, colors="k", linewidths=0.5), fontsize=7)
    fig.colorbar(filled, ax=ax, label=response)
    if target is not None and z.min() <= target <= z.max():
        ax.clabel(ax.contour(ux, vx, z, levels=[target], colors="white", linewidths=2.2), fmt="measured %.4g",
                  fontsize=7)
    design = surface.coded.to_numpy()[on]
    ax.scatter(actual(design[:, i], i), actual(design[:, j], j), c="red", edgecolors="k", zorder=3,
               clip_on=False, label="design runs")
    if chosen is not None:
        ax.scatter([actual(chosen[i], i)], [actual(chosen[j], j)], marker="*", s=180, c="white",
                   edgecolors="k", zorder=4, clip_on=False, label="calibrated point")
    label = (lambda k: f"{list(surface.factors)[k]}: {surface.names[k]}") if space is not None else \
        (lambda k: _label(surface, k))
    ax.set(xlabel=label(i), ylabel=label(j), xlim=(ux.min(), ux.max()), ylim=(vx.min(), vx.max()))
    ax.legend(loc="upper right", fontsize=7)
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
