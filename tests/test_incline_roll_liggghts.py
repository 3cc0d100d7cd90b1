"""The incline roll on the real LIGGGHTS binary: the deceleration on the flat recovers the
particle-wall rolling friction, the roll distance falls as it rises, and Eq. 12 applied to
the simulated distance is biased high (the ball loses energy at the slope's foot)."""

import shutil

import pytest

from wall_campaign import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

POINTS = {  # name: (values, settings)
    "epsd2 0.10": ({"soil-steel.rolling_friction": 0.10}, None),
    "epsd2 0.17": ({"soil-steel.rolling_friction": 0.17}, None),
    "epsd2 0.31": ({"soil-steel.rolling_friction": 0.31}, None),
    "cdt 0.17": ({"soil-steel.rolling_friction": 0.17}, {"rolling_model": "cdt"}),
    "slides": ({"soil-steel.rolling_friction": 0.17, "soil-steel.static_friction": 0.1}, {"floor_length": 2.0}),
}


@pytest.fixture(scope="module")
def rolls(tmp_path_factory):
    return dict(zip(POINTS, run_points(tmp_path_factory.mktemp("roll"), "roll", list(POINTS.values()))))


@pytest.mark.parametrize("name,mu_r", [("epsd2 0.10", 0.10), ("epsd2 0.17", 0.17), ("epsd2 0.31", 0.31),
                                       ("cdt 0.17", 0.17)])
def test_deceleration_recovers_the_rolling_friction(rolls, name, mu_r):
    # LIGGGHTS' particle-wall rolling torque is mu_r R |Fn| (R* = R on a wall), so the
    # rolling ball decelerates at 5/7 g mu_r with either model
    r = rolls[name]
    assert r["rolled"] == 1.0, r
    assert r["rolling_friction"] == pytest.approx(mu_r, rel=0.05), r


def test_roll_distance_falls_as_rolling_friction_rises(rolls):
    s = [rolls[n]["roll_distance"] for n in ("epsd2 0.10", "epsd2 0.17", "epsd2 0.31")]
    assert s[0] > 1.5 * s[1] > 1.5 * 1.5 * s[2], s


def test_eq12_is_biased_high_in_simulation(rolls):
    for name, mu_r in (("epsd2 0.10", 0.10), ("epsd2 0.17", 0.17), ("epsd2 0.31", 0.31)):
        assert rolls[name]["rolling_friction_eq12"] > 1.3 * mu_r, rolls[name]


def test_study_distance_needs_a_lower_rolling_friction_than_eq12(rolls):
    # the study measured S = 158 mm and reported Eq. 12's 0.31; in simulation 0.31 stops
    # the ball far short of that and about 0.17 rolls it there
    assert rolls["epsd2 0.31"]["roll_distance"] < 0.10
    assert rolls["epsd2 0.17"]["roll_distance"] == pytest.approx(0.158, rel=0.15)


def test_low_static_friction_slides_instead_of_rolling(rolls):
    # rolling down 45 degrees needs mu_s >= (2 tan 45 + 5 mu_r) / 7 = 0.41 for mu_r = 0.17
    r = rolls["slides"]
    assert r["rolled"] == 0.0 and r["slope_slip"] > 0.2, r
    assert rolls["epsd2 0.17"]["slope_slip"] < 0.01
