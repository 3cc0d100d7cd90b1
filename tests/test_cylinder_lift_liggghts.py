"""The cylinder-lift test on the real LIGGGHTS binary: 1,500 grains in a 20 mm tube lifted
at 0.05 m/s; heaps steepen with static and rolling friction, cohesion shortens the runout."""

import shutil

import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.benchtests import bench_test
from dem_calib.campaign.loading import load_campaign
from real_runs import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

LIFT = CAMPAIGN.replace("cohesion: 50000", "cohesion: 0").replace(
    "n_particles: 1500}\n",
    "n_particles: 1500}\n  lift: {template: cylinder_lift, material: soil, wall: steel, "
    "cylinder_radius: 0.01, n_particles: 1500, lift_speed: 0.05}\n")

POINTS = {
    "low_friction": {"soil-soil.static_friction": 0.2, "soil-soil.rolling_friction": 0.4},
    "high_friction": {"soil-soil.static_friction": 0.9, "soil-soil.rolling_friction": 0.4},
    "low_rolling": {"soil-soil.static_friction": 0.7, "soil-soil.rolling_friction": 0.05},
    "high_rolling": {"soil-soil.static_friction": 0.7, "soil-soil.rolling_friction": 0.8},
    "cohesive": {"soil-soil.static_friction": 0.7, "soil-soil.rolling_friction": 0.05,
                 "soil-soil.cohesion": 35000.0},
}


@pytest.fixture(scope="module")
def heaps(tmp_path_factory):
    """Responses and run folder of one real run per point (two LIGGGHTS at once)."""
    tmp = tmp_path_factory.mktemp("lift")
    campaign = load_campaign(write_campaign(tmp, LIFT))
    return {name: (r, run_dir, campaign.tests["lift"])
            for name, (r, run_dir) in run_points(campaign, "lift", POINTS, tmp).items()}


def test_angle_rises_with_static_friction(heaps):
    low, high = heaps["low_friction"][0], heaps["high_friction"][0]
    assert high["angle_of_repose"] > low["angle_of_repose"] + 4.0, (low, high)
    assert high["height_angle"] > low["height_angle"] + 3.0, (low, high)


def test_angle_rises_with_rolling_friction(heaps):
    low, high = heaps["low_rolling"][0], heaps["high_rolling"][0]
    assert high["angle_of_repose"] > low["angle_of_repose"] + 4.0, (low, high)
    assert high["height_angle"] > low["height_angle"] + 3.0, (low, high)


def test_cohesion_shortens_the_runout(heaps):
    dry, wet = heaps["low_rolling"][0], heaps["cohesive"][0]
    assert wet["runout"] < dry["runout"] - 0.08, (dry, wet)
    assert wet["height_angle"] > dry["height_angle"], (dry, wet)


def test_settled_heap_keeps_its_grains(heaps):
    for name, (r, run_dir, settings) in heaps.items():
        # the default plate holds the whole heap; the column has slumped out of the tube
        assert r["particles_on_plate"] == 1500, name
        assert r["runout"] > 1.5 and r["heap_height"] < 0.6 * r["column_height"], (name, r)
        assert 0.2 < r["settle_time"] < 12.0, (name, r)
        # the runout is R98 over the tube radius, and the report's heap matches the parser's
        assert r["runout"] == pytest.approx(r["r98"] / 0.01)
        heap = bench_test("cylinder_lift").heap(run_dir, settings)
        assert heap.angle_deg == pytest.approx(r["angle_of_repose"]) and not heap.truncated
