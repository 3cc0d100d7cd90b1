"""Flexible film flakes (sheets of springs) without LIGGGHTS: the springs, their stiffness,
the sheets' placement, the data file and the deck that reads it."""

import math
import re

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.spatial.distance import cdist

from campaign_text import write_campaign
from dem_calib.benchtests import flake
from dem_calib.execution.build import build_run
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.decks.render import lint
from test_film_flakes import FILM

SHEET = flake.Flake(side=0.006, spheres_per_side=3, thickness=1.0e-5, flexible=True)   # touching spheres of 1 mm
ROLLING_ON_SHEETS = FILM.replace("side: 0.005,", "side: 0.006,").replace("thickness: 1.0e-5}",
                                                                         "thickness: 1.0e-5, flexible: true}")
FLEXIBLE = ROLLING_ON_SHEETS.replace("film-film.rolling_friction: {low: 0.4, high: 0.8}",
                                     "film-steel.static_friction: {low: 0.3, high: 0.6}")


def test_sheet_springs_join_grid_and_diagonal_neighbours_at_rest():
    """3 x 3 spheres: 12 grid springs at the pitch, 8 diagonal ones at pitch x sqrt 2."""
    bonds = flake.sheet_bonds(SHEET)
    centres = np.array(flake.sphere_offsets(SHEET, 0.001))
    (k1, r1), (k2, r2) = flake.spring_constants(SHEET, 0.001, 1.12e6, 0.21)
    kinds = [kind for kind, _, _ in bonds]
    assert kinds.count(1) == 12 and kinds.count(2) == 8 and len(set((i, j) for _, i, j in bonds)) == 20
    for kind, i, j in bonds:
        assert np.linalg.norm(centres[i] - centres[j]) == pytest.approx(r1 if kind == 1 else r2)
    # a grid spring's force constant 2 K is the film's in-plane stiffness E t
    assert 2 * k1 == pytest.approx(2 * 1.12e6 * 1.21 * 1.0e-5) and k2 == pytest.approx(k1 / 2)
    assert r1 == pytest.approx(flake.pitch(SHEET, 0.001))


def test_a_flexible_flake_needs_touching_spheres(tmp_path):
    """Overlapping neighbours would push a sheet apart (contacts ignore its springs)."""
    with pytest.raises(ValueError, match="must touch: side = 2 r x spheres_per_side = 0.006 m"):
        flake.pitch(SHEET.model_copy(update={"side": 0.005}), 0.001)
    path = write_campaign(tmp_path, FLEXIBLE.replace("side: 0.006,", "side: 0.0055,"))
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2 and "must touch" in result.output and "Traceback" not in result.output, result.output


def test_rolling_friction_on_sheets_alone_is_refused_at_its_line(tmp_path):
    """A sheet's spheres do not spin: calibrating film-film rolling friction on sheets only
    would spend runs on a factor that does nothing (the rigid flakes' campaign is fine)."""
    assert load_campaign(write_campaign(tmp_path, FILM)) and load_campaign(write_campaign(tmp_path, FLEXIBLE))
    path = write_campaign(tmp_path, ROLLING_ON_SHEETS, name="sheets.yaml")
    result = CliRunner().invoke(main, ["validate", str(path)])
    line = ROLLING_ON_SHEETS.splitlines().index("  film-film.rolling_friction: {low: 0.4, high: 0.8}") + 1
    assert result.exit_code == 2 and "Traceback" not in result.output, result.output
    assert f"sheets.yaml:{line}" in result.output and "do not spin" in result.output, result.output


def test_sheet_timestep_resolves_a_sphere_on_its_springs():
    m = flake.mass(SHEET, 915.0) / 9
    k = 4 * 2 * sum(big_k for big_k, _ in flake.spring_constants(SHEET, 0.001, 1.12e6, 0.21))
    assert flake.sheet_timestep(SHEET, 0.001, 915.0, 1.12e6, 0.21) == pytest.approx(0.1 * 2 * math.pi * math.sqrt(m / k))


def test_sheets_are_placed_whole_apart_and_the_same_every_run():
    r, n = 0.001, 60
    placed = flake.sheet_placements(SHEET, r, n, 0.014, 0.0, 0.06, seed=15485863)
    assert placed.shape == (n, 9, 3)
    assert np.all(np.hypot(placed[..., 0], placed[..., 1]) <= 0.014 + 1e-12)
    assert placed[..., 2].min() >= 0.0 and placed[..., 2].max() <= 0.06
    local = np.array(flake.sphere_offsets(SHEET, r))
    for a in range(n):   # each sheet is the template turned rigidly (its distances kept) ...
        assert np.allclose(cdist(placed[a], placed[a]), cdist(local, local))
    flat = placed.reshape(-1, 3)
    d = cdist(flat, flat)
    other = np.repeat(np.arange(n), 9)[:, None] != np.repeat(np.arange(n), 9)[None, :]
    assert d[other].min() >= 2 * r    # ... and no sphere touches another sheet's
    assert np.array_equal(placed, flake.sheet_placements(SHEET, r, n, 0.014, 0.0, 0.06, seed=15485863))
    assert not np.array_equal(placed, flake.sheet_placements(SHEET, r, n, 0.014, 0.0, 0.06, seed=15485867))
    with pytest.raises(ValueError, match="no room"):
        flake.sheet_placements(SHEET, r, 400, 0.014, 0.0, 0.02, seed=15485863)


def test_flexible_deck_reads_sheets_of_the_film_mass(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path, FLEXIBLE))
    spec = build_run(campaign, "lift", {}, 0, "test")
    deck, data = spec.files["in.deck"], spec.files["sheets.data"]
    lint(deck)
    assert "atom_style      hybrid sphere molecular" in deck and "read_data       sheets.data" in deck
    assert "fix integr all nve\n" in deck and "multisphere" not in deck and "insert/pack" not in deck
    assert "special_bonds" not in deck and "exclude" not in deck and "variable kin equal ke" in deck
    (k1, r1), (k2, r2) = flake.spring_constants(SHEET, 0.001, 1.12e6, 0.21)
    coeffs = [[float(v) for v in line.split()[2:]] for line in deck.splitlines() if line.startswith("bond_coeff")]
    assert coeffs == [pytest.approx([k1, r1]), pytest.approx([k2, r2])]
    assert re.search(r"^300 atoms$", data, re.M) is None and "2700 atoms" in data and "6000 bonds" in data
    atoms = np.array([[float(v) for v in line.split()] for line in
                      data.split("\nAtoms\n\n")[1].split("\n\nBonds")[0].splitlines()])
    # id type x y z diameter density molecule: each sphere a ninth of the flake's mass
    volume = 4 / 3 * math.pi * 0.001 ** 3
    assert np.allclose(atoms[:, 5], 0.002) and np.allclose(atoms[:, 6] * volume, flake.mass(SHEET, 915.0) / 9)
    assert np.array_equal(atoms[:, 7], np.repeat(np.arange(1, 301), 9)) and set(atoms[:, 1]) == {1.0}
    # the sheets' spheres start inside the tube, below its top
    tube_top = max(float(v) for line in spec.files["tube.stl"].splitlines() if "vertex" in line
                   for v in line.split()[3:4])
    assert np.hypot(atoms[:, 2], atoms[:, 3]).max() < 0.015 and atoms[:, 4].max() < tube_top
    # the data file is numbers only, like a mesh: part of the run key
    assert build_run(campaign, "lift", {}, 0, "test").key == spec.key != build_run(campaign, "lift", {}, 1, "test").key
    assert set(re.sub(r"[0-9eE.+\- \n]", "", data.split("Atoms", 1)[1])) <= set("Bonds")


WALL_SHEETS = FILM.replace("""  lift: {template: cylinder_lift, material: film, wall: steel, cylinder_radius: 0.015, n_particles: 300,
         flake: {side: 0.005, spheres_per_side: 3, thickness: 1.0e-5}}""", """  slip: {template: incline_slip, material: film, wall: steel, flake: {side: 0.006, flexible: true}}
  collision: {template: collision, material: film, wall: steel, flake: {side: 0.006, flexible: true}}
  roll: {template: incline_roll, material: film, wall: steel, flake: {side: 0.006, flexible: true}}
  lift: {template: cylinder_lift, material: film, wall: steel, cylinder_radius: 0.015, n_particles: 300,
         flake: {side: 0.005, spheres_per_side: 3, thickness: 1.0e-5}}""")


@pytest.mark.parametrize("test, plane_normal", [("slip", (0.0, 0.0, 1.0)),
                                                ("collision", (math.sqrt(0.5), 0.0, math.sqrt(0.5))),
                                                ("roll", (math.sqrt(0.5), 0.0, math.sqrt(0.5)))])
def test_a_single_flake_test_reads_one_sheet_parallel_to_its_plate(tmp_path, test, plane_normal):
    """One sheet of 9 spheres and 20 springs, flat in the plane of the plate or slope it
    lies or falls on, its spheres a ninth of the film's mass each, integrated without spin;
    the collision's sheet starts at the speed of the drop."""
    campaign = load_campaign(write_campaign(tmp_path, WALL_SHEETS))
    spec = build_run(campaign, test, {}, 0, "test")
    deck, data = spec.files["in.deck"], spec.files["sheets.data"]
    lint(deck)
    assert "read_data       sheets.data" in deck and "create_box" not in deck and "multisphere" not in deck
    assert "fix integr all nve\n" in deck and "9 atoms" in data and "20 bonds" in data
    atoms = np.array([[float(v) for v in line.split()] for line in
                      data.split("\nAtoms\n\n")[1].split("\n\nBonds")[0].splitlines()])
    heights = atoms[:, 2:5] @ np.array(plane_normal)
    assert np.ptp(heights) < 1e-9 and set(atoms[:, 7]) == {1.0}
    volume = 4 / 3 * math.pi * 0.001 ** 3
    assert np.allclose(atoms[:, 6] * volume, flake.mass(SHEET, 915.0) / 9)
    velocity = [float(v) for v in re.search(r"^velocity +all set (\S+) (\S+) (\S+) units box$", deck, re.M).groups()]
    if test == "collision":
        assert velocity[:2] == [0.0, 0.0] and velocity[2] < -1.5    # most of a 0.2 m drop's 1.98 m/s
    else:
        assert velocity == [0.0, 0.0, 0.0]
    (k1, r1), (k2, r2) = flake.spring_constants(SHEET, 0.001, 1.12e6, 0.21)
    coeffs = [[float(v) for v in line.split()[2:]] for line in deck.splitlines() if line.startswith("bond_coeff")]
    assert coeffs == [pytest.approx([k1, r1]), pytest.approx([k2, r2])]


def test_a_flexible_flake_is_not_curled():
    """A sheet takes its shape from what it lies on."""
    with pytest.raises(ValueError, match="bend_deg is for rigid flakes"):
        flake.Flake(side=0.006, flexible=True, bend_deg=90)
