"""The drum test on the real LIGGGHTS binary: 1,680 grains of 1 mm in a 40 mm drum 8 mm
long at 15 rpm; the dynamic angle rises with particle-particle rolling friction and with end
caps, and every grain stays in the drum (about 35 s a run)."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from dem_calib.campaign.loading import load_campaign
from dem_calib.responses.dump import read_dump

from real_runs import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

EXAMPLE = Path(__file__).resolve().parents[1] / "campaigns" / "drum-example.yaml"

POINTS = {   # (test, values): LIGGGHTS' rolling convention
    "low_rolling": ("drum", {"soil-soil.rolling_friction": 0.05}),
    "high_rolling": ("drum", {"soil-soil.rolling_friction": 0.4}),
    "walled": ("drum_walled", {"soil-soil.rolling_friction": 0.05}),
}


@pytest.fixture(scope="module")
def drums(tmp_path_factory):
    """{name: (responses, run folder)}, one run per point."""
    return run_points(load_campaign(EXAMPLE), None, POINTS, tmp_path_factory.mktemp("drum"))


def test_dynamic_angle_rises_with_rolling_friction(drums):
    low, high = drums["low_rolling"][0], drums["high_rolling"][0]
    rise = high["dynamic_angle"] - low["dynamic_angle"]
    assert rise > 5.0, (low, high)
    assert rise > 2 * max(low["dynamic_angle_spread"], high["dynamic_angle_spread"]), (low, high)
    assert 20.0 < low["dynamic_angle"] < high["dynamic_angle"] < 55.0, (low, high)


def test_end_caps_raise_the_angle(drums):
    periodic, walled = drums["low_rolling"][0], drums["walled"][0]
    assert walled["dynamic_angle"] > periodic["dynamic_angle"] + 5.0, (periodic, walled)


def test_every_grain_stays_in_the_turning_drum(drums):
    for name, (r, run_dir) in drums.items():
        assert r["particles"] == 1680 and r["frames"] == 10, (name, r)
        # the bed turns with the wall (no slip) and fills about the asked 35 %
        assert r["wall_speed_ratio"] > 0.9 and 0.3 < r["fill_fraction_actual"] < 0.42, (name, r)
        atoms = read_dump(run_dir / "frame10.dump").atoms
        assert len(atoms) == 1680, name
        assert np.hypot(atoms.x, atoms.z).max() < 0.04, name
        if name == "walled":
            assert atoms.y.min() > 0.0 and atoms.y.max() < 0.008, name
