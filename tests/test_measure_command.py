"""`dem-calib measure slip|roll|collision` against hand computations; bad input exits 2."""

import json
import math

import pytest
from click.testing import CliRunner

from dem_calib.cli import main

G = 9.81


def _run(*args):
    return CliRunner().invoke(main, ["measure", *args])


def _json(*args):
    result = _run(*args, "--json")
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def test_slip_mean_std_and_count_of_repeats():
    out = _json("slip", "--angle", "26.6", "--angle", "27.0", "--angle", "26.2")
    mu = [math.tan(math.radians(a)) for a in (26.6, 27.0, 26.2)]
    s = out["summary"]["static_friction"]
    assert s["mean"] == pytest.approx(sum(mu) / 3)
    assert s["std"] == pytest.approx(math.sqrt(sum((m - s["mean"]) ** 2 for m in mu) / 2))
    assert s["n"] == 3 and out["warnings"] == []


def test_slip_text_output():
    result = _run("slip", "--angle", "26.6")
    assert result.exit_code == 0
    assert "static_friction: 0.5008" in result.output   # tan 26.6 deg = 0.50076


def test_roll_reproduces_section_241_and_broadcasts_the_geometry():
    # H = 0.0707 m, L = 0.1 m, 45 deg, S = 0.158 m: 0.0707 / (0.07071 + 0.158) = 0.3091
    out = _json("roll", "--slope-length", "0.1", "--slope-angle", "45", "--height", "0.0707",
                "--roll-distance", "0.158", "--roll-distance", "0.150")
    values = out["values"]["rolling_friction_eq12"]
    assert values == pytest.approx([0.0707 / (0.1 * math.cos(math.pi / 4) + s) for s in (0.158, 0.150)])
    assert out["summary"]["roll_distance"]["mean"] == pytest.approx(0.154)
    assert any("biased high" in n for n in out["notes"])


def test_collision_section_241_by_hand():
    # V_B = sqrt(2 g 0.2); V_Bx = (0.17 cos 45 + 0.0098) / 0.16; V_Bz = -(0.17 sin 45 - g 0.16^2/2) / 0.16
    out = _json("collision", "--drop-height", "0.2", "--landing-distance", "0.0098",
                "--plate-length", "0.17", "--flight-time", "0.16")
    vb = math.sqrt(2 * G * 0.2)
    vx = (0.17 * math.cos(math.pi / 4) + 0.0098) / 0.16
    vz = -(0.17 * math.sin(math.pi / 4) - G * 0.16 ** 2 / 2) / 0.16
    s = out["summary"]
    assert s["speed_ratio"]["mean"] == pytest.approx(math.hypot(vx, vz) / vb)
    assert s["restitution"]["mean"] == pytest.approx((vx + vz) * math.sqrt(0.5) / (vb * math.sqrt(0.5)))
    assert s["impact_speed"]["mean"] == pytest.approx(vb)


def test_collision_refuses_an_impossible_flight():
    # a 0.02 s flight over 0.17 m of plate: the rebound would be faster than the impact,
    # a restitution above 1: bad input (exit 2), the lab checks' reasons in the message
    result = _run("collision", "--drop-height", "0.2", "--landing-distance", "0.05",
                  "--plate-length", "0.17", "--flight-time", "0.02", "--fall-time", "0.5")
    assert result.exit_code == 2, result.output
    assert "which is impossible" in result.output and "restitution" in result.output
    assert "measured fall time" in result.output
    assert "gains energy" in result.output


@pytest.mark.parametrize("args,message", [
    (["slip", "--angle", "95"], "--angle 95 deg is not physical: it must be [0, 90] deg"),
    (["slip", "--angle", "nan"], "finite"),
    (["roll", "--slope-length", "0.1", "--slope-angle", "45", "--roll-distance", "0.1",
      "--height", "0.1"], "different slopes"),
    (["roll", "--slope-length", "0.1", "--slope-angle", "45", "--roll-distance", "0.1",
      "--roll-distance", "0.2", "--height", "0.07", "--height", "0.07", "--height", "0.07"], "differ in count"),
    (["collision", "--drop-height", "-0.2", "--landing-distance", "0.01", "--plate-length", "0.17",
      "--flight-time", "0.16"], "--drop-height -0.2 m is negative"),
    (["slip", "--angle", "abc"], "not a valid float"),
    (["slip"], "Missing option"),
])
def test_bad_input_exits_2_with_a_message(args, message):
    result = _run(*args)
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output


def test_a_reading_given_once_for_every_repeat_has_no_spread():
    """One --flight-time for three drops is one reading: its row has no std and n 1 (a
    std of 0 would be refused by validate as an exact reading)."""
    from dem_calib.campaign.lab_readings import repeat_stats
    assert repeat_stats([0.162, 0.162, 0.162]) == {"mean": 0.162, "std": None, "n": 1}
    assert repeat_stats([0.1, 0.2])["n"] == 2 and repeat_stats([0.5])["std"] is None
