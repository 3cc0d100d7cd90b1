"""Designs checked for their defining properties (run counts, levels, orthogonality,
balance, rotatability), coding, screening effects, steepest ascent and the run table."""

import numpy as np
import pytest

from dem_calib.doe import (ascent_path, best_step, box_behnken, central_composite,
                           design_table, full_factorial, multilevel_factorial,
                           plackett_burman, screening_effects, to_actual, to_coded)


def test_coding_round_trip_and_broadcast_per_column():
    coded = np.array([[-1, 0, 1], [1, 1, -1], [0.5, -0.5, 0]])
    low, high = [0.2, 0.3, 0.14], [0.6, 0.7, 0.4]
    actual = to_actual(coded, low, high)
    assert np.allclose(actual[0], [0.2, 0.5, 0.4])
    assert np.allclose(actual[:, 1], [0.5, 0.7, 0.4])
    assert np.allclose(to_coded(actual, low, high), coded)
    with pytest.raises(ValueError):
        to_actual(coded, [1, 0, 0], [0, 1, 1])


@pytest.mark.parametrize("k, centre, runs", [(3, 5, 17), (4, 3, 27), (5, 6, 46)])
def test_box_behnken_runs_levels_and_orthogonal_main_effects(k, centre, runs):
    d = box_behnken(k, centre)
    assert d.shape == (runs, k)
    assert set(np.unique(d)) == {-1.0, 0.0, 1.0}
    assert np.sum(np.all(d == 0, axis=1)) == centre
    xtx = d.T @ d
    assert np.allclose(xtx, np.diag(np.diag(xtx)))
    assert np.allclose(d.sum(axis=0), 0)


def test_box_behnken_needs_three_factors():
    with pytest.raises(ValueError):
        box_behnken(2, 3)


@pytest.mark.parametrize("k, runs", [(1, 12), (7, 12), (11, 12), (12, 16), (15, 16), (16, 20)])
def test_plackett_burman_orthogonal_balanced_with_dummies(k, runs):
    d = plackett_burman(k)
    assert d.shape == (runs, runs - 1)
    assert set(np.unique(d)) == {-1.0, 1.0}
    assert np.allclose(d.T @ d, runs * np.eye(runs - 1))
    assert np.all(d.sum(axis=0) == 0)  # balance: half the runs high in every column


def test_screening_effects_match_the_classical_dummy_column_estimate():
    d = plackett_burman(7)
    rng = np.random.default_rng(3)
    y = 10 + 2.0 * d[:, 0] - 0.8 * d[:, 3] + rng.normal(0, 0.3, 12)
    names = list("abcdefg")
    table = screening_effects(d, y, names)
    effects = np.array([y[col > 0].mean() - y[col < 0].mean() for col in d.T])
    error = np.sqrt(np.mean(effects[7:] ** 2))  # the four dummy columns
    by_name = table.set_index("factor")
    assert np.allclose(by_name.loc[names, "effect"], effects[:7])
    assert np.allclose(by_name.loc[names, "t"], effects[:7] / error)
    assert table.attrs["df_error"] == 4
    assert list(table["factor"][:2]) == ["a", "d"]  # Pareto order
    assert list(table["t"].abs()) == sorted(table["t"].abs(), reverse=True)
    assert by_name.loc["a", "p"] < 0.001


def test_face_centred_ccd_runs_and_levels():
    d = central_composite(3, 6, "face_centred")
    assert d.shape == (8 + 6 + 6, 3)
    assert set(np.unique(d)) == {-1.0, 0.0, 1.0}
    assert np.sum(np.all(d == 0, axis=1)) == 6
    xtx = d.T @ d
    assert np.allclose(xtx, np.diag(np.diag(xtx)))


@pytest.mark.parametrize("k", [2, 3, 4])
def test_rotatable_ccd_alpha_and_constant_variance_on_spheres(k):
    d = central_composite(k, 5, "rotatable")
    alpha = (2 ** k) ** 0.25
    assert d.shape == (2 ** k + 2 * k + 5, k)
    assert np.isclose(np.abs(d).max(), alpha)
    # Rotatable: the quadratic model's prediction variance depends only on the radius.
    def quad(x):
        x = np.atleast_2d(x)
        cols = [np.ones(len(x))] + [x[:, i] for i in range(k)]
        cols += [x[:, i] * x[:, j] for i in range(k) for j in range(i + 1, k)]
        cols += [x[:, i] ** 2 for i in range(k)]
        return np.column_stack(cols)
    inv = np.linalg.inv(quad(d).T @ quad(d))
    directions = np.random.default_rng(0).normal(size=(20, k))
    points = 0.8 * directions / np.linalg.norm(directions, axis=1, keepdims=True)
    variance = np.einsum("ij,jk,ik->i", quad(points), inv, quad(points))
    assert np.allclose(variance, variance[0])


def test_full_factorial_orthogonal():
    d = full_factorial(3)
    assert d.shape == (8, 3)
    assert np.allclose(d.T @ d, 8 * np.eye(3))
    assert len({tuple(r) for r in d}) == 8


def test_multilevel_factorial_levels_and_orthogonality():
    d = multilevel_factorial([3, 2, 4])
    assert d.shape == (24, 3)
    assert np.allclose(np.unique(d[:, 0]), [-1, 0, 1])
    assert np.allclose(np.unique(d[:, 2]), [-1, -1 / 3, 1 / 3, 1])
    xtx = d.T @ d
    assert np.allclose(xtx, np.diag(np.diag(xtx)))
    assert len({tuple(r) for r in d}) == 24


def test_ascent_path_steps_proportional_to_coefficients():
    path = ascent_path({"friction": 2.0, "restitution": -0.5, "rolling": 1.0}, 0.4, 5)
    assert path.shape == (6, 3)
    assert np.allclose(path[0], 0)
    assert np.allclose(path[1], [0.4, -0.1, 0.2])  # largest |b| moves the base step
    assert np.allclose(np.diff(path, axis=0), path[1])
    down = ascent_path({"a": 1.0, "b": 3.0}, 0.5, 2, direction=-1, centre=[0.2, 0.0])
    assert np.allclose(down, [[0.2, 0.0], [0.2 - 0.5 / 3, -0.5], [0.2 - 1 / 3, -1.0]])


def test_best_step_nearest_target_skipping_failed_runs():
    path = ascent_path({"a": 1.0}, 0.5, 4)
    assert best_step(path, [30.0, 34.0, np.nan, 41.0, 45.0], target=40.0) == 3
    with pytest.raises(ValueError):
        best_step(path, [1.0, 2.0], target=1.0)


def test_design_table_columns_and_seeded_run_order():
    coded = box_behnken(3, 5)
    names = ["restitution", "static_friction", "rolling_friction"]
    lows, highs = [0.4, 0.7, 0.2], [0.6, 0.8, 0.32]
    table = design_table(coded, names, lows, highs, seed=7)
    assert list(table.columns) == ["std_order", "run_order", "restitution", "restitution_coded",
                                   "static_friction", "static_friction_coded",
                                   "rolling_friction", "rolling_friction_coded"]
    assert list(table["std_order"]) == list(range(1, 18))
    assert sorted(table["run_order"]) == list(range(1, 18))
    assert list(table["run_order"]) != list(range(1, 18))
    assert table.equals(design_table(coded, names, lows, highs, seed=7))
    assert np.allclose(table["static_friction"], to_actual(coded[:, 1], 0.7, 0.8))
    assert np.allclose(table["rolling_friction_coded"], coded[:, 2])
