"""Three sphere sizes (`radius_spread`) without LIGGGHTS: the decks' templates and mass
fractions, one size left as it was, the setting's validation and the loop's candidate."""

import math
import re

import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.source import CampaignError
from dem_calib.execution.build import build_run
from dem_calib.analysis.effects import SIZE_SPREAD, candidates

LIFT = CAMPAIGN.replace("n_particles: 1500}\n", "n_particles: 1500}\n  lift: {template: cylinder_lift, "
                        "material: soil, wall: steel, cylinder_radius: 0.01, lift_speed: 0.02}\n")
R = 0.001   # the campaign's soil radius, m


def _campaign(tmp_path, text=LIFT):
    return load_campaign(write_campaign(tmp_path, text))


def _templates(deck):
    """[(seed, radius)] of the sphere templates and [(template, weight)] of the distribution."""
    spheres = [(int(s), float(r)) for s, r in
               re.findall(r"particletemplate/sphere (\d+) atom_type 1 density constant \S+ radius constant (\S+)", deck)]
    line = re.search(r"particledistribution/discrete \d+ (\d+) (.*)", deck)
    words = line.group(2).split()
    weights = [(words[i], float(words[i + 1])) for i in range(0, len(words), 2)]
    assert int(line.group(1)) == len(weights)
    return spheres, weights


@pytest.mark.parametrize("test", ["funnel", "lift"])
def test_three_sizes_in_equal_numbers(tmp_path, test):
    s = 0.25
    deck = build_run(_campaign(tmp_path), test, {}, 0, "test", settings_override={"radius_spread": s}).files["in.deck"]
    spheres, weights = _templates(deck)
    radii = [r for _, r in spheres]
    assert radii == pytest.approx([R * (1 - s), R, R * (1 + s)])
    seeds = [seed for seed, _ in spheres]
    assert len(set(seeds)) == 3 and all(x > 10_000 and all(x % d for d in range(2, math.isqrt(x) + 1)) for x in seeds)
    assert [name for name, _ in weights] == ["pts1", "pts2", "pts3"]
    # LIGGGHTS reads mass fractions: divided by the grain volume they give equal numbers
    mass = [w for _, w in weights]
    assert sum(mass) == pytest.approx(1.0)
    numbers = [m / r ** 3 for m, r in zip(mass, radii)]
    assert numbers == pytest.approx([numbers[0]] * 3)


@pytest.mark.parametrize("test", ["funnel", "lift"])
def test_the_smallest_grain_sets_the_timestep_and_the_fill_holds_the_larger_mean_volume(tmp_path, test):
    c = _campaign(tmp_path)
    one, three = (build_run(c, test, {}, 0, "test", settings_override={"radius_spread": s}).files["in.deck"]
                  for s in (0.0, 0.3))
    step = lambda d: float(re.search(r"^timestep\s+(\S+)", d, re.M).group(1))
    assert step(three) == pytest.approx(0.7 * step(one))
    fill = lambda d: [float(x) for x in d.split("region fill cylinder z")[1].split()[2:5]]
    (r1, lo1, hi1), (r3, lo3, hi3) = fill(one), fill(three)
    if test == "funnel":   # one more max-radius margin each side; the packing needs 1 + 2 s^2 more volume
        assert r3 == pytest.approx(r1 - 2 * 0.3 * R)
    packed = lambda r, lo, hi, margin: (hi - lo - 2 * margin) * math.pi * (r - margin) ** 2
    margin3 = 1.3 * R
    assert packed(r3, lo3, hi3, margin3) == pytest.approx((1 + 2 * 0.3 ** 2) * packed(r1, lo1, hi1, R), rel=1e-9)


def test_one_size_is_the_deck_and_run_key_it_was(tmp_path):
    c = _campaign(tmp_path)
    for test in ("funnel", "lift"):
        spec = build_run(c, test, {}, 0, "test")
        assert "radius_spread" not in spec.settings          # the run key hashes the settings
        spheres, weights = _templates(spec.files["in.deck"])
        assert spheres == [(10313, R)] and weights == [("pts1", 1.0)]
        assert build_run(c, test, {}, 0, "test", settings_override={"radius_spread": 0.0}).key == spec.key


@pytest.mark.parametrize("value,message", [("0.5", "less than 0.5"), ("-0.1", "greater than or equal to 0")])
def test_spread_outside_zero_to_a_half_names_file_line_and_field(tmp_path, value, message):
    text = LIFT.replace("n_particles: 1500}", f"n_particles: 1500, radius_spread: {value}}}")
    with pytest.raises(CampaignError, match=message) as err:
        _campaign(tmp_path, text)
    assert err.value.field.endswith("radius_spread") and err.value.line == 13
    assert err.value.file.endswith("campaign.yaml")


def test_film_flakes_refuse_a_spread(tmp_path):
    text = LIFT.replace("lift_speed: 0.02}", "lift_speed: 0.02, radius_spread: 0.2, flake: {side: 0.005}}")
    with pytest.raises(CampaignError, match="radius_spread is for sphere grains"):
        _campaign(tmp_path, text)


def test_the_loop_offers_three_sizes_only_to_one_size_sphere_tests(tmp_path):
    c = _campaign(tmp_path)
    (cand,) = [x for x in candidates(c, ["funnel", "lift"]) if x.effect == "size_distribution"]
    assert cand.is_setting and cand.settings == {"radius_spread": SIZE_SPREAD}
    assert cand.step_bounds() == (0.0, 1.0)
    # the switch renders, in every test it is applied to
    for test in ("funnel", "lift"):
        deck = build_run(c, test, {}, 0, "test", settings_override=cand.settings).files["in.deck"]
        assert len(_templates(deck)[0]) == 3
    spread = _campaign(tmp_path, LIFT.replace("n_particles: 1500}", "n_particles: 1500, radius_spread: 0.2}"))
    assert "size_distribution" not in {x.effect for x in candidates(spread, ["funnel"])}
    slip = _campaign(tmp_path, LIFT.replace("  lift:", "  slip: {template: incline_slip, material: soil, wall: steel}\n  lift:"))
    assert "size_distribution" not in {x.effect for x in candidates(slip, ["funnel", "slip"])}
