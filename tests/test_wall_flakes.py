"""The flake setting of the wall tests without LIGGGHTS: decks place one multisphere flake
(turned parallel to the plate, with the film's mass and a short timestep), and the
setting stays out of the run keys at its default."""

import math
import re

import pytest

from campaign_text import write_campaign
from dem_calib.benchtests import bench_test, flake
from dem_calib.execution.build import build_run
from dem_calib.campaign.loading import load_campaign
from dem_calib.decks.render import lint
from test_wall_flakes_liggghts import FLAKES

SHEET = flake.Flake(side=0.004, spheres_per_side=3, thickness=1.0e-5)


@pytest.fixture
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, FLAKES))


@pytest.mark.parametrize("test,tilt", [("slip", 0.0), ("collision", 45.0)])
def test_flake_decks_place_one_clump_with_the_film_mass(campaign, test, tilt):
    deck = build_run(campaign, test, {}, 0, "test").files["in.deck"]
    lint(deck)
    assert "particletemplate/multisphere" in deck and "fix integr all multisphere allow_group_and_set yes" in deck
    assert "create_atoms" not in deck
    assert f"mass {flake.mass(SHEET, 915.0)!r}" in deck
    q = [float(v) for v in re.search(r"orientation constant (\S+) (\S+) (\S+) (\S+)", deck).groups()]
    assert sum(v * v for v in q) == pytest.approx(1.0, abs=1e-12)
    assert math.degrees(2.0 * math.atan2(q[2], q[0])) == pytest.approx(tilt)
    assert "particles_in_region 1" in deck
    dt = float(re.search(r"^timestep\s+(\S+)", deck, re.M).group(1))
    assert dt < 2e-6                                  # the light flake's Rayleigh time, not the sphere's


def test_flake_decks_do_not_depend_on_the_seed(campaign):
    """The flake is placed with fixed seeds: seed replicates are the same run, as for spheres."""
    for test in ("slip", "collision"):
        a = build_run(campaign, test, {}, 0, "test").files["in.deck"]
        b = build_run(campaign, test, {}, 1, "test").files["in.deck"]
        assert a == b


@pytest.mark.parametrize("name,settings", [
    ("incline_slip", {"template": "incline_slip", "material": "film"}),
    ("collision", {"template": "collision", "material": "film"}),
])
def test_flake_is_keyless_at_its_default(name, settings):
    cls = bench_test(name).Settings
    assert "flake" not in cls(**settings).model_dump()
    with_flake = cls(**settings, flake=SHEET.model_dump()).model_dump()
    assert with_flake["flake"] == SHEET.model_dump()


def test_the_flake_plate_holds_the_flake(campaign):
    """The collision plate and box widen to hold a 4 mm flake (a sphere's are 8 radii wide)."""
    spec = build_run(campaign, "collision", {}, 0, "test")
    box = re.search(r"region\s+domain block (\S+) (\S+) (\S+) (\S+)", spec.files["in.deck"]).groups()
    assert float(box[3]) - float(box[2]) > SHEET.side + 4 * 0.0007
