"""campaigns/soil-steel-wall.yaml on the real binary: the three single-particle wall tests
calibrated jointly against the study's raw lab readings (slip angle 26.5 degrees, rolling
distance S = 158 mm, collision landing distance S1 = 9.8 mm)."""

import shutil

import pytest

from wall_campaign import calibrate

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    return calibrate("soil-steel-wall", tmp_path_factory)


def test_every_raw_reading_is_reproduced(calibration):
    checks = {c["response"]: c for c in calibration["verification"]}
    assert set(checks) == {"roll_distance", "slip_angle", "landing_distance"}
    for c in checks.values():
        assert abs(c["error_percent"]) <= 3.0, c
    assert calibration["met"]


def test_the_wall_parameters_that_reproduce_them(calibration):
    p = {k: v["value"] for k, v in calibration["parameters"].items()}
    # S = 158 mm needs mu_r near 0.17 in LIGGGHTS, not Eq. 12's 0.31 (DESIGN section 5)
    assert 0.14 < p["soil-steel.rolling_friction"] < 0.21
    # a locked raft slips at tan(angle) = mu + 0.02 or so: 26.5 degrees -> about 0.48
    assert 0.44 < p["soil-steel.static_friction"] < 0.52
    assert calibration["solution_set"]["unidentified"] == []
