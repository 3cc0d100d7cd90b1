"""A campaign at several moisture levels (`levels:`): each level calibrated in turn into
out/levels/<name>/ on one shared run store, so a later level starts from the runs of the
earlier ones; levels.csv and levels.pdf give each parameter against moisture. On the fake
LIGGGHTS (its heap angle a known function of friction, `fake_liggghts.fake_angle`)."""

import json
import os

import pandas as pd
import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.store import read_json
from fake_liggghts import FakeLauncher, fake_angle, fake_liggghts_run

LEVELS = """\
levels:
  - name: dry
    moisture: 0.05
    measurements:
      - {test: funnel, response: angle_of_repose, value: 36.0, std: 1.0, n: 20}
  - name: moist
    moisture: 0.12
    measurements:
      - {test: funnel, response: angle_of_repose, value: 40.0, std: 1.0, n: 20}
"""
STAGES = ("stages:\n  - {kind: sequential, replicates: 3, tolerance: 1.0, budget: 16}\n"
          "  - {kind: verify, replicates: 3, tolerance: 1.0}\n")


def levels_text(levels: str = LEVELS) -> str:
    head, _, rest = CAMPAIGN.partition("measurements:\n")
    head = head.replace("  soil-soil.restitution: {low: 0.4, high: 0.6}\n", "")
    return head + levels + STAGES + "engine: {jobs: 2, timeout_s: 300}\n"


def counting(calls: list):
    """The fake LIGGGHTS, appending each launched run's key to `calls`."""
    def run(run_dir, timeout_s):
        calls.append(run_dir.name)
        return fake_liggghts_run(run_dir, timeout_s)
    return run


def run_cli(monkeypatch, path, out, calls):
    monkeypatch.setattr("dem_calib.pipeline.Launcher", lambda *a, **k: FakeLauncher(counting(calls)))
    return CliRunner().invoke(main, ["run", str(path), "--out", str(out), "--json"])


@pytest.fixture(scope="module")
def levelled(tmp_path_factory):
    """`dem-calib run` of a two-level campaign on the fake: (campaign file, campaign, out,
    its --json document, the runs launched in order)."""
    folder = tmp_path_factory.mktemp("levels")
    path, out, calls = write_campaign(folder, levels_text()), folder / "out", []
    with pytest.MonkeyPatch.context() as mp:
        result = run_cli(mp, path, out, calls)
    assert result.exit_code == 0, result.output
    return path, load_campaign(path), out, json.loads(result.stdout), calls


def level_out(out, name):
    folder = out / "levels" / name
    return read_json(folder / "calibration.json"), pd.read_csv(folder / "runs.csv")


def test_each_level_is_calibrated_to_its_own_measurement(levelled):
    _, campaign, out, doc, _ = levelled
    assert [d["level"] for d in doc["levels"]] == ["dry", "moist"] and not doc["exit_reasons"]
    for level in campaign.levels:
        cal, _ = level_out(out, level.name)
        mu = cal["parameters"]["soil-soil.static_friction"]["value"]
        mur = cal["parameters"]["soil-soil.rolling_friction"]["value"]
        assert abs(fake_angle(mu, mur) - level.measurements[0].value) < 1.0
        assert cal["verified"] and cal["campaign"] == f"tiny-{level.name}"


def test_levels_share_one_store_and_the_second_starts_from_the_first(levelled):
    _, _, out, _, calls = levelled
    assert os.path.realpath(out / "levels" / "moist" / "runs") == os.path.realpath(out / "runs")
    _, dry_runs = level_out(out, "dry")
    dry = set(dry_runs.key)
    assert set(calls[:len(dry)]) == dry
    # the moist level's sequential stage started from every run the dry level had made,
    # and launched fewer of its own
    warm = read_json(out / "levels" / "moist" / "1-sequential_warm_start.json")["keys"]
    assert set(warm) == dry
    assert 0 < len(calls) - len(dry) < len(dry)


def test_levels_csv_gives_each_parameter_against_moisture_and_the_new_runs(levelled):
    _, campaign, out, _, calls = levelled
    rows = pd.read_csv(out / "levels.csv")
    assert list(rows.level.drop_duplicates()) == ["dry", "moist"]
    assert set(rows.parameter) == set(campaign.parameters)
    for level in campaign.levels:
        cal, _ = level_out(out, level.name)
        mine = rows[rows.level == level.name].set_index("parameter")
        for name, p in cal["parameters"].items():
            assert mine.loc[name, "value"] == pytest.approx(p["value"])
            assert [mine.loc[name, "interval_low"], mine.loc[name, "interval_high"]] == pytest.approx(p["interval_95"])
            assert mine.loc[name, "moisture"] == level.moisture
    per_level = rows.drop_duplicates("level").set_index("level")
    dry = len(set(level_out(out, "dry")[1].key))
    assert per_level.loc["dry", "new_runs"] == per_level.loc["dry", "runs"] == dry
    # the moist level's new runs are the ones it launched; the rest came from the dry level
    assert per_level.loc["moist", "new_runs"] == len(calls) - dry < per_level.loc["moist", "runs"]
    manifest = read_json(out / "outputs.json")
    assert {"levels.csv", "levels.pdf", "levels.png"} <= set(manifest["files"])
    assert manifest["levels"] == ["dry", "moist"]


def test_a_second_run_launches_nothing(levelled, monkeypatch):
    """Run again (as after a kill): every run of every level is reused."""
    path, _, out, _, _ = levelled
    calls = []
    again = run_cli(monkeypatch, path, out, calls)
    assert again.exit_code == 0, again.output
    assert calls == []


@pytest.mark.parametrize("what, text, words", [
    ("measurements beside levels", levels_text().replace(
        "levels:\n", "measurements:\n  - {test: funnel, response: angle_of_repose, value: 38.0}\nlevels:\n"),
     ["measurements", "move these under a level"]),
    ("a level's name twice", levels_text().replace("name: moist", "name: dry"), ["'dry'", "level 0"]),
    ("a level's unknown response", levels_text().replace("response: angle_of_repose, value: 40.0",
                                                         "response: angel_of_repose, value: 40.0"),
     ["angel_of_repose", "levels.1.measurements.0"]),
    ("moisture as a percent", levels_text().replace("moisture: 0.12", "moisture: 12"),
     ["levels.1.moisture", "did you mean 12 % (0.12)?"]),
])
def test_a_broken_level_is_refused_at_its_line(tmp_path, what, text, words):
    path = write_campaign(tmp_path, text)
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = text.splitlines()
    for w in words:
        assert w in result.output, (what, w, result.output)
    # the message names the line of the entry it is about
    named = int(result.output.split("Error")[1].split(f"{path}:")[1].split(":")[0])   # warnings come first
    assert 1 <= named <= len(lines)
    key = {"measurements beside levels": "measurements:", "a level's name twice": "name: dry",
           "a level's unknown response": "angel_of_repose", "moisture as a percent": "moisture: 12"}[what]
    assert key in lines[named - 1] or key in "\n".join(lines[named - 1:named + 2]), (what, named, result.output)

