"""The funnel test on the real LIGGGHTS binary: heaps steepen with friction."""

import shutil

import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

SMALL = {"plate_radius": 0.02, "n_particles": 1500}


def _angles(tmp_path, points, text=CAMPAIGN):
    """angle_of_repose and height_angle (degrees) of one real run per parameter point."""
    campaign = load_campaign(write_campaign(tmp_path, text))
    launcher = Launcher()
    specs = [build_run(campaign, "funnel", values, i, launcher.version, settings_override=SMALL)
             for i, values in enumerate(points)]
    records = dict((s.key, r) for s, r in LocalExecutor(2).map(specs, tmp_path / "out", launcher, 600))
    out = []
    for spec in specs:
        rec = records[spec.key]
        assert rec["state"] == "done", rec
        out.append(rec["responses"])
    return out


DRY = CAMPAIGN.replace("cohesion: 50000", "cohesion: 0")


def test_angle_rises_with_static_friction(tmp_path):
    low, high = _angles(tmp_path, [{"soil-soil.static_friction": 0.2, "soil-soil.rolling_friction": 0.4},
                                   {"soil-soil.static_friction": 0.9, "soil-soil.rolling_friction": 0.4}], DRY)
    assert high["angle_of_repose"] > low["angle_of_repose"] + 4.0, (low, high)
    assert high["height_angle"] > low["height_angle"] + 4.0, (low, high)


def test_angle_rises_with_rolling_friction(tmp_path):
    low, high = _angles(tmp_path, [{"soil-soil.static_friction": 0.7, "soil-soil.rolling_friction": 0.05},
                                   {"soil-soil.static_friction": 0.7, "soil-soil.rolling_friction": 0.8}], DRY)
    assert high["angle_of_repose"] > low["angle_of_repose"] + 4.0, (low, high)
    assert high["height_angle"] > low["height_angle"] + 4.0, (low, high)


def test_settled_heap_keeps_its_grains(tmp_path):
    (r,) = _angles(tmp_path, [{"soil-soil.static_friction": 0.7}])
    # all 1500 grains inserted; the heap sits on the plate (a few may roll off its edge)
    assert 1000 < r["particles_on_plate"] <= 1500
    assert 0.1 < r["settle_time"] < 6.0
    assert r["r98"] <= 0.0205 and r["heap_height"] > 0.005



ROUGH_FUNNEL = DRY.replace(
    "  steel: {", "  acrylic: {density: 1190, poisson: 0.35, shear_modulus: 1.2e9}\n  steel: {").replace(
    "interactions:\n", "interactions:\n  soil-acrylic: {restitution: 0.5, static_friction: 1.0, rolling_friction: 1.0}\n")


def test_the_funnel_of_its_own_material_acts(tmp_path):
    """A funnel whose wall is 40 degrees from horizontal: of a rough material (soil-acrylic
    friction 1.0, friction angle 45 degrees) the grains rest on its wall and stay in it; of
    the plate's steel (0.5, 27 degrees) they drain. The deck gives the funnel mesh its own
    atom type and the pair's values."""
    campaign = load_campaign(write_campaign(tmp_path, ROUGH_FUNNEL))
    launcher = Launcher()
    specs = [build_run(campaign, "funnel", {"soil-soil.static_friction": 0.7}, 0, launcher.version,
                       settings_override=SMALL | {"funnel_half_angle_deg": 50.0, "funnel_wall": wall})
             for wall in ("acrylic", None)]
    deck = specs[0].files["in.deck"]
    assert "create_box      3 domain" in deck and "funnel.stl type 3" in deck
    records = dict((s.key, r) for s, r in LocalExecutor(2).map(specs, tmp_path / "out", launcher, 600))
    rough, steel = (records[s.key] for s in specs)
    assert steel["state"] == "done", steel
    assert rough["state"] == "failed" and rough["kind"] == "funnel_jammed", rough
