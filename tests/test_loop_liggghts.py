"""The loop on the real LIGGGHTS binary, on data with an undeclared effect in it.

"Measured" data come from simulating a hidden truth (3 seeds per case) plus measurement
noise at a realistic spread; the campaign declares restitution and friction only. All
scenarios share one run store, so the Box-Behnken runs (the same decks) run once."""

import shutil

import numpy as np
import pytest

from dem_calib.config import load_campaign
from dem_calib.decks.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

CAMPAIGN = """\
name: loop-{name}
materials:
  soil: {{density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}}
  steel: {{density: 7850, poisson: 0.30, shear_modulus: 7.9e10}}
interactions:
  soil-steel: {{restitution: 0.43, static_friction: {wall}, rolling_friction: 0.31}}
  soil-soil: {{restitution: 0.5, static_friction: 0.5, rolling_friction: 0.3, cohesion: {cohesion}}}
parameters:
  soil-soil.restitution: {{low: 0.4, high: 0.6}}
  soil-soil.static_friction: {{low: 0.3, high: 0.8}}
  soil-soil.rolling_friction: {{low: 0.15, high: 0.6}}
tests:
  funnel: {{template: funnel, material: soil, wall: steel, plate_radius: 0.02, n_particles: 1500}}
measurements:
{measurements}
stages:
  - {{kind: box_behnken, centre_points: 1}}
  - {{kind: verify, replicates: 2, tolerance: 1.0, refine: 2}}
  - {{kind: loop, replicates: 3, steps: 2}}
engine: {{jobs: 2, timeout_s: 300}}
"""
SMALL = {"plate_radius": 0.015, "n_particles": 1000}
# (conditions, response, measurement std): two plate sizes, three readings of the heap
CASES = [({}, "height_angle", 1.0), ({}, "particles_on_plate", 15.0), ({}, "angle_of_repose", 2.0),
         (SMALL, "height_angle", 1.0), (SMALL, "particles_on_plate", 10.0)]
TRUTH_SEEDS = 3


def _measured(folder, cohesion, wall, rng):
    """Measurement rows of the hidden truth: mean of 3 simulated seeds plus the noise of a
    mean of 5 lab readings."""
    truth = load_campaign(_write(folder, "truth", cohesion, wall, "  - {test: funnel, response: height_angle, value: 40}"))
    launcher, specs, case_of = Launcher(), [], {}
    for cond in ({}, SMALL):
        for s in range(TRUTH_SEEDS):
            spec = build_run(truth, "funnel", {}, 500 + s, launcher.version, settings_override=cond or None)
            specs.append(spec)
            case_of[spec.key] = tuple(cond.items())
    got = {}
    for spec, rec in LocalExecutor(2).map(specs, folder / "truth", launcher, 600):
        assert rec["state"] == "done", rec
        got.setdefault(case_of[spec.key], []).append(rec["responses"])
    rows = []
    for cond, response, std in CASES:
        value = np.mean([r[response] for r in got[tuple(cond.items())]]) + rng.normal(0, std / np.sqrt(5))
        extra = "".join(f", {k}: {v}" for k, v in cond.items())
        rows.append(f"  - {{test: funnel, response: {response}, value: {value:.5g}, std: {std}, n: 5{extra}}}")
    return "\n".join(rows)


def _write(folder, name, cohesion, wall, measurements):
    path = folder / f"{name}.yaml"
    path.write_text(CAMPAIGN.format(name=name, cohesion=cohesion, wall=wall, measurements=measurements))
    return path


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    return tmp_path_factory.mktemp("loop")


def _loop(store, name, cohesion, wall, seed):
    folder = store / name
    folder.mkdir()
    measured = _measured(folder, cohesion, wall, np.random.default_rng(seed))
    campaign = load_campaign(_write(folder, name, 0, 0.5, measured))   # declares no cohesion, wall 0.5
    return run_campaign(campaign, store / "out", executor=LocalExecutor(2), progress=Progress(live=False)).loop


def test_hidden_cohesion_is_found_and_removes_the_misfit(store):
    loop = _loop(store, "cohesion", 30000, 0.5, seed=1)
    assert loop["misfit"]["p"] < 0.01                    # the declared model misses the data
    assert loop["chosen"] == "cohesion"
    scores = {c["name"]: c["score"] for c in loop["candidates"]}
    assert scores["cohesion"] > max(v for k, v in scores.items() if k != "cohesion")
    after = loop["parameters_after"]["soil-soil.cohesion"]
    assert 10_000 < after < 60_000                       # hidden truth 30,000 J/m3
    assert loop["misfit_after"]["p"] > 0.01               # after: within the noise (at 1 %)
    assert loop["misfit_after"]["statistic"] < 0.6 * loop["misfit"]["statistic"]
    assert loop["error_after"]["rms_z"] < loop["error_before"]["rms_z"]


def test_no_hidden_effect_adds_nothing(store):
    loop = _loop(store, "null", 0, 0.5, seed=2)
    assert loop["chosen"] is None
    assert loop["parameters_after"] == loop["parameters_before"]
