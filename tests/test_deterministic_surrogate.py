"""A deterministic reading (every seed the same run) whose quadratic cannot follow it: the
design stage solves it on a Gaussian process of the same runs, which passes through them,
so the chosen point meets the reading where the quadratic's bias would have missed it."""

import numpy as np
import pandas as pd

from dem_calib.campaign.loading import load_campaign
from dem_calib.doe import multilevel_factorial
from dem_calib.progress import Progress
from dem_calib.space import FactorSpace
from dem_calib.stages.common import fit_stage, interpolate_deterministic, solve

from campaign_text import CAMPAIGN, write_campaign

SLIP = lambda x: 30 + 5 * np.tanh(2 * x[:, 0]) + 0.5 * x[:, 1]  # noqa: E731  a step: no quadratic follows it


def _setting(tmp_path, value: float):
    text = (CAMPAIGN.replace("  soil-soil.restitution: {low: 0.4, high: 0.6}\n", "")
            .replace("tests:\n", "tests:\n  slip: {template: incline_slip, material: soil, wall: soil}\n")
            .replace("kind: box_behnken", "kind: central_composite")
            .replace("  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}",
                     f"  - {{test: slip, response: slip_angle, value: {value}}}"))
    campaign = load_campaign(write_campaign(tmp_path, text))
    space = FactorSpace.of(campaign)
    x = multilevel_factorial([5, 5])
    runs = pd.DataFrame({"stage": "1-box_behnken", "case": "slip", "status": "done", "resp_slip_angle": SLIP(x)}
                        | {f"{n}_coded": x[:, i] for i, n in enumerate(space.names)})
    return campaign, space, runs


def test_a_deterministic_reading_the_quadratic_misses_is_solved_on_a_gp(tmp_path):
    campaign, space, runs = _setting(tmp_path, 33.0)
    quadratic = fit_stage(runs, campaign, "1-box_behnken", space)
    key = ("1-box_behnken", "slip", "slip_angle")
    assert quadratic[key].std_dev > 0.33                  # misses its runs by more than 1 % of 33 degrees
    miss = solve(quadratic, campaign, "1-box_behnken", space, Progress(live=False))
    surfaces, polynomials = interpolate_deterministic(quadratic, runs, campaign, "1-box_behnken", space,
                                                      Progress(live=False))
    assert polynomials == {key: quadratic[key]} and not hasattr(surfaces[key], "anova")
    assert any("Gaussian process" in w for w in surfaces[key].warnings)
    hit = solve(surfaces, campaign, "1-box_behnken", space, Progress(live=False))
    # the true reading at each chosen point: the GP's within the reading's scale, the quadratic's not
    assert abs(SLIP(hit.point[None, :])[0] - 33.0) < 0.33 < abs(SLIP(miss.point[None, :])[0] - 33.0)


def test_a_quadratic_that_follows_its_runs_stays(tmp_path):
    campaign, space, runs = _setting(tmp_path, 31.0)
    runs["resp_slip_angle"] = 30 + 2 * runs["soil-soil.static_friction_coded"] + runs["soil-soil.static_friction_coded"] ** 2
    quadratic = fit_stage(runs, campaign, "1-box_behnken", space)
    surfaces, polynomials = interpolate_deterministic(quadratic, runs, campaign, "1-box_behnken", space,
                                                      Progress(live=False))
    assert surfaces == quadratic and polynomials == {}
