"""The direct shear box on the real LIGGGHTS binary: the default 24 mm box (frictionless
walls) holding a 16 mm sample of the reference soil's 1 mm-radius grains (about 1,300).
The lid holds its dead load; the Mohr-Coulomb line of cohesionless grains through three
normal stresses has a granular friction angle and passes near the origin; the friction
angle rises with the contact friction; SJKR cohesion loosens the consolidated sample only
when friction holds its load (`tangential_reduce: false`)."""

import shutil
from pathlib import Path

import pytest

from campaign_text import write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.responses import mohr_coulomb
from real_runs import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

EXAMPLE = Path(__file__).resolve().parents[1] / "campaigns" / "soil-strength.yaml"
STRESSES = {"2p5kpa": 2500.0, "5kpa": 5000.0, "10kpa": 10000.0}
POINTS = {f"mu0.5_{k}": (f"shear_{k}", {"soil-soil.static_friction": 0.5}) for k in STRESSES} | {
    f"mu{mu}_5kpa": ("shear_5kpa", {"soil-soil.static_friction": mu}) for mu in (0.2, 0.9)}


@pytest.fixture(scope="module")
def shear(tmp_path_factory):
    """Responses of one real run per point."""
    tmp = tmp_path_factory.mktemp("shear")
    text = EXAMPLE.read_text().replace("parameters: {}", "parameters:\n"
                                       "  soil-soil.static_friction: {low: 0.1, high: 1.0}")
    campaign = load_campaign(write_campaign(tmp, text))
    out = {name: r for name, (r, _) in run_points(campaign, None, POINTS, tmp).items()}
    for name, r in out.items():
        print(f"\n{name}:", {k: f"{v:.4g}" for k, v in r.items()})
    return out


def test_the_lid_holds_its_load_and_the_sample_packs_as_poured_grains(shear):
    """The dead-load lid: the grains' mean force on it over the travel is the normal force
    within 2 %; the consolidated sample's solid fraction is a granular bed's (0.45-0.7)."""
    for name, r in shear.items():
        target = STRESSES[name.split("_", 1)[1]]
        assert abs(r["normal_stress"] / target - 1) < 0.02, (name, r)
        assert 0.45 < r["bulk_density"] / 1610.0 < 0.7, (name, r)


def test_cohesionless_grains_give_a_granular_line_near_the_origin(shear):
    """phi of a bed of spheres with rolling resistance (25-45 degrees); the intercept under
    a fifth of the strength at 5 kPa (the seed noise there is about 8 %, and soft grains'
    envelope curves a little: stress ratio 0.84, 0.76, 0.72 at 2.5, 5, 10 kPa here)."""
    runs = [shear[f"mu0.5_{k}"] for k in STRESSES]
    line = mohr_coulomb.fit([r["normal_stress"] for r in runs], [r["shear_strength"] for r in runs])
    assert 25 < line.friction_angle_deg < 45, line
    assert abs(line.cohesion_pa) < 0.2 * shear["mu0.5_5kpa"]["shear_strength"], line


def test_friction_angle_rises_with_the_contact_friction(shear):
    """At 5 kPa: mu 0.2 -> 0.9 raises the stress ratio by more than the seed noise (0.60 ->
    0.90 here; three seeds of mu 0.5 spread 0.76-0.89)."""
    smooth, rough = shear["mu0.2_5kpa"]["stress_ratio"], shear["mu0.9_5kpa"]["stress_ratio"]
    assert rough > smooth + 0.15, (smooth, rough)


COHESIVE = {"soil-soil.static_friction": 0.85, "soil-soil.rolling_friction": 0.30}
SJKR = {"none": (COHESIVE | {"soil-soil.cohesion": 0.0}, {}),
        "on": (COHESIVE | {"soil-soil.cohesion": 10000.0}, {}),
        "off": (COHESIVE | {"soil-soil.cohesion": 10000.0}, {"tangential_reduce": False})}


@pytest.fixture(scope="module")
def sjkr(tmp_path_factory):
    """One 2.5 kPa run (the same seed) without cohesion and with 10,000 J/m3 of SJKR under
    each `tangential_reduce`: the box's responses and the deck's pair_style line."""
    tmp = tmp_path_factory.mktemp("sjkr")
    text = EXAMPLE.read_text().replace("parameters: {}", "parameters:\n"
                                       "  soil-soil.static_friction: {low: 0.1, high: 1.0}\n"
                                       "  soil-soil.rolling_friction: {low: 0.1, high: 0.6}\n"
                                       "  soil-soil.cohesion: {low: 0, high: 50000}")
    campaign = load_campaign(write_campaign(tmp, text))
    points = {name: ("shear_2p5kpa", values, settings) for name, (values, settings) in SJKR.items()}
    out = {}
    for name, (r, folder) in run_points(campaign, None, points, tmp).items():
        deck = (folder / "in.deck").read_text()
        out[name] = r | {"pair_style": next(ln for ln in deck.splitlines() if ln.startswith("pair_style"))}
        print(f"\n{name}:", {k: f"{v:.4g}" if isinstance(v, float) else v for k, v in out[name].items()})
    return out


def test_friction_holds_the_cohesive_load_only_with_tangential_reduce_off(sjkr):
    """LIGGGHTS' `tangential_reduce on` (the tests' default) takes the Coulomb limit from the
    normal force net of SJKR's pull, so 10,000 J/m3 of cohesion leaves the consolidated
    sample packed as cohesionless grains pack (834 kg/m3 both, seed 0; 832 and 828 at seed
    100); off (LIGGGHTS' default) takes the elastic force, so friction also holds the
    cohesive load and locks the grains as they pack: 811 kg/m3 (809 at seed 100), where a
    seed's sd is about 5. (The strength of one run differs by less than its 6-10 % seed
    noise between the three: fang2025-soil-shear.yaml reads it over a design.)"""
    assert sjkr["on"]["pair_style"].endswith("cohesion sjkr rolling_friction epsd2 tangential_reduce on")
    assert sjkr["off"]["pair_style"].endswith("cohesion sjkr rolling_friction epsd2")
    none, on, off = (sjkr[k]["bulk_density"] for k in ("none", "on", "off"))
    assert abs(on / none - 1) < 0.01, (none, on, off)
    assert off < min(on, none) - 10, (none, on, off)
