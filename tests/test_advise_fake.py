"""The advisor on the fake LIGGGHTS: one heap angle leaves friction and rolling friction
on a valley; the fake's rolling friction acts more on a smaller heap, so the advisor must
rank the smaller heap first, and the joint calibration with it measured must pin both."""

import functools
import json

import pytest
from click.testing import CliRunner

from dem_calib.cli import main
from dem_calib.benchtests import bench_test
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.report.pdf import write_report
from dem_calib.report.tables import write_tables
from dem_calib.stages.advise import AdviceResult

from campaign_text import CAMPAIGN, write_campaign
from fake_liggghts import FakeLauncher, fake_angle_by_size, fake_liggghts_run

FAKE = FakeLauncher(functools.partial(fake_liggghts_run, rolling_by_size=True))
TRUTH = {"mu": 0.75, "mu_r": 0.5}
MEASURED = (f"  - {{test: funnel, response: angle_of_repose, value: {fake_angle_by_size(0.75, 0.5, 1500):.4f}, "
            "std: 1.0, n: 20}\n")
SMALL = (f"  - {{test: funnel, response: angle_of_repose, value: {fake_angle_by_size(0.75, 0.5, 500):.4f}, "
         "std: 1.0, n: 20, n_particles: 500}\n")
ADVISE = ("  - {kind: advise, seeds: 3, candidates: [{test: funnel, response: angle_of_repose, "
          "conditions: {n_particles: 500}}, {test: funnel, response: angle_of_repose, "
          "conditions: {plate_radius: 0.025}}]}\n")


def _text(measurements: str, advise: bool = False) -> str:
    head, _, rest = CAMPAIGN.partition("measurements:\n")
    head = head.replace("n_particles: 1500}", "n_particles: 1500, outlet_height: 0.08}")   # the fake's steep heaps
    stages = rest[rest.index("stages:\n"):].replace("{kind: verify, replicates: 2, tolerance: 1.0}\n",
                                                     "{kind: verify, replicates: 2, tolerance: 1.0}\n"
                                                     + (ADVISE if advise else ""))
    return head + "measurements:\n" + measurements + stages


def _run(tmp_path, text):
    campaign = load_campaign(write_campaign(tmp_path, text))
    return run_campaign(campaign, tmp_path / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                        launcher=FAKE)


def test_advisor_ranks_the_heap_that_breaks_the_valley_first(tmp_path):
    result = _run(tmp_path, _text(MEASURED, advise=True))
    advice = result.latest(AdviceResult).advice
    first, second = advice["candidates"]
    assert first["conditions"] == {"n_particles": 500} and second["conditions"] == {"plate_radius": 0.025}
    assert first["z_span"] > 3 * max(second["z_span"], 1.0)
    assert "soil-soil.rolling_friction" in first["pins"]
    assert second["pins"] == [] and "n_particles" in advice["advice"]
    assert "soil-soil.restitution" in advice["unidentified"]
    assert len(advice["family_points"]) == 3 + 2      # along the main direction, 1 out along each other
    write_tables(result)
    assert write_report(result).stat().st_size > 0
    on_disk = json.loads((tmp_path / "out" / "advise.json").read_text())
    assert on_disk["candidates"][0]["rank"] == 1 and on_disk["candidates"][0]["template"] == "funnel"


def test_measuring_the_advised_heap_pins_the_rolling_friction(tmp_path):
    """Solved jointly with the advised measurement, the 95 % intervals contain the truth;
    the rolling friction's is at least 3 times narrower and identified, the friction's
    narrower (the small heap reads 15 mu + 36 mu_r against the large heap's 15 mu + 12 mu_r,
    so friction is pinned only through the rolling friction)."""
    (tmp_path / "one").mkdir(), (tmp_path / "two").mkdir()
    before = _run(tmp_path / "one", _text(MEASURED)).calibration["parameters"]
    after = _run(tmp_path / "two", _text(MEASURED + SMALL)).calibration["parameters"]
    for name, truth in (("soil-soil.static_friction", TRUTH["mu"]), ("soil-soil.rolling_friction", TRUTH["mu_r"])):
        lo, hi = after[name]["interval_95"]
        assert lo <= truth <= hi
    width = lambda p: p["interval_95"][1] - p["interval_95"][0]
    mu_r, mu = "soil-soil.rolling_friction", "soil-soil.static_friction"
    assert width(after[mu_r]) < width(before[mu_r]) / 3 and after[mu_r]["identified"] and not before[mu_r]["identified"]
    assert width(after[mu]) < 0.8 * width(before[mu])
    assert after["soil-soil.restitution"]["identified"] is False          # nothing sees it


def test_the_joint_calibration_checks_the_advisors_promise(tmp_path):
    """Advised, then measured in the same folder: calibration.json and page 1 put the widths
    the advisor predicted beside those the joint calibration achieved, and a third run
    (its advice now about something else) keeps the check."""
    write_tables(_run(tmp_path, _text(MEASURED, advise=True)))
    advised = json.loads((tmp_path / "out" / "advise.json").read_text())["candidates"][0]
    result = _run(tmp_path, _text(MEASURED + SMALL, advise=True))
    check, = result.calibration["advice_check"]
    mu_r = "soil-soil.rolling_friction"
    lo, hi = result.calibration["parameters"][mu_r]["interval_95"]
    assert check["test"] == "funnel" and check["conditions"] == {"n_particles": 500} and check["rank"] == 1
    assert check["width_after"][mu_r] == advised["width_after"][mu_r]
    assert check["width_achieved"][mu_r] == pytest.approx(hi - lo)
    assert check["ratio"][mu_r] == pytest.approx((hi - lo) / advised["width_after"][mu_r])
    assert check["as_predicted"][mu_r] == (1 / 1.5 <= check["ratio"][mu_r] <= 1.5)
    write_tables(result)
    again = _run(tmp_path, _text(MEASURED + SMALL, advise=True)).calibration["advice_check"]
    assert again == [check]
    from dem_calib.report.closing import advice_sentences
    line, = advice_sentences([check])
    assert line.startswith("The advised funnel.angle_of_repose at n_particles=500 (rank 1)") and mu_r in line


def test_advise_command_on_a_folder_without_a_campaign(tmp_path):
    result = CliRunner().invoke(main, ["advise", str(tmp_path)])
    assert result.exit_code == 2 and "no campaign.json" in result.output


@pytest.mark.parametrize("stages", ["[{kind: box_behnken, centre_points: 1}, {kind: advise}]"])
def test_advise_needs_a_verified_calibration(tmp_path, stages):
    text = CAMPAIGN.split("stages:\n")[0] + f"stages: {stages}\nengine: {{jobs: 2}}\n"
    result = CliRunner().invoke(main, ["validate", str(write_campaign(tmp_path, text))])
    assert result.exit_code == 2 and "needs a verify stage" in result.output


def test_default_candidates_are_unmeasured_readings_declared_tests_and_the_library(tmp_path):
    from dem_calib.stages.advise import AdviseStage
    from dem_calib.stages.advise import candidate_cases
    text = _text(MEASURED).replace("tests:\n", "tests:\n  lift: {template: cylinder_lift, material: soil}\n")
    campaign = load_campaign(write_campaign(tmp_path, text))
    extra, cases = candidate_cases(campaign, AdviseStage(kind="advise"))
    by_test = {case[0]: responses for case, responses in cases if not case[1]}
    assert "angle_of_repose" not in by_test["funnel"] and "height_angle" in by_test["funnel"]
    # the measured funnel at another plate: every reading, the measured one too
    other = [(case, responses) for case, responses in cases if case[1]]
    assert other == [(("funnel", (("plate_radius", 0.03),)), list(bench_test("funnel").readings))]
    # only what a lab reads with a number: no grain count, settle time or yes/no flag
    assert "particles_on_plate" not in by_test["funnel"] and "settle_time" not in by_test["lift"]
    assert "runout" in by_test["lift"]
    assert sorted(extra) == ["advise_collision_soil_soil", "advise_discharge", "advise_drum",
                             "advise_incline_slip_soil_soil"]
    assert "mass_flow_rate" in by_test["advise_discharge"] and "dynamic_angle" in by_test["advise_drum"]
    assert extra["advise_drum"].material == "soil" and extra["advise_drum"].wall == "steel"
    # soil-soil is calibrated: the slip and the drop on a plate of soil read it directly
    slip = extra["advise_incline_slip_soil_soil"]
    assert (slip.material, slip.wall) == ("soil", "soil") and "static_friction" in by_test["advise_incline_slip_soil_soil"]
    assert "restitution" in by_test["advise_collision_soil_soil"]
    assert "clears_plate" not in by_test["advise_collision_soil_soil"]


def test_a_calibrated_cohesion_brings_the_shear_box_among_the_candidates(tmp_path):
    """The library's tests come from the bench tests' declarations: the shear box reads the
    particle-particle contact, and is proposed when its cohesion is calibrated."""
    from dem_calib.stages.advise import AdviseStage
    from dem_calib.stages.advise import candidate_cases
    dry = load_campaign(write_campaign(tmp_path, _text(MEASURED)))
    assert "advise_direct_shear" not in candidate_cases(dry, AdviseStage(kind="advise"))[0]
    text = _text(MEASURED).replace("parameters:\n", "parameters:\n  soil-soil.cohesion: {low: 0, high: 60000}\n")
    moist = load_campaign(write_campaign(tmp_path, text, "moist.yaml"))
    extra, cases = candidate_cases(moist, AdviseStage(kind="advise"))
    box = extra["advise_direct_shear"]
    assert (box.template, box.material, box.wall) == ("direct_shear", "soil", "steel")
    assert dict(cases)[("advise_direct_shear", ())] == list(bench_test("direct_shear").readings)


def test_a_saved_campaign_comes_back_in_its_own_order(tmp_path):
    """diagnose and advise rebuild the campaign from campaign.json: its parameters must keep
    their order (the design's factor order), or the design's runs no longer match."""
    from dem_calib.cli import _finished_campaign
    from dem_calib.pipeline import save_campaign
    campaign = load_campaign(write_campaign(tmp_path, _text(MEASURED)))
    assert list(campaign.parameters) != sorted(campaign.parameters)
    save_campaign(campaign, tmp_path)
    back = _finished_campaign(str(tmp_path), "advise")
    assert list(back.parameters) == list(campaign.parameters) and back.tests == campaign.tests
    assert [s.kind for s in back.stages] == [*(s.kind for s in campaign.stages), "advise"]


def test_the_report_shows_verified_heaps_not_the_advisors_library_runs():
    """An advise stage after verify adds runs of library tests the campaign does not declare
    (advise_drum, ...): the heap pages take the verification's runs, of declared tests."""
    import pandas as pd
    from dem_calib.report.pdf import heap_runs
    runs = pd.DataFrame({"stage": ["1-box_behnken", "2-verify", "2-verify", "3-advise", "3-advise"],
                         "test": ["funnel", "funnel", "funnel", "advise_drum", "funnel"],
                         "status": ["done", "done", "failed", "done", "done"], "key": list("abcde")})
    assert list(heap_runs(runs, {"funnel": None}).key) == ["b"]
    no_verify = runs[runs.stage != "2-verify"]
    assert list(heap_runs(no_verify, {"funnel": None}).key) == ["a"]


@pytest.mark.parametrize("candidate,message", [
    ("{test: drum, wall: sand}", "stages.2: candidates: 0: wall 'sand' is not a declared material (soil, steel)"),
    ("{test: drumm}", "stages.2: candidates: 0: test 'drumm' is neither a test of the campaign"),
    ("{test: funnel, response: angle}", "stages.2: candidates: 0: response 'angle' of 'funnel' must be one of"),
])
def test_a_mistyped_candidate_is_refused_before_any_run(tmp_path, candidate, message):
    text = _text(MEASURED).replace("{kind: verify, replicates: 2, tolerance: 1.0}\n",
                                   "{kind: verify, replicates: 2, tolerance: 1.0}\n"
                                   f"  - {{kind: advise, candidates: [{candidate}]}}\n")
    result = CliRunner().invoke(main, ["validate", str(write_campaign(tmp_path, text))])
    assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output, result.output
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "kind: advise" in t)
    assert f"campaign.yaml:{line}:" in result.output, result.output


def test_library_tests_take_the_campaigns_contact_model(tmp_path):
    """The advisor's library tests run the contact model the calibration ran: a campaign
    whose tests say `tangential_reduce: false` and cdt gets library tests that say so too."""
    from dem_calib.stages.advise import AdviseStage, candidate_cases
    text = CAMPAIGN.replace("n_particles: 1500}", "n_particles: 1500, tangential_reduce: false, rolling_model: cdt}")
    campaign = load_campaign(write_campaign(tmp_path, text))
    extra, _ = candidate_cases(campaign, AdviseStage(kind="advise"))
    assert extra and all(s.tangential_reduce is False and s.rolling_model == "cdt" for s in extra.values())
