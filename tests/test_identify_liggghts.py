"""Identification on the real binary, small and deterministic (about 10 s): the slip of a
soil raft on a plate of the soil's own grains, measured at a stated truth (soil-soil mu
0.5: 26.76 deg, the value campaigns/soil-identify-slip.yaml uses), pins the soil-soil
static friction and leaves restitution and rolling friction unidentified, as the advisor
said it would (campaigns/soil-identify.yaml)."""

import shutil

import pytest

from campaign_text import write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

#: the soil on a plate of its own grains (wall: soil); soil-steel far from soil-soil, so a
#: deck that took the wrong pair would show it (also tests/test_incline_slip_liggghts.py)
ON_ITS_OWN_GRAINS = """\
name: identify-slip
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.9, static_friction: 0.2, rolling_friction: 0.1}
  soil-soil: {restitution: 0.5, static_friction: 0.5, rolling_friction: 0.2}
parameters:
  soil-soil.restitution: {low: 0.3, high: 0.7}
  soil-soil.static_friction: {low: 0.3, high: 0.9}
  soil-soil.rolling_friction: {low: 0.05, high: 0.45}
tests:
  slip: {template: incline_slip, material: soil, wall: soil}
  drop: {template: collision, material: soil, wall: soil}
measurements:
  - {test: slip, response: slip_angle, value: 26.76, std: 0.5, n: 5}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 1, tolerance: 0.5}
engine: {jobs: 2, timeout_s: 300}
"""


def test_the_slip_on_its_own_grains_pins_the_static_friction(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path, ON_ITS_OWN_GRAINS))
    result = run_campaign(campaign, tmp_path / "out", executor=LocalExecutor(2), progress=Progress(live=False))
    cal = result.calibration
    assert cal["met"], cal["verification"]
    mu = cal["parameters"]["soil-soil.static_friction"]
    lo, hi = mu["interval_95"]
    assert lo < 0.5 < hi and hi - lo < 0.1 * (0.9 - 0.3) and mu["identified"], mu
    assert not cal["parameters"]["soil-soil.restitution"]["identified"]
    assert not cal["parameters"]["soil-soil.rolling_friction"]["identified"]
