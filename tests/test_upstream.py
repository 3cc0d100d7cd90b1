"""Campaigns that build on each other (dem_calib.campaign.chained): a pair held at the values an
upstream campaign calibrated, read from its calibration.json as `dem-calib run` wrote it
(on the FAKE LIGGGHTS), converted to this campaign's rolling convention; an upstream that
lacks the pair or did not converge is refused with exit 2 naming both files."""

import json
import re

import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from dem_calib.manifest import write_manifest
from dem_calib.pipeline import save_campaign
from dem_calib.report.outputs import write_outputs
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.campaign.schema import Campaign
from fake_liggghts import FakeLauncher, fake_liggghts_run

UPSTREAM = CAMPAIGN.replace("name: tiny", "name: upstream\nrolling_friction_convention: edem").replace(
    "soil-soil.rolling_friction: {low: 0.2, high: 0.9}", "soil-soil.rolling_friction: {low: 0.1, high: 0.45}")


def downstream(ref: str, convention: str = "liggghts", pair: str = "soil-soil") -> str:
    """The tiny campaign holding `pair` at the calibration `ref` names (nothing calibrated)."""
    text = CAMPAIGN.replace("name: tiny", f"name: downstream\nrolling_friction_convention: {convention}")
    text = re.sub(rf"  {pair}: \{{.*\}}", f"  {pair}: {{calibration: {ref}}}", text)
    return re.sub(r"parameters:\n(  .*\n)+", "parameters: {}\n", text).replace(
        "stages:\n  - {kind: box_behnken, centre_points: 1}\n  - {kind: verify, replicates: 2, tolerance: 1.0}\n",
        "stages: []\n")


@pytest.fixture(scope="module")
def upstream(tmp_path_factory):
    """An upstream campaign run to the end: its out folder (calibration.json, campaign.json)."""
    root = tmp_path_factory.mktemp("upstream")
    campaign = load_campaign(write_campaign(root, UPSTREAM))
    out = root / "out"
    result = run_campaign(campaign, out, executor=LocalExecutor(2), progress=Progress(live=False),
                          launcher=FakeLauncher(fake_liggghts_run))
    save_campaign(campaign, out)
    write_outputs(result)
    assert result.calibration["met"]
    return out


def test_pair_takes_the_calibrated_values_in_its_own_convention(upstream, tmp_path):
    cal = json.loads((upstream / "calibration.json").read_text())["parameters"]
    for convention, rolling in (("liggghts", cal["soil-soil.rolling_friction"]["value_liggghts"]),
                                ("edem", cal["soil-soil.rolling_friction"]["value"])):
        path = write_campaign(tmp_path, downstream(str(upstream / "calibration.json"), convention), f"{convention}.yaml")
        c = load_campaign(path)
        got = c.interactions["soil-soil"]
        assert got.static_friction == cal["soil-soil.static_friction"]["value"]
        assert got.restitution == cal["soil-soil.restitution"]["value"]
        assert got.rolling_friction == pytest.approx(rolling)
        assert got.cohesion == 50000                     # held upstream: its held value
        # the deck sees the LIGGGHTS value whatever the convention; the path is provenance only
        assert c.pair_values()["soil-soil"]["rolling_friction"] == pytest.approx(
            cal["soil-soil.rolling_friction"]["value_liggghts"])
        assert "calibration" not in c.pair_values()["soil-soil"]
        # campaign.json keeps values and source, and is read back without the upstream file
        again = Campaign.model_validate(json.loads(json.dumps(c.model_dump(mode="json"))))
        assert again.interactions["soil-soil"] == got and got.calibration == str(upstream / "calibration.json")


def test_a_relative_path_is_from_the_campaign_file(upstream, tmp_path):
    (tmp_path / "up").mkdir()
    (tmp_path / "up" / "calibration.json").write_text((upstream / "calibration.json").read_text())
    write_manifest(tmp_path / "up", [tmp_path / "up" / "calibration.json"])
    (tmp_path / "campaigns").mkdir()
    c = load_campaign(write_campaign(tmp_path / "campaigns", downstream("../up/calibration.json")))
    assert c.interactions["soil-soil"].calibration == "../up/calibration.json"
    assert c.interactions["soil-soil"].cohesion == 50000


def _validate(path):
    return CliRunner().invoke(main, ["validate", str(path)])


def test_missing_uncalibrated_and_unconverged_upstreams_exit_2_naming_both_files(upstream, tmp_path):
    cal_path = upstream / "calibration.json"
    cases = {
        "missing": (downstream(str(tmp_path / "nowhere" / "calibration.json")),
                    ["nowhere/calibration.json: not found; run the campaign that calibrates this pair, with --out"]),
        "pair not calibrated there": (downstream(str(cal_path), pair="soil-steel"),
                                      [f"{cal_path} (campaign upstream) does not calibrate soil-steel",
                                       "it calibrates soil-soil"]),
        "values and calibration": (downstream(str(cal_path)).replace(
            f"{{calibration: {cal_path}}}", f"{{calibration: {cal_path}, restitution: 0.5}}"),
            ["give the values or a calibration, not both (restitution beside it)"]),
    }
    unconverged = json.loads(cal_path.read_text()) | {"met": False}
    unconverged["verification"][0]["met"] = False
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "calibration.json").write_text(json.dumps(unconverged))
    write_manifest(tmp_path / "bad", [tmp_path / "bad" / "calibration.json"])
    cases["not converged"] = (downstream(str(tmp_path / "bad" / "calibration.json")),
                              ["(campaign upstream) did not converge (its verification missed: funnel angle_of_repose"])
    for name, (text, expected) in cases.items():
        path = write_campaign(tmp_path, text, f"{name.replace(' ', '_')}.yaml")
        result = _validate(path)
        assert result.exit_code == 2, name
        line = next(i for i, t in enumerate(text.splitlines(), 1) if "calibration:" in t)
        assert f"{path}:{line}: interactions.{'soil-steel' if 'pair' in name else 'soil-soil'}.calibration:" \
            in result.output, (name, result.output)
        assert all(e in result.output for e in expected), (name, result.output)
        assert "Traceback" not in result.output


def test_unidentified_values_and_other_materials_are_warned(upstream, tmp_path):
    """The fake's angle ignores restitution: the upstream leaves it unidentified; a
    downstream whose soil is denser was not calibrated with that soil."""
    text = downstream(str(upstream / "calibration.json")).replace("density: 1610", "density: 1700")
    c = load_campaign(write_campaign(tmp_path, text))
    joined = "\n".join(c.warnings)
    assert "soil-soil.restitution from" in joined and "is not identified" in joined
    assert "material soil differs from the one" in joined and "density 1610 there, 1700 here" in joined


def test_a_missed_check_only_measurement_is_a_warning_not_a_refusal(upstream, tmp_path):
    """Converged means every target verified: a measurement the upstream only checked
    (target: false) that missed is warned, since the pair's calibration still holds."""
    cal = json.loads((upstream / "calibration.json").read_text()) | {"met": False}
    cal["verification"].append({"test": "funnel", "response": "height_angle", "measured": 40.0, "target": False,
                                "met": False, "simulated_mean": 37.0})
    (tmp_path / "up").mkdir()
    (tmp_path / "up" / "calibration.json").write_text(json.dumps(cal))
    write_manifest(tmp_path / "up", [tmp_path / "up" / "calibration.json"])
    c = load_campaign(write_campaign(tmp_path, downstream(str(tmp_path / "up" / "calibration.json"))))
    assert any("its check funnel height_angle (not a target) missed: 37 for 40.0" in w for w in c.warnings)
