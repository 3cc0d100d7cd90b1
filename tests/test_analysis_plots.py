"""Smoke tests of the report figures: each returns a drawable Figure, no display needed."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from dem_calib.analysis import fit_response_surface
from dem_calib.doe import box_behnken, plackett_burman, screening_effects
from dem_calib.report import surface_plots


@pytest.fixture(scope="module")
def surface():
    x = box_behnken(3, 5)
    y = 40 + 2 * x[:, 0] - x[:, 1] ** 2 + np.random.default_rng(0).normal(0, 0.2, len(x))
    return fit_response_surface(pd.DataFrame(x, columns=["mu", "e", "mu_r"]), y)


@pytest.mark.parametrize("draw", [
    lambda s: surface_plots.contour_plot(s, "A", "e", at=[0, 0, 0]),
    lambda s: surface_plots.surface_3d_plot(s, "mu", "C", response="angle"),
    surface_plots.predicted_vs_actual,
    surface_plots.normal_probability_plot,
    lambda s: surface_plots.residuals_vs_run_order(s, run_order=np.arange(17, 0, -1)),
])
def test_surface_figures_render(surface, draw, tmp_path):
    fig = draw(surface)
    assert isinstance(fig, Figure)
    fig.savefig(tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 1000


def test_pareto_chart_draws_one_bar_per_factor_and_the_t_limit(tmp_path):
    d = plackett_burman(5)
    y = 3 * d[:, 0] + np.random.default_rng(1).normal(0, 0.5, 12)
    fig = surface_plots.pareto_chart(screening_effects(d, y, list("abcde")))
    ax = fig.axes[0]
    assert len(ax.patches) == 5 and len(ax.lines) == 1
    fig.savefig(tmp_path / "p.png")


def test_unknown_factor_is_refused(surface):
    with pytest.raises(ValueError, match="unknown factor"):
        surface_plots.contour_plot(surface, "A", "Z")
