"""campaigns/soil-film-wall.yaml on the real binary (about 45 s on one core):
soil against film calibrated jointly to the study's raw readings (Section 2.4.2: slip
28.8 degrees, roll S = 120 mm, collision S1 = 13 mm; t2 = 0.16 s only checked)."""

import shutil

import pytest

from wall_campaign import calibrate

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    return calibrate("soil-film-wall", tmp_path_factory)


def test_the_solved_readings_are_reproduced(calibration):
    checks = {c["response"]: c for c in calibration["verification"]}
    assert set(checks) == {"roll_distance", "slip_angle", "landing_distance", "flight_time"}
    for name in ("roll_distance", "slip_angle", "landing_distance"):
        assert abs(checks[name]["error_percent"]) <= 3.0, checks[name]


def test_the_flight_time_misses_by_what_a_sphere_cannot_do(calibration):
    """S1 and t2 ask a down-slope rebound ratio of 0.38; the sphere keeps about 0.43, so
    at S1 = 13 mm it flies about 0.154 s, not 0.16 (measured -3.4 %)."""
    t2 = next(c for c in calibration["verification"] if c["response"] == "flight_time")
    assert not t2["target"]
    assert -6.0 < t2["error_percent"] < 0.0, t2


def test_the_soil_film_parameters(calibration):
    p = {k: v["value"] for k, v in calibration["parameters"].items()}
    # S = 120 mm needs mu_r near 0.25 in LIGGGHTS, not Eq. 12's 0.46
    assert 0.21 < p["soil-film.rolling_friction"] < 0.29
    assert 0.52 < p["soil-film.static_friction"] < 0.57      # tan 28.8 = 0.55
    assert 0.55 < p["soil-film.restitution"] < 0.65          # normal restitution, not the speed ratio 0.5
    assert calibration["solution_set"]["unidentified"] == []
