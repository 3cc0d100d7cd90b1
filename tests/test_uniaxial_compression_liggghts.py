"""Unconfined compression on the real LIGGGHTS binary: a 12 mm column, 24 mm high, of the
reference soil's 1 mm-radius grains (about 360), compacted at 10 kPa, its mould removed.
Without cohesion it falls; with enough cohesion it stands and has a strength; with less it
is weaker or falls."""

import shutil
from pathlib import Path

import pytest

from campaign_text import write_campaign
from dem_calib.execution.build import build_run
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

EXAMPLE = Path(__file__).resolve().parents[1] / "campaigns" / "soil-strength.yaml"
SETTINGS = {"column_diameter": 0.012, "column_height": 0.024}
COHESION = {"dry": 0.0, "moist": 100_000.0, "wet": 150_000.0}     # J/m3


@pytest.fixture(scope="module")
def columns(tmp_path_factory):
    """The run record of one real run per cohesion (failures kept: a fallen column is one)."""
    tmp = tmp_path_factory.mktemp("ucs")
    text = EXAMPLE.read_text().replace("parameters: {}", "parameters:\n  soil-soil.cohesion: {low: 0, high: 200000}")
    campaign = load_campaign(write_campaign(tmp, text))
    launcher = Launcher()
    specs = {name: build_run(campaign, "ucs", {"soil-soil.cohesion": k}, 0, launcher.version,
                             settings_override=SETTINGS) for name, k in COHESION.items()}
    records = {s.key: r for s, r in LocalExecutor(2).map(list(specs.values()), tmp / "out", launcher, 300)}
    out = {name: records[spec.key] for name, spec in specs.items()}
    for name, r in out.items():
        print(f"\n{name}:", r["state"], r.get("kind"), r.get("reason"), r.get("responses"))
    return out


def test_a_cohesionless_column_falls_when_its_mould_goes(columns):
    assert columns["dry"]["state"] == "failed" and columns["dry"]["kind"] == "column_collapsed", columns["dry"]


def test_a_cohesive_column_stands_and_fails_under_the_platen(columns):
    """At 150,000 J/m3 the column keeps its height (slump under 10 %) and the axial stress
    peaks at a few percent of strain, at a strength above its own weight's stress at its
    base (about 200 Pa)."""
    wet = columns["wet"]
    assert wet["state"] == "done", wet
    r = wet["responses"]
    assert r["slump"] < 0.1 and 0.01 < r["strain_at_peak"] < 0.2, r
    assert r["unconfined_strength"] > r["bulk_density"] * 9.81 * r["column_height"], r


def test_less_cohesion_is_weaker_or_falls(columns):
    moist, wet = columns["moist"], columns["wet"]
    if moist["state"] == "failed":
        assert moist["kind"] == "column_collapsed", moist
    else:
        assert moist["responses"]["unconfined_strength"] < wet["responses"]["unconfined_strength"], (moist, wet)
