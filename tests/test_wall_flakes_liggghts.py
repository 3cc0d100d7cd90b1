"""Film flakes in the wall tests on the real binary (about 35 s):
one flat rigid clump (fix multisphere) of 3 x 3 spheres, 4 mm square, 10 um film.

- incline_slip: the flake lies flat on the tilting plate and slides at tan(angle) = the
  deck's film-steel friction (measured 0.401 at 0.40 at 5 deg/s; 0.354 at 0.35 and 0.555
  at 0.55 at 10 deg/s).
- collision: the flake falls parallel to the 45-degree plate and lands on all 9 spheres at
  once. LIGGGHTS damps each sphere's contact with the whole clump's mass, so the flake's
  normal restitution is far below the deck's coefficient (0.10 at 0.5, 0.77 at 0.9): it
  rises with it, but it is not it. What comes back is the rebound of a rigid body: the
  flake leaves the plate once, spinning, and its flight is the lab's reading.
- incline_roll: the flake slides down the 45-degree slope (it does not roll), loses most
  of its speed where it meets the floor and stops short of a lossless slide.

The same tests with a flexible sheet (3 x 3 touching spheres on springs, each its share of
the film's mass): it slips at the same tangent, and its normal restitution is the deck's
coefficient (each sphere's contact is damped with its own mass), as a sphere's is."""

import shutil

import pytest

from campaign_text import write_campaign
from dem_calib.campaign.loading import load_campaign
from real_runs import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

FLAKES = """\
name: wall-flakes
materials:
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  film-steel: {restitution: 0.50, static_friction: 0.45, rolling_friction: 0.40}
  film-film: {restitution: 0.40, static_friction: 0.52, rolling_friction: 0.57}
parameters:
  film-steel.restitution: {low: 0.3, high: 0.95}
  film-steel.static_friction: {low: 0.2, high: 0.6}
  film-steel.rolling_friction: {low: 0.2, high: 0.6}
tests:
  slip: {template: incline_slip, material: film, wall: steel, tilt_rate_deg_s: 10,
         flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
  collision: {template: collision, material: film, wall: steel, drop_height: 0.150, plate_length: 0.140,
              flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
  roll: {template: incline_roll, material: film, wall: steel, slope_length: 0.140,
         flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
measurements:
  - {test: slip, response: slip_angle, value: 24.0}
stages:
  - {kind: box_behnken, centre_points: 1}
engine: {jobs: 1, timeout_s: 300}
"""
SHEETS = FLAKES.replace("flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}",
                        "flake: {side: 0.0042, spheres_per_side: 3, thickness: 1.0e-5, flexible: true}").replace(
    "  film-steel.rolling_friction: {low: 0.2, high: 0.6}\n", "").replace(     # sheets do not roll
    "{kind: box_behnken, centre_points: 1}", "{kind: central_composite, centre_points: 1}")


def _run(tmp_path, test, points, text=FLAKES):
    """{name: responses} of one real run per point."""
    campaign = load_campaign(write_campaign(tmp_path, text))
    return {name: r for name, (r, _) in run_points(campaign, test, points, tmp_path).items()}


def test_a_flake_slips_at_the_tangent_of_the_deck_friction(tmp_path):
    mus = {"low": 0.30, "high": 0.50}
    res = _run(tmp_path, "slip", {k: {"film-steel.static_friction": mu} for k, mu in mus.items()})
    for k, mu in mus.items():
        assert res[k]["static_friction"] == pytest.approx(mu, abs=0.015), (k, res[k])


def test_a_flake_rebounds_once_and_its_restitution_rises_with_the_decks(tmp_path):
    es = {"half": 0.5, "high": 0.9}
    res = _run(tmp_path, "collision", {k: {"film-steel.restitution": e} for k, e in es.items()})
    half, high = res["half"], res["high"]
    # the clump's mass damps every sphere contact: far below the deck's value, rising with it
    assert half["restitution"] < 0.5 * es["half"], half
    assert 0.6 < high["restitution"] < es["high"], high
    assert high["landing_distance"] > half["landing_distance"] + 0.05, (half, high)
    # a rigid flat body: the contact lasts tens of microseconds, the rebound slows down-slope
    assert high["contact_time"] < 1e-4 and 0.0 < high["tangential_ratio"] < 1.0, high


def test_a_mass_scaled_flake_slips_at_the_same_angle(tmp_path):
    """Coulomb friction does not depend on the weight: a flake 100 times heavier (its
    timestep 10 times longer) slips at the same tangent as the real film's."""
    campaign = load_campaign(write_campaign(tmp_path, FLAKES))
    plain = {"side": 0.004, "spheres_per_side": 3, "thickness": 1.0e-5}
    points = {"film": ("slip", {"film-steel.static_friction": 0.40}, {"flake": plain}),
              "x100": ("slip", {"film-steel.static_friction": 0.40}, {"flake": plain | {"mass_scale": 100}})}
    res = {name: r for name, (r, _) in run_points(campaign, None, points, tmp_path).items()}
    assert res["x100"]["static_friction"] == pytest.approx(0.40, abs=0.015), res
    assert res["x100"]["slip_angle"] == pytest.approx(res["film"]["slip_angle"], abs=0.5), res


def test_a_flake_slides_off_the_slope_no_farther_than_a_lossless_slide(tmp_path):
    """Energy: released L = 140 mm up a 45-degree slope, a Coulomb slider with friction mu
    goes at most S = L (sin / mu - cos) on the flat (Eq. 12 is exactly that lossless slide,
    so Eq. 12 on the simulated S reads at least mu). A rigid flake loses most of its speed
    where its leading edge meets the floor (measured: S 24.5 and 6.4 mm at mu 0.35 and 0.50
    against 184 and 99 mm lossless); less friction still goes farther."""
    from dem_calib.responses import lab
    mus = {"low": 0.35, "high": 0.50}
    res = _run(tmp_path, "roll", {k: {"film-steel.static_friction": mu} for k, mu in mus.items()})
    for k, mu in mus.items():
        lossless = lab.roll_distance(mu, 0.140, 45.0)
        assert res[k]["rolled"] == 0.0 and "rolling_friction" not in res[k], res[k]
        assert 0.0 < res[k]["roll_distance"] < lossless, (k, lossless, res[k])
        assert res[k]["rolling_friction_eq12"] > mu, (k, res[k])
    assert res["low"]["roll_distance"] > 2.0 * res["high"]["roll_distance"], res


def test_a_sheet_slips_at_the_tangent_and_rebounds_at_the_decks_restitution(tmp_path):
    """A sheet's spheres carry their own mass: LIGGGHTS damps each contact with it, so the
    normal rebound of a sheet landing flat is the deck's coefficient (measured 0.569 at
    0.57 and 0.830 at 0.83), unlike a rigid clump's; it slides at tan(angle) = mu."""
    (tmp_path / "slip").mkdir(), (tmp_path / "collision").mkdir()
    slip = _run(tmp_path / "slip", "slip", {"mu": {"film-steel.static_friction": 0.40}}, SHEETS)["mu"]
    assert slip["static_friction"] == pytest.approx(0.40, abs=0.015), slip
    points = {"low": {"film-steel.restitution": 0.5}, "high": {"film-steel.restitution": 0.8},
              "slippery": {"film-steel.restitution": 0.5, "film-steel.static_friction": 0.30}}
    res = _run(tmp_path / "collision", "collision", points, SHEETS)
    for k in ("low", "high"):
        assert res[k]["restitution"] == pytest.approx(points[k]["film-steel.restitution"], abs=0.03), (k, res[k])
    # friction takes the down-slope speed: less of it keeps more
    assert 0.0 < res["low"]["tangential_ratio"] < res["slippery"]["tangential_ratio"] < 1.0, res
