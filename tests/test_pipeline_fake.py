"""The whole campaign data flow on a FAKE LIGGGHTS (tests/fake_liggghts.py) whose heap
angle is a known function of friction: the calibration must find parameters that give the
target, a second invocation must rerun nothing, and crashing runs must not stop it."""

import functools
import json
import re

import numpy as np
import pandas as pd
import pytest

from campaign_text import CAMPAIGN, write_campaign
from click.testing import CliRunner

from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.report.pdf import write_report
from dem_calib.report.tables import write_tables
from dem_calib.materials import prime_seed
from dem_calib.execution.runner import RETRY_SEED_STRIDE
from dem_calib.stages.ascent import AscentResult
from dem_calib.stages.loop import LoopResult
from dem_calib.stages.screening import ScreeningResult
from fake_liggghts import FakeLauncher, fake_angle, fake_angles, fake_cohesion_deg, fake_crash, fake_liggghts_run


def _run(campaign, out, fake):
    return run_campaign(campaign, out, executor=LocalExecutor(2), progress=Progress(live=False),
                        launcher=FakeLauncher(fake))


def test_calibration_hits_target_and_resume_reruns_nothing(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path))
    calls = []
    result = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=calls))
    assert len(calls) == 13 + 2  # Box-Behnken with 1 centre point, then 2 verification runs
    cal = result.calibration
    mu = cal["parameters"]["soil-soil.static_friction"]["value"]
    mur = cal["parameters"]["soil-soil.rolling_friction"]["value"]
    # the fake's angle is linear in mu and mu_r, so the quadratic surface is exact
    assert fake_angle(mu, mur) == pytest.approx(38.0, abs=0.3)
    check = cal["verification"][0]
    assert check["n"] == 2 and abs(check["error"]) < 1.0 and check["met"]
    # restitution does not act on the fake's angle: the solution set leaves it unidentified
    assert "soil-soil.restitution" in cal["solution_set"]["unidentified"]
    paths = write_tables(result) + [write_report(result)]
    assert all(p.stat().st_size > 0 for p in paths)
    runs = pd.read_csv(tmp_path / "out" / "runs.csv")
    assert len(runs) == 15 and set(runs.status) == {"done"}
    assert runs.seed.nunique() == 15  # every replicate has its own insertion seed
    anova = pd.read_csv(tmp_path / "out" / "anova_1-box_behnken_angle_of_repose.csv")
    assert list(anova.columns) == ["term", "sum_sq", "df", "mean_sq", "F", "p"]
    json.loads((tmp_path / "out" / "calibration.json").read_text())

    again = []
    result2 = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=again))
    assert again == [] and result2.runs.reused.all()
    assert result2.calibration["parameters"] == cal["parameters"]


def test_two_parameters_are_calibrated_on_a_central_composite(tmp_path):
    """A Box-Behnken needs three factors; a face-centred central composite takes two: 4
    corners, 4 face centres and the centre point, every run inside the ranges."""
    two = CAMPAIGN.replace("  soil-soil.restitution: {low: 0.4, high: 0.6}\n", "").replace(
        "{kind: box_behnken, centre_points: 1}", "{kind: central_composite, centre_points: 1}")
    campaign = load_campaign(write_campaign(tmp_path, two))
    calls = []
    result = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=calls))
    assert len(calls) == 9 + 2
    design = result.runs[result.runs.stage == "1-central_composite"]
    assert sorted(set(design["soil-soil.static_friction"].round(6))) == [0.5, 0.75, 1.0]
    check = result.calibration["verification"][0]
    assert check["n"] == 2 and abs(check["error"]) < 1.0 and check["met"]
    # the same two parameters are refused by a Box-Behnken, at its line
    path = write_campaign(tmp_path, two.replace("central_composite", "box_behnken"), name="bb.yaml")
    out = CliRunner().invoke(main, ["validate", str(path)])
    assert out.exit_code == 2 and "needs at least 3 active factors" in out.output and "Traceback" not in out.output


def test_verification_simulates_a_checked_measurement_no_target_shares(tmp_path):
    """A `target: false` measurement on another plate is only checked: the design never
    runs its case, the verification runs it once, at the chosen point, with its seeds,
    and calibration.json compares it with the measurement (the fake's angle does not
    depend on the plate: it reads the target's 38 degrees)."""
    text = CAMPAIGN.replace(
        "  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}\n",
        "  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}\n"
        "  - {test: funnel, response: angle_of_repose, value: 40.0, std: 1.0, n: 5, plate_radius: 0.025, target: false}\n")
    result = _run(load_campaign(write_campaign(tmp_path, text)), tmp_path / "out", fake_liggghts_run)
    runs = result.runs.drop_duplicates("key")
    checked = runs[runs.case == "funnel[plate_radius=0.025]"]
    assert set(checked.stage) == {"2-verify"} and len(checked) == 2 and checked.seed.nunique() == 2
    check = next(c for c in result.calibration["verification"] if c["conditions"])
    assert check["n"] == 2 and not check["target"] and check["simulated_mean"] == pytest.approx(38.0, abs=1.0)
    assert check["met"] is False              # 40 measured: the calibration misses the check


def test_unfinished_run_directory_is_run_again(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path))
    calls = []
    _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=calls))
    victim = tmp_path / "out" / "runs" / calls[0]
    (victim / "status.json").unlink()  # as if killed before it finished
    again = []
    _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=again))
    assert again == [calls[0]]


def test_crashing_runs_are_recorded_and_campaign_goes_on(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path))
    result = _run(campaign, tmp_path / "out", fake_crash)
    assert len(result.runs) == 13 and result.failed == 13
    assert set(result.runs.failure) == {"lost_particles"}
    assert result.runs.reason.str.contains("Lost atoms").all()
    assert result.calibration == {}  # nothing to fit, nothing verified
    write_tables(result)
    write_report(result)


def test_verification_miss_is_corrected_along_the_gradient(tmp_path):
    text = CAMPAIGN.replace("{kind: verify, replicates: 2, tolerance: 1.0}",
                            "{kind: verify, replicates: 2, tolerance: 1.0, refine: 2}")
    campaign = load_campaign(write_campaign(tmp_path, text))
    run = functools.partial(fake_liggghts_run, verify_bias=3.0)  # the surface is 3 degrees off
    cal = _run(campaign, tmp_path / "out", run).calibration
    history = cal["refinement"]
    errors = [h["error"]["funnel.angle_of_repose"] for h in history]
    assert len(history) == 2 and errors[0] == pytest.approx(3.0, abs=0.4)
    assert abs(errors[1]) < 0.5 and cal["verification"][0]["met"]
    mu = cal["parameters"]["soil-soil.static_friction"]["value"]
    mur = cal["parameters"]["soil-soil.rolling_friction"]["value"]
    assert fake_angle(mu, mur) + 3.0 == pytest.approx(38.0, abs=1.0)  # extraction bias of a synthetic heap


CHAINED = CAMPAIGN.replace(
    "  soil-soil.rolling_friction: {low: 0.2, high: 0.9}\n",
    "  soil-soil.rolling_friction: {low: 0.2, high: 0.9}\n"
    "  soil-steel.static_friction: {low: 0.3, high: 0.7}\n"
    "  soil-steel.rolling_friction: {low: 0.1, high: 0.5}\n"
    "  soil-soil.cohesion: {low: 0, high: 60000}\n").replace(
    "value: 38.0", "value: 50.0").replace(
    "  - {kind: box_behnken, centre_points: 1}\n",
    "  - {kind: plackett_burman, alpha: 0.05}\n"
    "  - {kind: steepest_ascent, steps: 5, base_step: 0.5}\n"
    "  - {kind: box_behnken, centre_points: 1}\n").replace(
    "{kind: verify, replicates: 2, tolerance: 1.0}", "{kind: verify, replicates: 2, tolerance: 1.0, refine: 2}")


def test_screening_ascent_and_box_behnken_chain_to_a_target_outside_the_first_ranges(tmp_path):
    """The fake's angle depends on soil-soil mu and mu_r only, and 50 degrees lies beyond
    the declared ranges: screening must keep those two (topped up to the 3 a Box-Behnken
    needs), the ascent must walk up to the step nearest 50, and the Box-Behnken around it
    must calibrate to 50."""
    campaign = load_campaign(write_campaign(tmp_path, CHAINED))
    calls = []
    result = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=calls))
    effects = result.latest(ScreeningResult).effects
    kept = set(effects.factor[effects.kept])
    assert {"soil-soil.static_friction", "soil-soil.rolling_friction"} <= kept and len(kept) == 3
    assert set(effects.factor[effects.p < 0.05]) == {"soil-soil.static_friction", "soil-soil.rolling_friction"}
    # effects in degrees per low-to-high change: 15 x 0.5 for mu, 12 x 0.7 for mu_r
    effect = effects.set_index("factor")["effect"]
    assert effect["soil-soil.static_friction"] == pytest.approx(7.5, abs=0.5)
    assert effect["soil-soil.rolling_friction"] == pytest.approx(8.4, abs=0.5)

    path = result.latest(AscentResult).path
    assert path["mean"].dropna().is_monotonic_increasing  # the path climbs toward 50 (a step
    # whose tall heap reaches the funnel outlet fails, as it would in LIGGGHTS)
    best = int(path.index[path.best][0])
    assert abs(path["error"][best]) == pytest.approx(path["error"].abs().min())
    assert 0 < best < len(path) - 1                      # bracketed by the path

    cal = result.calibration
    held = {n for n, p in cal["parameters"].items() if p["screened_out"]}
    assert held == set(campaign.parameters) - kept
    for n in held:                                       # held at the centre of its range
        r = campaign.parameters[n]
        assert cal["parameters"][n]["value"] == pytest.approx((r.low + r.high) / 2)
    mu = cal["parameters"]["soil-soil.static_friction"]["value"]
    mur = cal["parameters"]["soil-soil.rolling_friction"]["value"]
    assert fake_angle(mu, mur) == pytest.approx(50.0, abs=3.0)  # extraction bias of a synthetic heap
    assert mu > 1.0 or mur > 0.9                          # outside the declared ranges
    assert cal["verification"][0]["met"]
    retried = result.runs[result.runs.retried_after.notna()]
    assert set(retried.retried_after) == {"funnel_jammed"} and set(retried.stage) == {"2-steepest_ascent"}
    assert len(calls) == 12 + len(path) + 13 + 2 * len(cal["refinement"]) + len(retried)
    paths = write_tables(result) + [write_report(result)]
    names = {p.name for p in paths}
    assert {"screening_1-plackett_burman.csv", "ascent_2-steepest_ascent.csv",
            "anova_3-box_behnken_angle_of_repose.csv"} <= names

    again = []
    result2 = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=again))
    assert again == [] and result2.calibration["parameters"] == cal["parameters"]


def test_run_failing_with_one_seed_is_retried_with_another(tmp_path):
    """Lost particles depend on the packing a seed gives: such a run is run again with a
    new seed (engine.retries), the campaign uses the retry, and resuming reruns nothing."""
    campaign = load_campaign(write_campaign(tmp_path))
    calls = []
    first_seeds = prime_seed(3 * RETRY_SEED_STRIDE)

    def unlucky(run_dir, timeout_s):
        deck = (run_dir / "in.deck").read_text()
        seed = int(re.search(r"insert/pack seed (\d+)", deck).group(1))
        if seed < first_seeds and "coefficientFriction peratomtypepair 2 1.0 " in deck:
            calls.append(("lost", run_dir.name))
            return fake_crash(run_dir, timeout_s)
        return fake_liggghts_run(run_dir, timeout_s, calls=calls)

    result = _run(campaign, tmp_path / "out", unlucky)
    runs = result.runs
    retried = runs[runs.retried_after.notna()]
    assert len(retried) == 4 and set(retried.retried_after) == {"lost_particles"}  # the 4 high-mu BB points
    assert set(runs.status) == {"done"} and result.calibration["verification"][0]["met"]
    assert (retried.seed > first_seeds).all()
    again = []
    _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=again))
    assert again == []


LOOPED = CAMPAIGN.replace(
    "  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}\n",
    "  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}\n"
    "  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20, plate_radius: 0.025}\n").replace(
    "{kind: verify, replicates: 2, tolerance: 1.0}", "{kind: verify, replicates: 2, tolerance: 1.0, refine: 2}\n"
    "  - {kind: loop, replicates: 3}")


def test_loop_adds_nothing_when_the_model_fits_every_case(tmp_path):
    """The fake's angle is exactly a function of the declared friction values, the same at
    both plate sizes: after calibration the loop must find no misfit and add nothing."""
    campaign = load_campaign(write_campaign(tmp_path, LOOPED))
    result = _run(campaign, tmp_path / "out", fake_liggghts_run)
    loop = result.latest(LoopResult).loop
    assert loop["misfit"]["df"] == 1 and loop["misfit"]["p"] > 0.05
    assert loop["chosen"] is None and loop["candidates"] == []
    assert loop["parameters_after"] == loop["parameters_before"]
    assert set(result.runs.case) == {"funnel", "funnel[plate_radius=0.025]"}
    assert {p.name for p in write_tables(result)} >= {"loop.json", "calibration.json"}
    write_report(result)


def test_diagnose_needs_a_campaign_folder(tmp_path):
    from click.testing import CliRunner
    from dem_calib.cli import main
    result = CliRunner().invoke(main, ["diagnose", str(tmp_path)])
    assert result.exit_code == 2 and "no campaign.json" in result.output and "Traceback" not in result.output


def test_diagnose_refuses_a_damaged_campaign_json(tmp_path):
    from click.testing import CliRunner
    from dem_calib.cli import main
    (tmp_path / "campaign.json").write_text('{"name": "x", "materials": {}}')
    result = CliRunner().invoke(main, ["diagnose", str(tmp_path)])
    assert result.exit_code == 2 and "campaign.json" in result.output and "Traceback" not in result.output


#: the cohesion the fake's heaps carry in the loop tests (J/m3), with mu 0.75 and mu_r 0.5
HIDDEN_COHESION = 40_000


def _hidden_cohesion(loop: str) -> str:
    """The campaign without cohesion, measured on two heap sizes whose fake angles carry
    HIDDEN_COHESION, with the `loop` stage entry after its verification."""
    angles = {n: fake_angle(0.75, 0.5) + fake_cohesion_deg(HIDDEN_COHESION, n) for n in (1500, 1000)}
    return CAMPAIGN.replace("cohesion: 50000", "cohesion: 0").replace(
        "  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}\n",
        f"  - {{test: funnel, response: angle_of_repose, value: {angles[1500]:.4f}, std: 1.0, n: 20}}\n"
        f"  - {{test: funnel, response: angle_of_repose, value: {angles[1000]:.4f}, std: 1.0, n: 20, "
        "n_particles: 1000}\n").replace(
        "{kind: verify, replicates: 2, tolerance: 1.0}", "{kind: verify, replicates: 2, tolerance: 1.0}\n  - " + loop)


def test_loop_recalibrates_with_the_missing_cohesion(tmp_path):
    """The fake's heaps carry a cohesion the campaign does not declare, larger on the
    smaller heap: friction alone cannot fit both heap sizes. The loop must choose
    cohesion, recalibrate with it among the factors (a design in the extended space, the
    earlier runs reused) and recover the hidden value, the misfit then within the noise."""
    truth_cohesion = HIDDEN_COHESION
    text = _hidden_cohesion("{kind: loop, replicates: 6, candidates: [cohesion, wall_friction]}")
    campaign = load_campaign(write_campaign(tmp_path, text))
    calls = []
    result = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=calls, cohesive=True))
    loop = result.latest(LoopResult).loop
    assert loop["misfit"]["p"] < 1e-3 and loop["chosen"] == "cohesion"
    assert loop["declared_sensitive"]["soil-soil.restitution"] is False      # the fake ignores it
    recal = loop["recalibration"]
    assert set(recal["factors"]) == {"soil-soil.static_friction", "soil-soil.rolling_friction", "soil-soil.cohesion"}
    assert recal["design_points"] == 13
    # the 13 design runs per case, and for the calibrated heap the Box-Behnken's 13 + the loop's earlier runs
    assert recal["surfaces"]["0:funnel.angle_of_repose"]["runs"] > recal["surfaces"]["1:funnel[n_particles=1000].angle_of_repose"]["runs"] >= 13
    after = loop["parameters_after"]
    assert after["soil-soil.cohesion"] == pytest.approx(truth_cohesion, rel=0.15)
    assert after["soil-soil.restitution"] == loop["parameters_before"]["soil-soil.restitution"]   # held
    assert loop["findings"] == [] and "bound" not in loop["conclusion"]       # 40,000 inside 0..60,000
    intervals = recal["intervals"]      # the seed noise the loop's replicates show widens no parameter to its range
    assert intervals["soil-soil.cohesion"]["identified"] and intervals["soil-soil.cohesion"]["cut_by_bound"] is None
    assert loop["misfit_after"]["p"] > 0.05
    assert loop["error_after"]["rms_percent"] < 0.3 * loop["error_before"]["rms_percent"]
    write_report(result)
    again = []
    _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=again, cohesive=True))
    assert again == []                                                        # every run reused


def test_loop_recalibrates_on_gaussian_processes_from_a_latin_hypercube(tmp_path):
    """The same hidden cohesion, recalibrated on the sequential stage's surrogates: a
    6-point Latin hypercube in the extended space, then points placed one batch at a time
    (at most 4 per factor, 12, against the Box-Behnken's 13); a rerun places the same
    points, so it reruns nothing."""
    truth_cohesion = HIDDEN_COHESION
    text = _hidden_cohesion("{kind: loop, replicates: 3, candidates: [cohesion], recalibration: gaussian_process}")
    campaign = load_campaign(write_campaign(tmp_path, text))
    loop = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, cohesive=True)).latest(LoopResult).loop
    assert loop["chosen"] == "cohesion" and 6 < loop["recalibration"]["design_points"] <= 12
    assert all(s["noise_std"] is not None for s in loop["recalibration"]["surfaces"].values())
    assert loop["parameters_after"]["soil-soil.cohesion"] == pytest.approx(truth_cohesion, rel=0.15)
    assert loop["misfit_after"]["p"] > 0.05
    again = []
    _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, calls=again, cohesive=True))
    assert again == []


def test_calibration_reports_the_family_and_its_intervals(tmp_path):
    """One heap angle for three parameters: the fake's angle is 20 + 15 mu + 12 mu_r, so the
    family is the plane of that angle and restitution is free. Every parameter gets a 95 %
    interval; none is identified; the family's samples reproduce the measurement."""
    campaign = load_campaign(write_campaign(tmp_path))
    result = _run(campaign, tmp_path / "out", fake_liggghts_run)
    cal = result.calibration
    for name, p in cal["parameters"].items():
        lo, hi = p["interval_95"]
        rng = campaign.parameters[name]
        assert rng.low <= lo < p["value"] < hi <= rng.high and p["identified"] is False
    assert cal["parameters"]["soil-soil.restitution"]["width_fraction"] > 0.9       # the fake ignores it
    assert set(cal["unidentified"]) == set(campaign.parameters)
    assert "soil-soil.rolling_friction" in cal["parameters"] and \
        "interval_95_liggghts" in cal["parameters"]["soil-soil.rolling_friction"]
    write_tables(result)
    fam = pd.read_csv(tmp_path / "out" / "family.csv")
    angles = fake_angles(fam[["soil-soil.static_friction", "soil-soil.rolling_friction"]].to_numpy())
    assert len(fam) > 500 and abs(np.median(angles) - 38.0) < 0.5 and np.percentile(np.abs(angles - 38), 95) < 3.0


def test_a_reading_without_a_std_is_known_to_one_percent_in_the_family(tmp_path):
    """The solver weighs a reading with no std by 1 % of its value; the family takes it as
    known to that, not as exact (which would make a deterministic test's intervals as
    narrow as its surface's fit)."""
    text = CAMPAIGN.replace("value: 38.0, std: 1.0, n: 20}", "value: 38.0}")
    cal = _run(load_campaign(write_campaign(tmp_path, text)), tmp_path / "out", fake_liggghts_run).calibration
    used = cal["family"]["measurements"]["funnel.angle_of_repose"]
    assert used["standard_error"] == pytest.approx(0.38) and used["value"] == 38.0


def test_loop_recalibrates_the_declared_parameters_when_they_explain_the_misfit(tmp_path):
    """Verification seeds (and the loop's, which come after them) read 3 degrees higher
    than the design's surface, so the calibrated point misses both plates; no candidate
    effect acts on the fake, moving the declared frictions does: the loop recalibrates
    them jointly on every measurement and the misfit falls back within the noise."""
    text = LOOPED.replace("{kind: loop, replicates: 3}", "{kind: loop, replicates: 3, candidates: [cohesion, wall_friction]}"
                          ).replace(", refine: 2}", "}")           # verification alone does not correct it
    campaign = load_campaign(write_campaign(tmp_path, text))
    loop = _run(campaign, tmp_path / "out", functools.partial(fake_liggghts_run, verify_bias=3.0)).latest(LoopResult).loop
    assert loop["misfit"]["p"] < 1e-3 and loop["chosen"] is None
    assert "recalibrated jointly" in loop["conclusion"]
    recal = loop["recalibration"]
    assert set(recal["factors"]) == {"soil-soil.static_friction", "soil-soil.rolling_friction"}
    assert set(recal["intervals"]) == set(recal["factors"])
    assert loop["misfit_after"]["p"] > 0.05
    assert loop["error_after"]["rms_percent"] < 0.3 * loop["error_before"]["rms_percent"]
    after, before = loop["parameters_after"], loop["parameters_before"]
    assert fake_angle(after["soil-soil.static_friction"], after["soil-soil.rolling_friction"]) == \
        pytest.approx(fake_angle(before["soil-soil.static_friction"], before["soil-soil.rolling_friction"]) - 3.0, abs=1.0)


def test_report_lists_the_input_warnings(tmp_path, monkeypatch):
    """An implausible (not impossible) value is printed by `run` and listed on page 1, also
    when the report is rebuilt from the output folder (input_warnings.json)."""
    from dem_calib.report import layout
    text = CAMPAIGN.replace("cohesion: 50000", "cohesion: 5.0e6").split("stages:")[0] + "stages: []\n"
    campaign = load_campaign(write_campaign(tmp_path, text))        # no runs: page 1 is what is read
    assert len(campaign.warnings) == 1 and "interactions.soil-soil.cohesion" in campaign.warnings[0]
    result = _run(campaign, tmp_path / "out", fake_liggghts_run)
    drawn = []
    real = layout.Sheet.para
    monkeypatch.setattr(layout.Sheet, "para", lambda self, text, *a, **k: (drawn.append(text), real(self, text, *a, **k)))
    write_report(result)
    assert campaign.warnings[0] in drawn
    (tmp_path / "out" / "input_warnings.json").write_text(json.dumps({"warnings": campaign.warnings}))
    campaign._warnings = []                         # as rebuilt from campaign.json by diagnose
    drawn.clear()
    write_report(result)
    assert campaign.warnings == [] and any("interactions.soil-soil.cohesion" in t for t in drawn)


def test_surfaces_of_one_response_from_several_tests_get_a_file_each():
    """Three shear boxes each give shear_strength: three ANOVA files, not one written over
    twice; a response of one test keeps its short name, a conditioned case its slug."""
    from dem_calib.stages.base import surface_names
    keys = [("1-box_behnken", f"shear_{s}", "shear_strength") for s in ("2p5kpa", "5kpa", "10kpa")]
    keys += [("1-box_behnken", "funnel", "height_angle"), ("1-box_behnken", "shear_5kpa", "bulk_density"),
             ("1-box_behnken", "funnel[n_particles=500]", "angle_of_repose")]
    names = surface_names(keys + [keys[3]])      # a sequential stage's GP and polynomial share a key
    assert len(set(names.values())) == len(keys)
    assert names[keys[0]] == "1-box_behnken_shear_2p5kpa_shear_strength"
    assert names[keys[3]] == "1-box_behnken_height_angle" and names[keys[4]] == "1-box_behnken_bulk_density"
    assert names[keys[5]] == "1-box_behnken_funnel_n_particles=500_angle_of_repose"


def test_a_factor_no_measurement_answers_to_keeps_its_declared_value(tmp_path, capsys):
    """The fake's angle ignores restitution: over its whole range its surface moves the heap
    by less than the 1-degree tolerance (the seeds' noise), so the verification runs at the
    declared 0.45 (not the solver's middle of the range), calibration.json says it is not
    informed, and its interval is the range."""
    text = CAMPAIGN.replace("soil-soil: {restitution: 0.5,", "soil-soil: {restitution: 0.45,")
    campaign = load_campaign(write_campaign(tmp_path, text))
    result = _run(campaign, tmp_path / "out", fake_liggghts_run)
    params = result.calibration["parameters"]
    e = params["soil-soil.restitution"]
    assert e["value"] == pytest.approx(0.45) and e["declared"] == pytest.approx(0.45)
    assert e["informed"] is False and e["identified"] is False and e["interval_95"] == [0.4, 0.6]
    moved = re.fullmatch(r"over its range funnel.angle_of_repose moves (\d\.\d) deg \(tolerance 1.0 deg\)",
                         e["not_informed_why"])                  # the fake's restitution: only the seeds' noise
    assert moved and float(moved.group(1)) < 1.0, e["not_informed_why"]
    assert params["soil-soil.static_friction"]["informed"] is True
    rolling = params["soil-soil.rolling_friction"]        # both conventions, labelled (particle-particle: half)
    assert rolling["value_edem"] == pytest.approx(rolling["value_liggghts"] / 2) == pytest.approx(rolling["value"] / 2)
    assert rolling["interval_95_edem"] == pytest.approx([v / 2 for v in rolling["interval_95_liggghts"]])
    runs = result.runs
    verified = runs[runs.stage.str.contains("verify")]
    assert len(verified) and np.allclose(verified["soil-soil.restitution"], 0.45)
    assert "soil-soil.restitution" in result.calibration["unidentified"]
    from dem_calib.report.material import write_card
    write_card(result)
    card = (tmp_path / "out" / "material.liggghts").read_text()
    line = next(x for x in card.splitlines() if x.startswith("# soil-soil restitution"))
    assert "0.450" in line and "declared value, not informed by the measurements" in line and "calibrated" not in line
    assert "soil-soil.restitution is not informed by the measurements (over its range" in capsys.readouterr().err
