"""Film flakes in the cylinder lift without LIGGGHTS: the clump's geometry, mass and inertia,
its deck (multisphere template, rigid-body integration), validation and the parser's counts."""

import math
import re

import numpy as np
import pytest
from click.testing import CliRunner

from campaign_text import write_campaign
from dem_calib.benchtests import bench_test, cylinder_lift, flake
from dem_calib.benchtests.common import RunFailed
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.decks.render import lint
from dem_calib.materials import rayleigh_time
from synthetic import BASE_Z, dump_text, make_heap

FILM = """\
name: film
materials:
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  film-steel: {restitution: 0.5, static_friction: 0.45, rolling_friction: 0.40}
  film-film: {restitution: 0.4, static_friction: 0.52, rolling_friction: 0.57}
parameters:
  film-film.restitution: {low: 0.2, high: 0.6}
  film-film.static_friction: {low: 0.4, high: 0.6}
  film-film.rolling_friction: {low: 0.4, high: 0.8}
tests:
  lift: {template: cylinder_lift, material: film, wall: steel, cylinder_radius: 0.015, n_particles: 300,
         flake: {side: 0.005, spheres_per_side: 3, thickness: 1.0e-5}}
measurements:
  - {test: lift, response: angle_of_repose, value: 43.0, n: 10}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 2, tolerance: 1.0}
engine: {jobs: 2, timeout_s: 600}
"""
SHEET = flake.Flake(side=0.005, spheres_per_side=3, thickness=1.0e-5)


@pytest.fixture
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, FILM))


def test_flake_is_a_closed_square_sheet_centred_on_its_mass():
    centres = np.array(flake.sphere_offsets(SHEET, 0.001))
    assert len(centres) == 9 and np.allclose(centres.mean(axis=0), 0.0) and np.all(centres[:, 2] == 0)
    # edge to edge the flake is `side` wide; neighbours touch or overlap (pitch <= 2 r)
    assert centres[:, 0].max() - centres[:, 0].min() + 2 * 0.001 == pytest.approx(0.005)
    assert flake.pitch(SHEET, 0.001) == pytest.approx(0.0015)
    assert flake.bounding_radius(SHEET, 0.001) == pytest.approx(math.hypot(0.0015, 0.0015) + 0.001)
    with pytest.raises(ValueError, match="touching or overlapping"):
        flake.pitch(SHEET, 0.0008)              # gaps of 0.1 mm between spheres


def test_flake_weighs_the_film_and_turns_like_a_thin_plate():
    m = flake.mass(SHEET, 915.0)
    assert m == pytest.approx(915.0 * 25e-6 * 1e-5)            # 10 um film, not 2 mm spheres
    assert m < 0.02 * 9 * 915.0 * 4 / 3 * math.pi * 0.001 ** 3
    ixx, ixy, ixz, iyy, iyz, izz = flake.inertia_tensor(SHEET, 915.0, 0.001)
    assert ixx == iyy == pytest.approx(m * 0.005 ** 2 / 12) and ixy == ixz == iyz == 0.0
    assert izz == pytest.approx(ixx + iyy)                     # perpendicular axes of a lamina
    # the light clump's Rayleigh time: that of spheres of its mean density
    t = flake.flake_rayleigh_time(SHEET, 0.001, 915.0, 1.12e6, 0.21)
    solid = rayleigh_time(0.001, 915.0, 1.12e6, 0.21)
    assert t == pytest.approx(solid * math.sqrt(m / (9 * 915.0 * 4 / 3 * math.pi * 0.001 ** 3)))


def test_bent_flake_is_a_closed_arc_centred_on_its_mass():
    """A flake bent by 120 degrees: centres on a circular arc about the y axis with the flat
    flake's spacing along it, the mass centre at the origin, neighbours still touching, a
    symmetric positive inertia that turns more easily about the bend axis than flat."""
    bent = SHEET.model_copy(update={"bend_deg": 120.0})
    c = np.array(flake.sphere_offsets(bent, 0.001))
    assert np.allclose(c.mean(axis=0), 0.0)
    rows = c.reshape(3, 3, 3)[:, 0, :]                         # one sphere of each x row
    chords = np.linalg.norm(np.diff(rows, axis=0), axis=1)
    kappa = math.radians(120.0) / (2 * flake.pitch(SHEET, 0.001))
    assert chords == pytest.approx(2 / kappa * math.sin(kappa * flake.pitch(SHEET, 0.001) / 2))
    assert np.all(chords <= 2 * 0.001)
    t = np.array(flake.inertia_tensor(bent, 915.0, 0.001))
    tensor = np.array([[t[0], t[1], t[2]], [t[1], t[3], t[4]], [t[2], t[4], t[5]]])
    assert np.all(np.linalg.eigvalsh(tensor) > 0)
    assert flake.box_volume(bent, 0.001) > flake.box_volume(SHEET, 0.001)
    assert flake.bounding_radius(bent, 0.001) < flake.bounding_radius(SHEET, 0.001)   # curled up, smaller
    assert "bend_deg" not in SHEET.model_dump() and bent.model_dump()["bend_deg"] == 120.0


def _numbers_after(deck, word, n):
    return [float(v) for v in deck.split(f" {word} ", 1)[1].split()[:n]]


def test_flake_deck_inserts_rigid_clumps_of_the_film_mass(campaign):
    spec = build_run(campaign, "lift", {}, 0, "test")
    deck = spec.files["in.deck"]
    lint(deck)
    template = next(line for line in deck.splitlines() if line.startswith("fix pts1"))
    assert "particletemplate/multisphere" in template and "nspheres 9" in template
    spheres = np.array(_numbers_after(template, "spheres", 36)).reshape(9, 4)
    assert np.allclose(spheres[:, :3], np.array(flake.sphere_offsets(SHEET, 0.001)))
    assert np.all(spheres[:, 3] == 0.001)
    assert _numbers_after(template, "mass", 1)[0] == pytest.approx(flake.mass(SHEET, 915.0))
    assert _numbers_after(template, "inertia_tensor", 6) == pytest.approx(flake.inertia_tensor(SHEET, 915.0, 0.001))
    assert template.rstrip().endswith("use_volume")
    # rigid bodies: fix multisphere integrates them (never nve/sphere too), settling is on their energy
    assert "fix integr all multisphere allow_group_and_set yes" in deck and "nve/sphere" not in deck
    assert "variable kin equal c_kinetic" in deck and "particles_in_region 300 " in deck
    m = flake.mass(SHEET, 915.0)
    threshold = float(re.search(r"\$\{kin\} < (\S+)\"", deck).group(1))
    assert threshold == pytest.approx(300 * 0.5 * m * 0.005 ** 2)
    t_r = flake.flake_rayleigh_time(SHEET, 0.001, 915.0, 1.12e6, 0.21)
    assert float(re.search(r"^timestep\s+(\S+)", deck, re.M).group(1)) == pytest.approx(0.3 * t_r)
    # insertion keeps whole flakes (bounding radius) inside the tube
    fill = [float(v) for v in deck.split("region fill cylinder z")[1].split()[:5]]
    assert fill[2] - flake.bounding_radius(SHEET, 0.001) > 0 and fill[2] + 0.001 <= 0.015 + 1e-12


def test_mass_scaled_flakes_weigh_more_and_step_longer(campaign):
    """mass_scale k: clump mass and inertia k times the film's, timestep sqrt(k) longer; the
    spheres (the contact surface) unchanged; unscaled flakes keep their run keys."""
    plain = build_run(campaign, "lift", {}, 0, "test")
    scaled = build_run(campaign, "lift", {}, 0, "test", settings_override={"flake": SHEET.model_dump() | {"mass_scale": 100}})
    templates = [next(line for line in s.files["in.deck"].splitlines() if line.startswith("fix pts1"))
                 for s in (plain, scaled)]
    assert _numbers_after(templates[1], "mass", 1)[0] == pytest.approx(100 * _numbers_after(templates[0], "mass", 1)[0])
    assert _numbers_after(templates[1], "spheres", 36) == _numbers_after(templates[0], "spheres", 36)
    steps = [float(re.search(r"^timestep\s+(\S+)", s.files["in.deck"], re.M).group(1)) for s in (plain, scaled)]
    assert steps[1] == pytest.approx(10 * steps[0])
    assert "mass_scale" not in plain.settings["flake"] and scaled.settings["flake"]["mass_scale"] == 100


def test_sphere_settings_dump_no_flake_so_run_keys_stay():
    s = cylinder_lift.Settings(template="cylinder_lift", material="soil")
    assert "flake" not in s.model_dump()
    f = cylinder_lift.Settings(template="cylinder_lift", material="film", flake={"side": 0.005})
    assert cylinder_lift.Settings.model_validate(f.model_dump()) == f


@pytest.mark.parametrize("old,new,message", [
    ("side: 0.005,", "side: 0.007,", "touching or overlapping"),          # spheres with gaps
    ("cylinder_radius: 0.015", "cylinder_radius: 0.008", "2 flake sides"),
    ("spheres_per_side: 3,", "spheres_per_side: 3, colour: 1,", "colour"),  # unknown field
])
def test_validate_refuses_impossible_flakes(tmp_path, old, new, message):
    path = write_campaign(tmp_path, FILM.replace(old, new))
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2 and message in result.output, result.output
    assert "Traceback" not in result.output


def _run_dir(tmp_path, x, y, z, inserted_spheres):
    z = np.asarray(z) - BASE_Z
    (tmp_path / "final.dump").write_text(dump_text(1000, x, y, z, range(1, len(x) + 1)))
    (tmp_path / "log.liggghts").write_text(
        f"DEMCALIB inserted atoms {inserted_spheres}\nDEMCALIB column filled 1 time 0.25 height 0.04 ke 1e-12\n"
        f"DEMCALIB final settled 1 time 1.45 start 0.25 ke 1e-14 atoms {inserted_spheres}\n")
    return tmp_path


def test_parser_counts_flakes_not_spheres(tmp_path, campaign):
    x, y, z = make_heap(30.0, r_foot=0.03)
    keep = len(x) // 9 * 9
    x, y, z = x[:keep], y[:keep], z[:keep]
    s = campaign.tests["lift"].model_copy(update={"n_particles": keep // 9})
    r = bench_test("cylinder_lift").parse(_run_dir(tmp_path, x, y, z, keep), s)
    assert r["particles_on_plate"] == keep // 9
    assert r["angle_of_repose"] == pytest.approx(30.0, abs=2.0)
    with pytest.raises(RunFailed) as err:        # 90 % of the flakes' spheres inserted
        bench_test("cylinder_lift").parse(_run_dir(tmp_path, x, y, z, int(0.9 * keep)), s)
    assert err.value.kind == "short_insertion" and "flakes" in err.value.reason


@pytest.mark.parametrize("command", ["run", "simulate"])
def test_run_and_simulate_refuse_impossible_flakes_before_any_run(tmp_path, command):
    path = write_campaign(tmp_path, FILM.replace("cylinder_radius: 0.015", "cylinder_radius: 0.008"))
    args = [command, str(path), "--out", str(tmp_path / "out")]
    if command == "simulate":
        name = next(iter(load_campaign(path).tests))
        args += ["--test", name]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2 and "2 flake sides" in result.output, result.output
    assert "Traceback" not in result.output and not (tmp_path / "out" / "runs").exists()
