"""The loop on the real LIGGGHTS binary, on data with an undeclared effect in it.

"Measured" data come from simulating a hidden truth (3 seeds per case) plus measurement
noise at a realistic spread; the campaign declares restitution and friction only. All
scenarios share one run store, so the Box-Behnken runs (the same decks) run once. The two
with a hidden effect take about 20 minutes on 2 cores: they are `slow`, outside the
default run (`pytest -m slow tests/test_loop_liggghts.py` runs them)."""

import shutil

import numpy as np
import pytest

from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.stages.loop import LoopResult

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
  slip: {{template: incline_slip, material: soil, wall: steel}}
measurements:
{measurements}
stages:
  - {{kind: box_behnken, centre_points: 1}}
  - {{kind: verify, replicates: 2, tolerance: 1.0, refine: 2}}
  - {{kind: loop, replicates: 3, steps: 4}}
engine: {{jobs: 2, timeout_s: 300}}
"""
SMALL = {"plate_radius": 0.015, "n_particles": 1000}
# (test, conditions, response, measurement std): two plate sizes, three readings of the
# heap, and the slip angle of the soil on the heap's steel plate
CASES = [("funnel", {}, "height_angle", 1.0), ("funnel", {}, "particles_on_plate", 15.0),
         ("funnel", {}, "angle_of_repose", 2.0), ("funnel", SMALL, "height_angle", 1.0),
         ("funnel", SMALL, "particles_on_plate", 10.0), ("slip", {}, "slip_angle", 1.0)]
TRUTH_SEEDS = 3


def _measured(folder, cohesion, wall, rng):
    """Measurement rows of the hidden truth: mean of 3 simulated seeds plus the noise of a
    mean of 5 lab readings."""
    truth = load_campaign(_write(folder, "truth", cohesion, wall, "  - {test: funnel, response: height_angle, value: 40}"))
    launcher, specs, case_of = Launcher(), [], {}
    for test, cond in dict.fromkeys((t, tuple(c.items())) for t, c, *_ in CASES):
        for s in range(TRUTH_SEEDS if test == "funnel" else 1):   # the slip deck has no random numbers
            spec = build_run(truth, test, {}, 500 + s, launcher.version, settings_override=dict(cond) or None)
            specs.append(spec)
            case_of[spec.key] = test, cond
    got = {}
    for spec, rec in LocalExecutor(2).map(specs, folder / "truth", launcher, 600):
        assert rec["state"] == "done", rec
        got.setdefault(case_of[spec.key], []).append(rec["responses"])
    rows = []
    for i, (test, cond, response, std) in enumerate(CASES):
        value = np.mean([r[response] for r in got[test, tuple(cond.items())]]) + rng.normal(0, std / np.sqrt(5))
        # calibrated to the first, as a lab calibrates to its angle; the others are checks
        extra = "".join(f", {k}: {v}" for k, v in cond.items()) + (", target: false" if i else "")
        extra += f", tolerance: {std}" if response == "particles_on_plate" else ""     # a count, not degrees
        rows.append(f"  - {{test: {test}, response: {response}, value: {value:.5g}, std: {std}, n: 5{extra}}}")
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
    return run_campaign(campaign, store / "out", executor=LocalExecutor(2), progress=Progress(live=False)).latest(LoopResult).loop


@pytest.fixture(scope="module")
def cohesion_loop(store):
    """Moist soil, 50,000 J/m3: heaps steeper than friction alone reaches. (At 30,000 J/m3
    these small heaps do not tell cohesion from a different friction: the loop then says
    the declared parameters explain the misfit and adds nothing.)"""
    return _loop(store, "cohesion", 50000, 0.5, seed=1)


@pytest.mark.slow
@pytest.mark.timeout(1800)
def test_hidden_cohesion_is_found_and_cuts_the_misfit(cohesion_loop):
    """The loop must see the misfit, choose cohesion far ahead of the others and, after
    recalibrating with cohesion among the factors (static friction too: the calibration
    left it on its range's bound, where its probe shows no effect), cut the misfit and the
    error to a fraction, and say which values ended on a bound."""
    loop = cohesion_loop
    assert loop["misfit"]["p"] < 0.01                    # the declared model misses the data
    assert loop["chosen"] == "cohesion"
    first, second = loop["candidates"][:2]                # sorted by score
    assert first["name"] == "cohesion" and first["score"] > 2 * second["score"]
    assert "soil-soil.static_friction" in loop["recalibration"]["factors"]
    assert 10_000 < loop["parameters_after"]["soil-soil.cohesion"] <= 60_000
    assert loop["misfit_after"]["statistic"] < 0.01 * loop["misfit"]["statistic"]
    assert loop["error_after"]["rms_percent"] < 0.2 * loop["error_before"]["rms_percent"]
    after, factors = loop["parameters_after"], loop["recalibration"]["factors"]
    assert {f["parameter"] for f in loop["findings"]} == {
        n for n, (lo, hi) in factors.items() if min(after[n] - lo, hi - after[n]) <= 1e-6 * (hi - lo)}


@pytest.mark.slow
@pytest.mark.xfail(strict=False, reason="after cohesion is added the misfit falls from chi2 2030 on 5 df to 7.1 on "
                   "2 (p 0.029), not within the noise: static friction stays at its bound 0.8 (truth 0.5) with "
                   "rolling friction 0.54 (truth 0.3) and cohesion 39,500 (truth 50,000), a family member these "
                   "heaps barely tell from the truth; open under issue 25")
def test_hidden_cohesion_brings_the_misfit_within_the_noise(cohesion_loop):
    assert cohesion_loop["misfit_after"]["p"] > 0.05


def test_no_hidden_effect_adds_nothing(store):
    loop = _loop(store, "null", 0, 0.5, seed=2)
    assert loop["chosen"] is None
    assert loop["parameters_after"] == loop["parameters_before"]


@pytest.mark.slow
def test_hidden_wall_friction_is_found(store):
    """The soil slips on steel at 0.4, not the assumed 0.5: the slip angle carries it, and
    only a lower wall friction explains it (cohesion and the rolling model do not)."""
    loop = _loop(store, "wall", 0, 0.4, seed=3)
    assert loop["misfit"]["p"] < 0.01
    best = loop["candidates"][0]
    assert loop["chosen"] == "wall_friction" and best["direction"] == "lower"
    assert best["score"] > 10 * max(1.0, max(c["score"] for c in loop["candidates"][1:]))
    assert abs(loop["parameters_after"]["soil-steel.static_friction"] - 0.4) < 0.03
    assert loop["misfit_after"]["statistic"] < 0.2 * loop["misfit"]["statistic"]
    assert loop["error_after"]["rms_z"] < 0.5 * loop["error_before"]["rms_z"]
