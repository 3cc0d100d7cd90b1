"""campaigns/film-steel-wall.yaml on the real binary (about 75 s on two cores): film against
steel calibrated jointly to the study's raw readings (Section 2.4.3: slip 24 degrees and
collision S1 = 30 mm of a flat sheet, the roll S = 150 mm of a crumpled piece, a ball;
t2 = 0.16 s only checked)."""

import math
import shutil

import pytest

from wall_campaign import calibrate

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    return calibrate("film-steel-wall", tmp_path_factory)


def test_the_solved_readings_are_reproduced(calibration):
    checks = {c["response"]: c for c in calibration["verification"]}
    assert set(checks) == {"slip_angle", "landing_distance", "flight_time", "roll_distance"}
    for name in ("slip_angle", "landing_distance", "roll_distance"):
        assert checks[name]["target"] and abs(checks[name]["error_percent"]) <= 3.0, checks[name]
    # at the slip's friction the sheet keeps less of its down-slope speed than S1 and t2
    # ask (0.22 against 0.37) and flies longer (measured +12.5 %): only checked
    assert not checks["flight_time"]["target"] and 5.0 < checks["flight_time"]["error_percent"] < 20.0


def test_the_film_steel_parameters(calibration):
    p = {k: v["value"] for k, v in calibration["parameters"].items()}
    # a sheet slides at tan(angle) = mu: 24 degrees -> 0.445
    assert abs(p["film-steel.static_friction"] - math.tan(math.radians(24.0))) < 0.02
    # a sheet's normal rebound is the deck's coefficient: near the 0.57 that S1 and t give
    assert 0.5 < p["film-steel.restitution"] < 0.7
    # the ball rolls S = 150 mm at a rolling friction far below Eq. 12's 0.40, which books
    # its loss where the slope meets the floor as rolling friction
    assert 0.1 < p["film-steel.rolling_friction"] < 0.3
    assert calibration["solution_set"]["unidentified"] == []
    for name, entry in calibration["parameters"].items():
        lo, hi = entry["interval_95"]
        assert entry["identified"] and lo <= entry["value"] <= hi, (name, entry)


def test_deterministic_tests_are_not_asked_for_seed_replicates(calibration):
    """Every seed gives the same slip, drop and roll: the surfaces say so, instead of
    asking for replicates with other seeds."""
    warnings = calibration["surface_warnings"]
    assert not any("replicate design points" in w for w in warnings), warnings
    assert {w.split()[0] for w in warnings if "is deterministic" in w} == {"slip", "collision", "roll"}
