"""The corrective walk the verification and the loop share (`analysis.correction`)."""

import numpy as np

from dem_calib.analysis.correction import Check, correct, gauss_newton_step


def test_a_step_on_a_linear_reading_lands_on_the_measurement():
    slopes = np.array([[2.0, 0.0], [0.0, -1.0]])          # d(reading/scale)/d(coded)
    x = np.array([0.1, 0.2])
    error = slopes @ (x - np.array([0.4, -0.3]))          # truth at (0.4, -0.3)
    assert np.allclose(gauss_newton_step(x, slopes, error), [0.4, -0.3])


def test_one_reading_for_two_factors_moves_least_and_a_held_factor_stays():
    slopes, x = np.array([[1.0, 1.0]]), np.zeros(2)
    assert np.allclose(gauss_newton_step(x, slopes, np.array([-0.5])), [0.25, 0.25])   # minimum norm
    assert np.allclose(gauss_newton_step(x, slopes, np.array([-0.5]), free=np.array([True, False])), [0.5, 0.0])


def test_a_step_past_the_box_is_the_best_one_inside_it_not_a_clipped_one():
    # the reading needs x0 + x1 = 3: inside the box the best is (1, 1); the unbounded
    # minimum-norm step clipped would give the same here, so tilt it: 2 x0 + x1 = 3
    slopes, x = np.array([[2.0, 1.0]]), np.array([0.9, -0.9])
    new = gauss_newton_step(x, slopes, np.array([2 * 0.9 - 0.9 - 3.0]))
    assert np.all(np.abs(new) <= 1.0)
    assert np.isclose(2 * new[0] + new[1], 3.0)           # reached: (1, 1), not a clipped miss


def test_a_step_made_worse_by_noise_is_halved_back_and_the_best_check_is_kept():
    truth, seen = np.array([0.5]), []
    noise = iter([0.0, 2.5, 0.0, 0.0])                     # the second check is hit by seed noise

    def check(x, attempt):
        seen.append(x.copy())
        e = 2.0 * (x - truth) + next(noise)
        return Check(float(np.sum(e ** 2)), e, bool(np.all(np.abs(e) < 0.01)))

    points, checks, best = correct(np.array([-0.5]), check, lambda x: np.array([[2.0]]), attempts=4)
    assert np.allclose(seen[1], truth)                     # the step lands on the truth, but reads worse
    assert np.allclose(seen[2], 0.0)                       # halfway back toward the best (the first)
    assert checks[best].misfit == min(c.misfit for c in checks)
    assert len(points) == len(checks) == 4


def test_the_walk_stops_when_the_check_is_done_or_no_step_moves_the_point():
    calls = []

    def check(x, attempt):
        calls.append(attempt)
        return Check(1.0, np.array([1.0]), attempt == 1)
    correct(np.zeros(1), check, lambda x: np.array([[1.0]]), attempts=5)
    assert calls == [0, 1]
    said = []
    correct(np.zeros(1), lambda x, a: Check(1.0, np.array([1.0]), False), lambda x: np.array([[0.0]]),
            attempts=5, log=said.append)
    assert said == []                                       # no slope: no step, no run
