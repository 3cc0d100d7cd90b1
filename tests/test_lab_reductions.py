"""Lab reductions (Eqs. 11-16) against hand computations and the study's Section 2.4."""

import math

import pytest

from dem_calib.responses import lab

G = 9.81


@pytest.mark.parametrize("angle,printed", [(26.5, 0.50), (28.8, 0.55), (24.0, 0.45)])
def test_slip_reproduces_the_study(angle, printed):
    # Sections 2.4.1 (soil-steel), 2.4.2 (soil-film), 2.4.3 (film-steel)
    assert lab.static_friction(angle) == pytest.approx(printed, abs=0.005)


def test_slip_hand_values():
    assert lab.static_friction(45.0) == pytest.approx(1.0)
    assert lab.static_friction(0.0) == 0.0
    with pytest.raises(ValueError):
        lab.static_friction(90.0)


@pytest.mark.parametrize("H,L,theta,S,printed", [
    (0.0707, 0.100, 45.0, 0.158, 0.31),   # 2.4.1 soil-steel
    (0.100, 0.140, 45.0, 0.120, 0.46),    # 2.4.2 soil-film
    (0.100, 0.140, 45.0, 0.150, 0.40),    # 2.4.3 film-steel
])
def test_roll_reproduces_the_study(H, L, theta, S, printed):
    assert lab.rolling_friction(L, theta, S, height_m=H) == pytest.approx(printed, abs=0.005)


def test_roll_hand_value_and_inverse():
    # H = 0.1 sin 30 = 0.05; L cos 30 = 0.0866; mu_r = 0.05 / (0.0866 + 0.2) = 0.17446
    assert lab.rolling_friction(0.1, 30.0, 0.2) == pytest.approx(0.05 / (0.1 * math.cos(math.radians(30)) + 0.2))
    assert lab.roll_distance(0.17446, 0.1, 30.0) == pytest.approx(0.2, rel=1e-4)
    assert lab.roll_distance(0.0, 0.1, 30.0) == math.inf
    assert lab.roll_distance(0.9, 0.1, 30.0) == 0.0   # mu_r > tan 30: it never starts


def test_roll_refuses_inconsistent_height():
    with pytest.raises(ValueError, match="different slopes"):
        lab.rolling_friction(0.1, 45.0, 0.158, height_m=0.1)


def test_ballistic_landing_hand_values():
    # from rest, 0.1226 m takes sqrt(2 h / g) = 0.1581 s
    t, run = lab.ballistic_landing(1.0, 0.0, 0.1226)
    assert t == pytest.approx(math.sqrt(2 * 0.1226 / G)) and run == pytest.approx(t)
    # thrown up at 1 m/s and caught at the same height: 2 v / g
    t, _ = lab.ballistic_landing(0.0, 1.0, 0.0)
    assert t == pytest.approx(2.0 / G)


def test_collision_soil_steel_section_241():
    """H1 = 200 mm, S2 = 170 mm, S1 = 9.8 mm, t2 = 0.16 s, 45 degrees.

    By hand: V_B = sqrt(2 g 0.2) = 1.981 m/s; V_Bx = (0.17 cos 45 + 0.0098) / 0.16 =
    0.8125 m/s; V_By t2 = 0.17 sin 45 - g 0.16^2 / 2 = -0.00536 m, so V_By = -0.0335
    m/s (upward; the study prints 0.01 downward). |V| = 0.8132, speed ratio 0.4105 (the
    study: 0.84 / 1.96 = 0.43). Normal: (0.8125 + 0.0335) cos 45 / (1.981 cos 45) = 0.4271.
    """
    c = lab.collision(0.200, 0.0098, 0.170, 0.16, fall_time_s=0.2)
    assert c.impact_speed == pytest.approx(1.9809, abs=1e-4)
    assert c.rebound_vx == pytest.approx(0.8125, abs=1e-4)
    assert c.rebound_vz == pytest.approx(0.0335, abs=1e-4)
    assert c.speed_ratio == pytest.approx(0.4105, abs=1e-3)
    assert c.restitution == pytest.approx(0.4271, abs=1e-3)
    assert c.tangential_ratio == pytest.approx((0.8125 - 0.0335) / 1.9809, abs=1e-3)
    assert c.warnings == ()   # t1 = 0.2 s is sqrt(2 H1 / g) = 0.202 s within 5 %


@pytest.mark.parametrize("H1,S2,S1,t2,printed_ratio", [
    (0.100, 0.140, 0.013, 0.16, 0.5),   # 2.4.2 soil-film: V_B 1.37, |V| 0.71
    (0.150, 0.140, 0.030, 0.16, 0.5),   # 2.4.3 film-steel: V_B 1.67, |V| 0.83
])
def test_collision_study_speed_ratios(H1, S2, S1, t2, printed_ratio):
    """The study's coefficient is the speed ratio; with L = S2 cos 45 it comes out within
    0.03 of the printed 0.5 (the study's V_B uses g t1 with a rounded t1)."""
    c = lab.collision(H1, S1, S2, t2)
    assert c.speed_ratio == pytest.approx(printed_ratio, abs=0.03)
    assert c.restitution != pytest.approx(c.speed_ratio, abs=0.01)   # not the same quantity


def test_collision_round_trip_through_the_forward_model():
    for e in (0.2, 0.5, 0.9):
        s1, t2, clears = lab.collision_landing(e, 5.0 / 7.0, 0.2, 0.17)
        c = lab.collision(0.2, s1, 0.17, t2)
        assert c.restitution == pytest.approx(e, rel=1e-9)
        assert c.tangential_ratio == pytest.approx(5.0 / 7.0, rel=1e-9)
        # e = 0.2 leaves the plate too slowly (normal 0.28 m/s) and comes back to it
        # within 0.08 s, before passing the foot (0.13 s): the lab would see a second hit
        assert clears == (e > 0.3)
        assert (c.warnings == ()) == clears, c.warnings


def test_landing_distance_rises_with_restitution():
    runs = [lab.collision_landing(e, 0.7, 0.2, 0.17)[0] for e in (0.4, 0.6, 0.8)]
    assert runs == sorted(runs) and runs[-1] - runs[0] > 0.02


@pytest.mark.parametrize("S1,t2,fall,word", [
    (-0.05, 0.05, None, "into the plate"),    # landing on the plate, fast: no rebound fits
    (0.01, 0.30, None, "friction cannot"),    # a long flight needs an up-slope rebound
    (0.50, 0.16, None, "gains energy"),       # far too fast a rebound
    (0.01, 0.16, 0.30, "fall time"),          # t1 is not sqrt(2 H1/g)
])
def test_collision_warns_on_inconsistent_inputs(S1, t2, fall, word):
    c = lab.collision(0.2, S1, 0.17, t2, fall_time_s=fall)
    assert any(word in w for w in c.warnings), c.warnings
