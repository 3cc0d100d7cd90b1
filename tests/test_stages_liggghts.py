"""Screening -> steepest ascent -> Box-Behnken -> verify on the real LIGGGHTS binary, tiny
heaps. The measured angle is set above what the declared ranges give, so the ascent has to
climb out of them: heaps must steepen along the path, with friction and cohesion."""

import shutil

import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.stages.ascent import AscentResult
from dem_calib.stages.screening import ScreeningResult

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

CHAINED = CAMPAIGN.replace("plate_radius: 0.02, n_particles: 1500", "plate_radius: 0.015, n_particles: 700").replace(
    "  soil-soil.restitution: {low: 0.4, high: 0.6}\n"
    "  soil-soil.static_friction: {low: 0.5, high: 1.0}\n"
    "  soil-soil.rolling_friction: {low: 0.2, high: 0.9}\n",
    "  soil-soil.restitution: {low: 0.4, high: 0.6}\n"
    "  soil-soil.static_friction: {low: 0.3, high: 0.5}\n"
    "  soil-soil.rolling_friction: {low: 0.05, high: 0.2}\n"
    "  soil-soil.cohesion: {low: 0, high: 20000}\n").replace(
    "response: angle_of_repose, value: 38.0", "response: height_angle, value: 45.0").replace(
    "  - {kind: box_behnken, centre_points: 1}\n",
    "  - {kind: plackett_burman, alpha: 0.1}\n"
    "  - {kind: steepest_ascent, steps: 4, base_step: 1.0}\n"
    "  - {kind: box_behnken, centre_points: 1}\n")


def test_chained_stages_climb_toward_a_steep_heap(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path, CHAINED))
    result = run_campaign(campaign, tmp_path / "out", executor=LocalExecutor(2), progress=Progress(live=False))
    effects = result.latest(ScreeningResult).effects.set_index("factor")
    # the literature's signs: heaps steepen with rolling friction and with cohesion
    assert effects.loc["soil-soil.rolling_friction", "effect"] > 0
    assert effects.loc["soil-soil.cohesion", "effect"] > 0
    path = result.latest(AscentResult).path
    best = int(path.index[path.best][0])
    assert best > 0 and path["mean"][best] > path["mean"][0] + 2.0  # the climb gained degrees
    assert path["error"].abs()[best] == pytest.approx(path["error"].abs().min())
    # the Box-Behnken region is centred on the best step (within the physical limits)
    factors = result.calibration["space"]["factors"]
    for name in result.space.names:
        lo, hi = factors[name]
        assert lo <= path[name][best] <= hi
    check = result.calibration["verification"][0]
    screening_mean = result.runs.loc[result.runs.stage == "1-plackett_burman", "resp_height_angle"].mean()
    assert check["simulated_mean"] > screening_mean + 2.0
    assert abs(check["error"]) < abs(path["error"][0])  # closer to the measurement than where it started
