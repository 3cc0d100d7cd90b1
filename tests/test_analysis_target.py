"""Target solving on analytic surfaces whose solution sets are known in closed form."""

import json

import numpy as np
import pandas as pd
import pytest

from dem_calib.analysis import fit_response_surface, solve_target, solve_targets
from dem_calib.doe import multilevel_factorial


def _surface(fun, k, noise=0.0, seed=0):
    """Quadratic fitted to ``fun`` on a 3^k factorial plus 3 centre runs (exact if noise=0)."""
    x = np.vstack([multilevel_factorial([3] * k), np.zeros((3, k))])
    y = fun(x) + np.random.default_rng(seed).normal(0, noise, len(x))
    return fit_response_surface(pd.DataFrame(x, columns=["mu", "e", "mu_r"][:k]), y)


PLANE = lambda x: 3 * x[:, 0] + 0.2 * x[:, 1] + 0.1 * x[:, 2]  # noqa: E731


def test_plane_solution_set_minimum_norm_point_and_identifiability():
    s = _surface(PLANE, 3)
    sol = solve_target(s, 1.0)
    assert sol.reachable and sol.rule == "nearest_centre" and "nearest the design centre" in sol.rule_description
    assert len(sol.samples) > 50
    assert np.allclose(s.predict(sol.samples), 1.0, atol=1e-6)
    assert np.all(np.abs(sol.samples) <= 1 + 1e-9)
    g = np.array([3, 0.2, 0.1])
    assert np.allclose(sol.point, g / (g @ g), atol=1e-5)  # projection of the centre
    assert np.linalg.norm(sol.point) <= np.linalg.norm(sol.samples, axis=1).min() + 1e-9
    assert sol.predicted == pytest.approx(1.0, abs=1e-6)
    assert np.allclose(sol.gradient, g)
    assert sol.extent["mu"] == pytest.approx(((1 - 0.3) / 3, (1 + 0.3) / 3), abs=1e-5)
    assert sol.extent["e"] == pytest.approx((-1, 1), abs=1e-5)
    assert sol.unidentified == ["e", "mu_r"]
    assert sol.direction is None
    json.dumps(sol.to_dict(), allow_nan=False)


def test_ellipse_minimum_norm_point_on_the_short_axis():
    s = _surface(lambda x: x[:, 0] ** 2 + 4 * x[:, 1] ** 2, 2)
    sol = solve_target(s, 0.64)
    assert sol.reachable
    assert np.allclose(s.predict(sol.samples), 0.64, atol=1e-6)
    assert np.allclose(np.abs(sol.point), [0, 0.4], atol=1e-4)
    assert sol.extent["mu"] == pytest.approx((-0.8, 0.8), abs=1e-4)
    assert sol.extent["e"] == pytest.approx((-0.4, 0.4), abs=1e-4)
    assert sol.unidentified == ["mu"]


@pytest.mark.parametrize("target, corner, best", [(10.0, 1, 3.3), (-10.0, -1, -3.3)])
def test_unreachable_target_reports_best_point_and_direction(target, corner, best):
    sol = solve_target(_surface(PLANE, 3), target)
    assert not sol.reachable
    assert np.allclose(sol.point, corner) and sol.predicted == pytest.approx(best)
    assert sol.box_range == pytest.approx((-3.3, 3.3))
    assert sol.direction == {"mu": corner, "e": corner, "mu_r": corner}
    assert len(sol.samples) == 0 and sol.extent == {}


def test_unreachable_beyond_an_interior_maximum_moves_only_the_bounded_factor():
    s = _surface(lambda x: 5 - x[:, 0] ** 2 + x[:, 1], 2)
    sol = solve_target(s, 10.0)
    assert not sol.reachable
    assert np.allclose(sol.point, [0, 1], atol=1e-5) and sol.predicted == pytest.approx(6.0)
    assert sol.direction == {"mu": 0, "e": 1}


def test_prediction_interval_at_the_chosen_point():
    s = _surface(PLANE, 3, noise=0.05)
    sol = solve_target(s, 0.5, alpha=0.1)
    lo, hi = s.prediction_interval(sol.point, alpha=0.1)
    assert sol.interval == pytest.approx((lo[0], hi[0]))
    assert sol.interval[0] < 0.5 < sol.interval[1]


def test_unknown_rule_is_refused():
    with pytest.raises(ValueError, match="rule"):
        solve_target(_surface(PLANE, 3), 1.0, rule="cheapest")


def test_two_responses_identify_two_factors():
    x = np.vstack([multilevel_factorial([3, 3]), np.zeros((3, 2))])
    rng = np.random.default_rng(1)
    frame = pd.DataFrame(x, columns=["mu", "e"])
    s1 = fit_response_surface(frame, 1 + x[:, 0] + x[:, 1] + rng.normal(0, 0.02, len(x)), "linear")
    s2 = fit_response_surface(frame, 2 + x[:, 0] - x[:, 1] + rng.normal(0, 0.02, len(x)), "linear")
    sol = solve_targets({"angle": s1, "slip": s2}, {"angle": 1.5, "slip": 2.1})
    b1, b2 = s1.params, s2.params
    exact = np.linalg.solve([b1[1:], b2[1:]], [1.5 - b1[0], 2.1 - b2[0]])
    assert np.allclose(sol.point, exact, atol=1e-5)
    assert sol.objective == pytest.approx(0, abs=1e-8)
    assert sol.predicted["angle"] == pytest.approx(1.5, abs=1e-5)
    lo, hi = sol.intervals["slip"]
    assert lo < 2.1 < hi
    json.dumps(sol.to_dict(), allow_nan=False)
    assert sol.reachable and sol.unidentified == []


def test_joint_targets_in_measurement_units_name_the_factor_no_target_sees():
    """Three factors, two responses that ignore the third: the joint solution meets both
    (scales are the measurements' std) and names the third as unidentified; a pair of
    contradictory targets is a compromise, not reachable."""
    x = np.vstack([multilevel_factorial([3, 3, 3]), np.zeros((3, 3))])
    rng = np.random.default_rng(2)
    frame = pd.DataFrame(x, columns=["mu", "e", "mur"])
    s1 = fit_response_surface(frame, 30 + 5 * x[:, 0] + rng.normal(0, 0.05, len(x)), "linear")
    s2 = fit_response_surface(frame, 0.15 + 0.02 * x[:, 1] + rng.normal(0, 1e-4, len(x)), "linear")
    sol = solve_targets({"angle": s1, "roll": s2}, {"angle": 32.0, "roll": 0.14},
                        scales={"angle": 1.0, "roll": 0.005})
    assert sol.reachable and sol.unidentified == ["mur"]
    assert sol.standardized_errors["roll"] == pytest.approx(0, abs=1e-3)
    assert sol.point[0] == pytest.approx(0.4, abs=0.02) and sol.point[1] == pytest.approx(-0.5, abs=0.02)
    again = solve_targets({"a": s1, "b": s1}, {"a": 28.0, "b": 33.0}, scales={"a": 1.0, "b": 1.0})
    assert not again.reachable and again.predicted["a"] == pytest.approx(30.5, abs=0.1)


def test_a_joint_miss_says_which_target_and_why():
    """Two targets on one surface that contradict each other are each reachable alone (the
    surfaces disagree); a target beyond every point of the box is outside what the ranges
    give, with the span; a quadratic that misses its own deterministic runs by more than
    the reading's scale says so."""
    x = np.vstack([multilevel_factorial([3, 3]), np.zeros((1, 2))])
    frame = pd.DataFrame(x, columns=["mu", "e"])
    s1 = fit_response_surface(frame, 30 + 5 * x[:, 0], "linear")
    both = solve_targets({"a": s1, "b": s1}, {"a": 28.0, "b": 33.0}, scales={"a": 1.0, "b": 1.0})
    assert set(both.misses) == {"a", "b"} and all("the surfaces disagree" in w for w in both.misses.values())
    s2 = fit_response_surface(frame, 0.15 + 0.02 * x[:, 1], "linear")
    far = solve_targets({"a": s1, "roll": s2}, {"a": 40.0, "roll": 0.15}, scales={"a": 1.0, "roll": 0.005})
    assert list(far.misses) == ["a"] and far.misses["a"].startswith("outside what the ranges give (its surface spans 25 to 35)")
    assert far.summary()["misses"] == far.misses
    fine = np.vstack([multilevel_factorial([5, 5])])
    step = fit_response_surface(pd.DataFrame(fine, columns=["mu", "e"]), 30 + 5 * np.tanh(4 * fine[:, 0]))
    bent = solve_targets({"a": step, "roll": s2}, {"a": 40.0, "roll": 0.15}, scales={"a": 0.5, "roll": 0.005})
    assert "surface misses its own runs by" in bent.misses["a"] and "more than the reading's scale 0.5" in bent.misses["a"]
