"""The 45-degree collision on the real LIGGGHTS binary: the restitution put into the deck
comes back out of the simulated trajectory, and the lab's landing distance follows it."""

import shutil

import pytest

from dem_calib.responses import lab
from wall_campaign import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

RESTITUTIONS = (0.2, 0.3, 0.5, 0.7, 0.9)


@pytest.fixture(scope="module")
def collisions(tmp_path_factory):
    points = [({"soil-steel.restitution": e}, None) for e in RESTITUTIONS]
    return dict(zip(RESTITUTIONS, run_points(tmp_path_factory.mktemp("collision"), "collision", points)))


@pytest.mark.parametrize("e", RESTITUTIONS)
def test_restitution_round_trip(collisions, e):
    assert collisions[e]["restitution"] == pytest.approx(e, rel=0.03), collisions[e]


def test_speed_ratio_is_not_the_restitution(collisions):
    # friction and spin take tangential speed away: the study's coefficient (speed ratio)
    # reads 0.55 where the normal restitution is 0.7
    r = collisions[0.7]
    assert r["speed_ratio"] < r["restitution"] - 0.1, r
    assert 0.0 < r["tangential_ratio"] < 5.0 / 7.0 + 0.05, r


def test_landing_distance_rises_with_restitution(collisions):
    s1 = [collisions[e]["landing_distance"] for e in RESTITUTIONS]
    assert s1 == sorted(s1) and s1[-1] - s1[0] > 0.1, s1
    # the lab's S2 = 170 mm plate: slow rebounds (e <= 0.3) come back to the plate
    assert [collisions[e]["clears_plate"] for e in RESTITUTIONS] == [0.0, 0.0, 1.0, 1.0, 1.0]


@pytest.mark.parametrize("e", (0.5, 0.7, 0.9))
def test_lab_reduction_of_the_simulated_flight(collisions, e):
    # reducing the simulated S1 and t2 as the lab would (point particle, Eqs. 13-16 done
    # right) gives back the simulated restitution and speed ratio
    r = collisions[e]
    c = lab.collision(0.200, r["landing_distance"], 0.170, r["flight_time"])
    assert c.restitution == pytest.approx(r["restitution"], abs=0.02), (c, r)
    assert c.speed_ratio == pytest.approx(r["speed_ratio"], abs=0.02), (c, r)
    assert c.warnings == ()
