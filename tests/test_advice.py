"""The advisor's ranking on a synthetic family: a valley mu + mu_r = const that one heap
cannot break. A candidate that reads mu - mu_r (as a drum or a discharge may) pins both;
one that reads mu + mu_r again (another heap) moves nothing along the family."""

import numpy as np
import pandas as pd

from dem_calib.analysis.discrimination import advise, family_points, rank


def _valley(n=4000, seed=0):
    rng = np.random.default_rng(seed)
    t = rng.uniform(-1, 1, n)
    coded = np.column_stack([t, -t + rng.normal(0, 0.05, n)])
    coded = coded[np.all(np.abs(coded) <= 1, axis=1)]
    actual = pd.DataFrame({"mu": 0.5 + 0.2 * coded[:, 0], "mu_r": 0.3 + 0.1 * coded[:, 1]})
    return coded, actual


def _runs(points, reading, noise, seeds=3, seed=1):
    rng = np.random.default_rng(seed)
    return [reading(p) + rng.normal(0, noise, seeds) for p in points]


def test_points_span_the_family_along_its_valley():
    coded, _ = _valley()
    pts = family_points(coded)
    assert pts.shape == (3, 2)
    assert np.allclose(pts.sum(axis=1), 0, atol=0.2)                  # on the valley
    assert pts[0, 0] < -0.7 and abs(pts[1, 0]) < 0.2 and pts[2, 0] > 0.7


def test_a_reading_across_the_valley_pins_it_and_one_along_it_does_not():
    coded, actual = _valley()
    pts, chosen = family_points(coded), np.zeros(2)
    across = advise(coded, actual, chosen, {"test": "drum", "response": "dynamic_angle",
                                            "runs": _runs(pts, lambda p: 40 + 5 * (p[0] - p[1]), 0.3)}, pts)
    along = advise(coded, actual, chosen, {"test": "funnel", "response": "height_angle",
                                           "conditions": {"plate_radius": 0.02},
                                           "runs": _runs(pts, lambda p: 30 + 5 * (p[0] + p[1]), 0.3)}, pts)
    assert across.z_span > 20 and along.z_span < 3
    assert set(across.pins) == {"mu", "mu_r"} and along.pins == []
    assert across.width_after["mu"] < 0.2 * across.width_before["mu"]
    assert along.width_after["mu"] > 0.8 * along.width_before["mu"]
    assert [a.test for a in rank([along, across])] == ["drum", "funnel"]
    assert across.to_dict()["conditions"] == {} and along.to_dict()["conditions"] == {"plate_radius": 0.02}


def _sheet(n=6000, seed=2):
    """A family thick in two directions (mu over [-1, 1], mu_r over [-0.5, 0.5]) and thin in
    the third (e): one heap would leave such a sheet when it reads e alone."""
    rng = np.random.default_rng(seed)
    coded = np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-0.5, 0.5, n), rng.normal(0, 0.02, n)])
    actual = pd.DataFrame({"mu": 0.5 + 0.2 * coded[:, 0], "mu_r": 0.3 + 0.1 * coded[:, 1],
                           "e": 0.5 + 0.1 * coded[:, 2]})
    return coded, actual


def _exact_widths(coded, actual, reading, noise, chosen):
    """The widths the family keeps when the reading (exact) is measured at `chosen`."""
    from dem_calib.analysis.discrimination import interval_widths
    predicted = np.array([reading(p) for p in coded])
    return interval_widths(actual, np.exp(-0.5 * ((predicted - reading(chosen)) / noise) ** 2))


def test_a_reading_across_the_main_direction_is_seen():
    """The family is thick in mu and mu_r: the points go out along both, not only along the
    main direction, and a reading of mu_r alone (flat along the main direction) pins it, as
    far as the exact reweighting does (within a factor 1.5)."""
    coded, actual = _sheet()
    pts, chosen = family_points(coded), np.zeros(3)
    assert pts.shape == (4, 3)                           # 3 along mu, 1 out along mu_r, none along e
    assert abs(pts[3, 1]) > 0.3 and abs(pts[3, 0]) < 0.2
    reading = lambda p: 30 + 8 * p[1]
    a = advise(coded, actual, chosen, {"test": "drum", "response": "dynamic_angle",
                                       "runs": _runs(pts, reading, 0.3, seeds=3)}, pts)
    exact = _exact_widths(coded, actual, reading, a.seed_std, chosen)
    assert "mu_r" in a.pins and "mu" not in a.pins
    assert exact["mu_r"] / 1.5 < a.width_after["mu_r"] < 1.5 * exact["mu_r"]
    assert a.width_after["mu"] > 0.8 * a.width_before["mu"]


def test_a_reading_curved_along_the_family_is_followed():
    """A reading curved along the family's main direction (4 mu^2, or a slip angle's
    atan(mu)): the trend curves along it too, so its promise is near the exact reweighting's:
    never narrower than it by more than a factor 1.5, and at most twice as wide (its 2 noisy
    seeds a point leave the trend unsure), not the much wider one a plane's misfit gave."""
    coded, actual = _sheet()
    pts, chosen = family_points(coded), np.zeros(3)
    for reading in (lambda p: 30 + 2 * p[1] + 4 * p[0] ** 2, lambda p: np.degrees(np.arctan(0.6 + 0.3 * p[0]))):
        for seed in range(3):
            a = advise(coded, actual, chosen, {"test": "drum", "response": "dynamic_angle",
                                               "runs": _runs(pts, reading, 0.3, seeds=2, seed=seed)}, pts)
            exact = _exact_widths(coded, actual, reading, a.seed_std, chosen)
            assert all(exact[n] / 1.5 < a.width_after[n] < 2 * exact[n] for n in ("mu", "mu_r")), \
                (seed, a.width_after, exact)


def test_the_advice_says_to_widen_a_range_the_calibration_ends_on():
    from dem_calib.stages.advise import bounds_sentence
    params = {"mu": {"on_bound": "high", "screened_out": False}, "mu_r": {"cut_by_bound": "low"},
              "e": {"on_bound": None, "cut_by_bound": None}, "c": {"on_bound": "low", "screened_out": True}}
    said = bounds_sentence(params)
    assert said.split(":")[0] == "; but first widen the range of mu, mu_r"      # not e (inside), not c (screened out)
    assert bounds_sentence({"e": {}}) == ""
