"""Wall tests on the real binary: a campaign with the three single-particle tests, one
with the film peel, a helper that runs parameter points and one that calibrates a shipped
wall campaign (two LIGGGHTS processes at a time)."""

from pathlib import Path

from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress

from campaign_text import write_campaign

WALL_CAMPAIGN = """\
name: wall-tests
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-soil: {restitution: 0.5, static_friction: 0.75, rolling_friction: 0.5}
parameters:
  soil-steel.restitution: {low: 0.2, high: 0.9}
  soil-steel.static_friction: {low: 0.2, high: 0.9}
  soil-steel.rolling_friction: {low: 0.05, high: 0.5}
tests:
  collision: {template: collision, material: soil, wall: steel}
  roll: {template: incline_roll, material: soil, wall: steel}
  slip: {template: incline_slip, material: soil, wall: steel}
measurements:
  - {test: collision, response: landing_distance, value: 0.0098}
  - {test: roll, response: roll_distance, value: 0.158}
  - {test: slip, response: slip_angle, value: 26.5}
stages:
  - {kind: box_behnken, centre_points: 1}
engine: {jobs: 2, timeout_s: 300}
"""

PEEL_CAMPAIGN = """\
name: peel-tests
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6}
interactions:
  soil-soil: {restitution: 0.5, static_friction: 0.75, rolling_friction: 0.44}
  soil-film: {restitution: 0.5, static_friction: 0.55, rolling_friction: 0.46}
parameters:
  soil-film.static_friction: {low: 0.2, high: 0.9}
  soil-film.restitution: {low: 0.3, high: 0.7}
  soil-soil.static_friction: {low: 0.5, high: 0.9}
tests:
  peel: {template: peel, material: soil, wall: film}
measurements:
  - {test: peel, response: peel_force, value: 0.37}
stages:
  - {kind: box_behnken, centre_points: 1}
engine: {jobs: 2, timeout_s: 300}
"""


def run_points(tmp_path, test, points, campaign_text=WALL_CAMPAIGN):
    """Responses of one real run per (values, settings) point, in order; every run must finish."""
    campaign = load_campaign(write_campaign(tmp_path, campaign_text))
    launcher = Launcher()
    specs = [build_run(campaign, test, values, i, launcher.version, settings_override=settings or None)
             for i, (values, settings) in enumerate(points)]
    records = {s.key: r for s, r in LocalExecutor(2).map(specs, tmp_path / "out", launcher, 300)}
    out = []
    for spec in specs:
        rec = records[spec.key]
        assert rec["state"] == "done", rec
        out.append(rec["responses"] | {"wall_s": rec.get("wall_s")})
    return out


def calibrate(name: str, tmp_path_factory) -> dict:
    """calibration.json of the shipped campaign `campaigns/<name>.yaml`, run afresh."""
    campaign = load_campaign(Path(__file__).parents[1] / "campaigns" / f"{name}.yaml")
    out = tmp_path_factory.mktemp(name)
    return run_campaign(campaign, out, executor=LocalExecutor(2), progress=Progress(live=False)).calibration
