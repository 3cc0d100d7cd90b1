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


def test_verification_plot_puts_each_measurement_beside_its_seeds():
    from dem_calib.report.verification_plot import verification_plot
    checks = [{"test": "funnel", "response": "angle_of_repose", "measured": 38.0, "measured_std": 1.0,
               "tolerance": 1.0, "simulated": [37.5, 38.9], "simulated_mean": 38.2, "simulated_std": 1.0,
               "met": True, "held_out": False},
              {"test": "collision", "response": "landing_distance", "measured": 0.013, "measured_std": None,
               "tolerance": 0.0004, "simulated": [0.0128], "simulated_mean": 0.0128, "simulated_std": None,
               "met": True, "held_out": False}]
    fig = verification_plot(checks, lambda t, r: {"funnel": "deg", "collision": "m"}[t])
    assert len(fig.axes) == 2
    first = fig.axes[0]
    assert [line.get_ydata()[0] for line in first.lines[:3]] == [38.0, 37.0, 39.0]   # measured, tolerance
    assert list(first.lines[3].get_ydata()) == [37.5, 38.9]                           # the seeds
    assert first.get_ylabel() == "angle_of_repose (deg)" and "met" in first.get_title()
    assert fig.axes[1].get_ylabel() == "landing_distance (m)"


def test_contour_in_actual_units_with_target_and_chosen_point(surface):
    from dem_calib.space import FactorSpace
    space = FactorSpace(tuple(surface.names), np.array([0.2, 0.5, 0.1]), np.array([0.6, 1.0, 0.5]), {})
    fig = surface_plots.contour_plot(surface, surface.names[0], surface.names[1], space=space,
                                     target=float(surface.predict(np.zeros((1, 3)))[0]), chosen=np.zeros(3))
    ax = fig.axes[0]
    assert tuple(ax.get_xlim()) == pytest.approx((0.2, 0.6)) and tuple(ax.get_ylim()) == pytest.approx((0.5, 1.0))
    star = ax.collections[-1].get_offsets()[0]
    assert list(star) == pytest.approx([0.4, 0.75])             # the coded centre in actual units


def test_the_lab_angle_is_drawn_on_the_heap_where_its_reading_is_taken():
    """Height angle: a cone from the toe (R98) at the lab's angle; slope: a line at the
    lab's angle through the sectors' mean fit in the middle of the fit range."""
    import math
    from dem_calib.report.heap_plot import lab_line, plot_heap_side
    from dem_calib.responses.angle_of_repose import heap_angle
    from synthetic import BASE_Z, make_heap
    x, y, z = make_heap(35.0)
    z = z - BASE_Z                                                    # the plate at z = 0, as in the decks
    heap = heap_angle(x, y, z, 0.001, 0.0)
    r, h = lab_line(heap, "height_angle", 40.0)
    assert h[-1] == pytest.approx(0.0, abs=1e-9) and r[-1] == pytest.approx(heap.r98 * 1e3)
    assert np.polyfit(r, h, 1)[0] == pytest.approx(-math.tan(math.radians(40.0)))
    r, h = lab_line(heap, "angle_of_repose", heap.angle_deg)          # the lab agrees with the heap
    mid = np.mean(heap.fit_range) * 1e3
    fitted = np.mean([s.intercept * 1e3 + s.slope * mid for s in heap.sectors])
    assert np.interp(mid, r, h) == pytest.approx(fitted, rel=1e-6)
    atoms = pd.DataFrame({"x": x, "y": y, "z": z, "radius": 0.001})
    fig = plot_heap_side(heap, atoms, measured=("height_angle", 40.0))
    assert len(fig.axes[0].lines) == 2 and fig.axes[0].get_aspect() == 1.0


def _legend_labels(ax) -> list[str]:
    legend = ax.get_legend()
    return [] if legend is None else [t.get_text() for t in legend.get_texts()]


def test_a_contour_slice_lists_only_the_runs_drawn_on_it(surface):
    held = surface_plots.contour_plot(surface, "A", "B", at=[0, 0, 0.3]).axes[0]     # no run has C = 0.3
    assert not any("design runs" in label for label in _legend_labels(held))
    assert "no design run lies on this slice" in held.get_title()
    on = int(np.isclose(surface.coded.to_numpy()[:, 2], 0).sum())
    centre = surface_plots.contour_plot(surface, "A", "B", at=[0, 0, 0]).axes[0]
    assert _legend_labels(centre) == [f"design runs on this slice ({on})"]
    assert len(centre.collections[-1].get_offsets()) == on


def test_the_measured_contours_label_stands_clear_of_the_star_and_the_runs(surface):
    """The calibrated point lies on the measured contour (as it does after a calibration):
    the label goes elsewhere on that contour, not under the star or a run's marker."""
    chosen = np.array([0.2, 0.0, 0.0])
    target = float(surface.predict(chosen[None])[0])
    fig = surface_plots.contour_plot(surface, "A", "B", target=target, chosen=chosen)
    fig.canvas.draw()
    ax = fig.axes[0]
    [label] = [t for t in ax.texts if t.get_text().startswith("measured")]
    box = label.get_window_extent().padded(8 * fig.dpi / 72)            # the star's radius, 7 pt, and a point
    markers = np.vstack([c.get_offsets() for c in ax.collections[-2:]])   # the runs on the slice, the star
    assert len(markers) > 1
    assert not any(box.contains(*ax.transData.transform(m)) for m in markers)
