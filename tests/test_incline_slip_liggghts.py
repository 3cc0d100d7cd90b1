"""The incline slip on the real LIGGGHTS binary: a locked raft slides at tan(angle) = mu_s;
loose spheres roll off at about the rolling friction instead."""

import math
import shutil

import pytest

from wall_campaign import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

FRICTIONS = (0.3, 0.5, 0.8)


@pytest.fixture(scope="module")
def slips(tmp_path_factory):
    points = [({"soil-steel.static_friction": mu}, None) for mu in FRICTIONS]
    points.append(({"soil-steel.static_friction": 0.5, "soil-steel.rolling_friction": 0.2}, {"sample": "free"}))
    out = run_points(tmp_path_factory.mktemp("slip"), "slip", points)
    return dict(zip(FRICTIONS + ("free",), out))


def test_slip_angle_rises_with_friction(slips):
    angles = [slips[mu]["slip_angle"] for mu in FRICTIONS]
    assert angles[0] + 5.0 < angles[1] and angles[1] + 5.0 < angles[2], angles


@pytest.mark.parametrize("mu", FRICTIONS)
def test_tangent_of_slip_angle_is_the_wall_friction(slips, mu):
    r = slips[mu]
    assert r["static_friction"] == pytest.approx(math.tan(math.radians(r["slip_angle"])))
    assert r["static_friction"] == pytest.approx(mu, rel=0.03), r


def test_free_spheres_roll_off_at_the_rolling_friction(slips):
    # the reason the sample is locked: loose spheres go at tan(angle) ~ mu_r = 0.2, not 0.5
    assert slips["free"]["static_friction"] == pytest.approx(0.2, rel=0.1), slips["free"]


def test_on_a_plate_of_its_own_grains_the_slip_reads_the_particle_particle_friction(tmp_path):
    """The advisor's slip and drop on the material itself (wall: soil): the plate takes the
    soil-soil contact, so the raft slips at the particle-particle friction and a drop
    rebounds with the particle-particle restitution, whatever the soil-steel values."""
    from campaign_text import write_campaign
    from dem_calib.campaign.loading import load_campaign
    from real_runs import run_points as run
    from test_identify_liggghts import ON_ITS_OWN_GRAINS
    campaign = load_campaign(write_campaign(tmp_path, ON_ITS_OWN_GRAINS))
    got = run(campaign, None, {"slip 0.35": ("slip", {"soil-soil.static_friction": 0.35}),
                               "slip 0.7": ("slip", {"soil-soil.static_friction": 0.7}),
                               "drop 0.4": ("drop", {"soil-soil.restitution": 0.4})}, tmp_path)
    assert got["slip 0.35"][0]["static_friction"] == pytest.approx(0.35, rel=0.03), got
    assert got["slip 0.7"][0]["static_friction"] == pytest.approx(0.7, rel=0.03), got
    assert got["drop 0.4"][0]["restitution"] == pytest.approx(0.4, abs=0.02), got
