"""The advisor's ranking on a synthetic family: a valley mu + mu_r = const that one heap
cannot break. A candidate that reads mu - mu_r (as a drum or a discharge may) pins both;
one that reads mu + mu_r again (another heap) moves nothing along the family."""

import numpy as np
import pandas as pd

from dem_calib.analysis.advice import advise, family_points, rank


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
