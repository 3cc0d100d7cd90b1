"""campaigns/film-steel-wall.yaml on the real binary (about 85 s on one core):
film flakes against steel calibrated jointly to the study's raw readings (Section 2.4.3:
slip 24 degrees, collision S1 = 30 mm; t2 = 0.16 s and the slide S = 150 mm only checked)."""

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
    for name in ("slip_angle", "landing_distance"):
        assert abs(checks[name]["error_percent"]) <= 3.0, checks[name]
    # the flake flies longer than the readings say (measured +12.8 %): only checked
    assert not checks["flight_time"]["target"] and 5.0 < checks["flight_time"]["error_percent"] < 20.0
    # with the slip's friction a Coulomb slider stops short of 150 mm: no farther than the
    # lossless slide from 140 mm up the 45-degree slope, L (sin / mu - cos) = 124 mm, and
    # a rigid flake loses most of its speed at the slope's foot
    mu = calibration["parameters"]["film-steel.static_friction"]["value"]
    lossless = 0.140 * (math.sin(math.pi / 4) / mu - math.cos(math.pi / 4))
    slide = checks["roll_distance"]
    assert not slide["target"] and slide["n"] == 1 and 0.0 < slide["simulated_mean"] < lossless, slide
    assert slide["error_percent"] < -50.0, slide


def test_the_film_steel_parameters(calibration):
    p = {k: v["value"] for k, v in calibration["parameters"].items()}
    # a flake slides at tan(angle) = mu: 24 degrees -> 0.445
    assert abs(p["film-steel.static_friction"] - math.tan(math.radians(24.0))) < 0.02
    # the deck value a flat-landing flake needs for S1 = 30 mm (its own restitution is lower)
    assert 0.7 < p["film-steel.restitution"] < 0.95
    assert calibration["solution_set"]["unidentified"] == ["film-steel.rolling_friction"]
