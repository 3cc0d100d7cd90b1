"""Every output that gives a rolling friction names its convention and agrees with the
other convention's value (LIGGGHTS' = 2 x EDEM's for a particle-particle pair, equal for
particle-wall): calibration.json, material.json, parameters.csv, material.liggghts and
material_edem.csv of a campaign that gives its values in EDEM's convention."""

from __future__ import annotations

import csv
import json
import re

import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.report.tables import write_tables
from fake_liggghts import FakeLauncher

EDEM = CAMPAIGN.replace("name: tiny\n", "name: tiny\nrolling_friction_convention: edem\n")


def _factor(pair: str) -> float:
    a, _, b = pair.partition("-")
    return 2.0 if a == b else 1.0


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("conventions")
    campaign = load_campaign(write_campaign(folder, EDEM))
    result = run_campaign(campaign, folder / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                          launcher=FakeLauncher())
    write_tables(result)
    return result.out


def test_calibration_json_gives_both_conventions(outputs):
    cal = json.loads((outputs / "calibration.json").read_text())
    assert cal["rolling_friction_convention"] == "edem"
    p = cal["parameters"]["soil-soil.rolling_friction"]
    assert p["convention"] == "edem" and p["value"] == p["value_edem"]
    assert p["value_liggghts"] == pytest.approx(2 * p["value_edem"])
    assert p["interval_95_liggghts"] == pytest.approx([2 * v for v in p["interval_95_edem"]])
    for pair, values in cal["fixed"].items():
        assert values["rolling_friction_liggghts"] == pytest.approx(_factor(pair) * values["rolling_friction_edem"])
        assert "rolling_friction" not in values                  # never a bare, unlabelled number


def test_material_json_gives_both_conventions(outputs):
    card = json.loads((outputs / "material.json").read_text())
    assert {"liggghts", "edem"} <= set(card["rolling_friction_conventions"])
    for pair, entry in card["pairs"].items():
        rf = entry["rolling_friction"]
        source = entry.get("stand_in_for", pair)      # a stand-in copies its source pair in both conventions
        assert rf["value_liggghts"] == pytest.approx(_factor(source) * rf["value_edem"]), pair


def test_parameters_csv_names_its_convention(outputs):
    rows = {r["parameter"]: r for r in csv.DictReader((outputs / "parameters.csv").open())}
    r = rows["soil-soil.rolling_friction"]
    assert r["convention"] == "edem" and float(r["value"]) == pytest.approx(float(r["value_edem"]))
    assert float(r["value_liggghts"]) == pytest.approx(2 * float(r["value_edem"]))
    assert float(r["interval_low_liggghts"]) == pytest.approx(2 * float(r["interval_low_edem"]))
    assert float(r["interval_high_liggghts"]) == pytest.approx(2 * float(r["interval_high_edem"]))
    assert float(r["interval_low"]) == pytest.approx(float(r["interval_low_edem"]))
    other = rows["soil-soil.static_friction"]
    assert other["convention"] == "" and other["value_liggghts"] == other["value_edem"] == other["value"]


def test_card_lines_and_edem_table_agree(outputs):
    """material.liggghts says its convention, and each pair's comment gives LIGGGHTS' value
    with EDEM's beside it; its property line carries LIGGGHTS' values; material_edem.csv
    gives both columns."""
    card = json.loads((outputs / "material.json").read_text())
    text = (outputs / "material.liggghts").read_text()
    assert "rolling friction below is in LIGGGHTS' convention" in text
    for pair, entry in card["pairs"].items():
        if not entry["declared"]:
            continue
        m = re.search(rf"^# {pair} rolling_friction (\S+) \(EDEM's (\S+)\)", text, re.M)
        assert m, pair
        assert float(m.group(1)) == pytest.approx(_factor(pair) * float(m.group(2)), rel=2e-3)
        assert float(m.group(1)) == pytest.approx(entry["rolling_friction"]["value_liggghts"], rel=2e-3)
    line = next(ln for ln in text.splitlines() if "coefficientRollingFriction" in ln)
    soil_soil = float(line.split()[7])                                  # after the type count: 1-1
    assert soil_soil == pytest.approx(card["pairs"]["soil-soil"]["rolling_friction"]["value_liggghts"], rel=1e-5)
    rows = [r for r in csv.DictReader((outputs / "material_edem.csv").open()) if r["kind"] == "interaction"]
    assert rows
    for r in rows:
        pair = f"{r['material']}-{r['other']}"
        assert float(r["rolling_friction_liggghts"]) == pytest.approx(
            _factor(pair) * float(r["rolling_friction_edem"]), rel=1e-5), pair
