"""Misfit and attribution maths against independent computations and planted effects."""

import numpy as np
import pytest
from scipy import stats

from dem_calib.analysis.attribution import PENALTY_PER_PARAMETER, combined_sigma, misfit, score

RNG = np.random.default_rng(7)


def test_combined_sigma_is_the_standard_error_of_a_difference_of_means():
    s = combined_sigma([1.0, 2.0, None], [4, 1, 5], [0.6, 0.0, 0.3], [3, 3, 3])
    assert s[0] == pytest.approx(np.sqrt(1 / 4 + 0.36 / 3))
    assert s[1] == pytest.approx(2.0)
    assert s[2] == pytest.approx(0.3 / np.sqrt(3))       # no measured std: simulation noise only
    assert np.isnan(combined_sigma([None], [1], [0.0], [3])[0])  # nothing known: unusable


def test_misfit_is_the_chi_square_test_of_scaled_residuals():
    z = np.array([0.3, -1.2, 2.5, 0.1])
    m = misfit(z, fitted=1)
    assert m["statistic"] == pytest.approx(float(z @ z)) and m["df"] == 3
    assert m["p"] == pytest.approx(stats.chi2.sf(z @ z, 3))
    noise = RNG.normal(size=400)
    assert misfit(noise, fitted=1)["p"] > 0.001            # noise alone: no misfit
    assert misfit(noise + 1.0, fitted=1)["p"] < 1e-6       # a bias of one sigma everywhere: misfit


def _planted(n=20, k=3, effect=0.7, noise=0.05):
    declared = RNG.normal(size=(n, k))
    hidden = RNG.normal(size=n)
    decoy = RNG.normal(size=n)
    move = np.array([0.3, -0.2, 0.1])[:k]
    r = declared @ move + effect * hidden + RNG.normal(scale=noise, size=n)
    return r, np.full(n, noise), declared, hidden, decoy, move


def test_planted_effect_is_found_with_its_size_and_the_declared_moves():
    r, sigma, declared, hidden, decoy, move = _planted()
    bounds = [(-2.0, 2.0)] * declared.shape[1]
    found = score(r, sigma, declared, bounds, hidden, (-2.0, 2.0))
    wrong = score(r, sigma, declared, bounds, decoy, (-2.0, 2.0))
    assert found["step"] == pytest.approx(0.7, abs=0.05)
    assert np.allclose(found["declared_steps"], move, atol=0.05)
    assert found["chi2_with"] < 3 * len(r) and found["p"] < 1e-6
    assert found["score"] == pytest.approx(found["explained"] - PENALTY_PER_PARAMETER)
    assert found["score"] > wrong["score"]
    # independent check of the declared-only fit: ordinary least squares inside the bounds
    ols, *_ = np.linalg.lstsq(declared / sigma[:, None], r / sigma, rcond=None)
    assert found["chi2_declared_only"] == pytest.approx(float(np.sum(((r - declared @ ols) / sigma) ** 2)), rel=1e-6)


def test_no_effect_scores_below_its_penalty():
    r, sigma, declared, _hidden, decoy, _ = _planted(effect=0.0)
    s = score(r, sigma, declared, [(-2.0, 2.0)] * 3, decoy, (-2.0, 2.0))
    assert s["score"] < 0 and s["p"] > 0.01


def test_bounds_hold_the_step_inside_the_plausible_range():
    r, sigma, declared, hidden, _decoy, _ = _planted(effect=3.0)
    s = score(r, sigma, declared, [(-2.0, 2.0)] * 3, hidden, (0.0, 1.0))
    assert s["step"] == pytest.approx(1.0)


def test_a_switch_is_taken_whole():
    r, sigma, declared, hidden, _decoy, _ = _planted(effect=1.0)
    s = score(r, sigma, declared, [(-2.0, 2.0)] * 3, hidden, fixed_step=True)
    assert s["step"] == 1.0 and s["chi2_with"] < 3 * len(r)
