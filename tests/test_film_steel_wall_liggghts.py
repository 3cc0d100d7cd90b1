"""campaigns/film-steel-wall.yaml on the real binary (about 85 s on one core):
film flakes against steel calibrated jointly to the study's raw readings (Section 2.4.3:
slip 24 degrees, collision S1 = 30 mm; t2 = 0.16 s only checked)."""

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
    assert set(checks) == {"slip_angle", "landing_distance", "flight_time"}
    for name in ("slip_angle", "landing_distance"):
        assert abs(checks[name]["error_percent"]) <= 3.0, checks[name]
    # the flake flies longer than the readings say (measured +12.8 %): only checked
    assert not checks["flight_time"]["target"] and 5.0 < checks["flight_time"]["error_percent"] < 20.0


def test_the_film_steel_parameters(calibration):
    p = {k: v["value"] for k, v in calibration["parameters"].items()}
    # a flake slides at tan(angle) = mu: 24 degrees -> 0.445
    assert abs(p["film-steel.static_friction"] - math.tan(math.radians(24.0))) < 0.02
    # the deck value a flat-landing flake needs for S1 = 30 mm (its own restitution is lower)
    assert 0.7 < p["film-steel.restitution"] < 0.95
    assert calibration["solution_set"]["unidentified"] == ["film-steel.rolling_friction"]
