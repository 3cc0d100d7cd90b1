"""Film flakes in the real cylinder lift: 200 rigid flat clumps of 3 x 3 spheres in a 20 mm
tube lifted at 0.05 m/s (two runs). The clumps stay rigid, weigh what was asked, all land on
the plate, and the heap steepens with film-film static friction (0.05 -> 0.9); rolling
friction moves it less (26.7 -> 31.8 deg for 0.2 -> 2.0 at 0.52, one seed).

The flakes are 100 um film here, not the real 10 um: the heap angle does not depend on the
flake's mass within the seed scatter (400 flakes in a 30 mm tube: 32.9 and 36.4 degrees at
10 um, 35.6 at 810 um), and the heavier flake's longer Rayleigh time makes the run 3 times
shorter."""

import re
import shutil

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from campaign_text import write_campaign
from dem_calib.benchtests import flake
from dem_calib.campaign.loading import load_campaign
from dem_calib.responses.dump import read_dump
from real_runs import run_points
from test_film_flakes import FILM

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

SMALL = FILM.replace("radius: 0.001}", "radius: 0.0007}").replace(
    "cylinder_radius: 0.015, n_particles: 300,", "cylinder_radius: 0.010, n_particles: 200, lift_speed: 0.05,").replace(
    "side: 0.005, spheres_per_side: 3, thickness: 1.0e-5", "side: 0.004, spheres_per_side: 3, thickness: 1.0e-4")
SHEET = flake.Flake(side=0.004, spheres_per_side=3, thickness=1.0e-4)
POINTS = {"slippery": {"film-film.static_friction": 0.05, "film-film.rolling_friction": 1.14},
          "rough": {"film-film.static_friction": 0.9, "film-film.rolling_friction": 1.14}}


@pytest.fixture(scope="module")
def heaps(tmp_path_factory):
    """Responses and run folder of one real run per point (two LIGGGHTS at once)."""
    tmp = tmp_path_factory.mktemp("flakes")
    return run_points(load_campaign(write_campaign(tmp, SMALL)), "lift", POINTS, tmp)


def test_flakes_stay_rigid_clumps(heaps):
    """Every run of 9 consecutive atom ids is one flake whose sphere distances are the template's."""
    template = pdist(np.array(flake.sphere_offsets(SHEET, 0.0007)))
    for name, (r, run_dir) in heaps.items():
        atoms = read_dump(run_dir / "final.dump").atoms
        assert len(atoms) == 200 * 9 and np.all(atoms.radius == 0.0007), name
        clumps = atoms[["x", "y", "z"]].to_numpy().reshape(200, 9, 3)
        distances = np.array([pdist(c) for c in clumps])
        # to the dump's six significant digits (loose spheres would move by their overlaps)
        assert np.abs(distances - template).max() < 5e-7, name
        # every flake came to rest on the plate: none fell off, the column slumped out of the tube
        assert r["particles_on_plate"] == 200 and r["runout"] > 1.5, (name, r)


def test_flakes_weigh_the_film_not_their_spheres(heaps):
    """LIGGGHTS reports the inserted mass: 200 flakes of density x side^2 x thickness."""
    for name, (_, run_dir) in heaps.items():
        screen = (run_dir / "screen.txt").read_text()
        inserted = re.search(r"inserted 200 particle templates \(mass (\S+)\)", screen)
        assert inserted, name
        assert float(inserted.group(1)) == pytest.approx(200 * flake.mass(SHEET, 915.0), rel=1e-5)


def test_flake_heap_steepens_with_static_friction(heaps):
    """Measured 16.2 -> 23.7 deg slope, 17.9 -> 26.9 deg atan(H/R98), heap 7.5 -> 12.5 mm. On
    heaps this small the sector slope scatters about 3 deg between seeds, atan(H/R98) about 2."""
    slippery, rough = heaps["slippery"][0], heaps["rough"][0]
    assert rough["height_angle"] > slippery["height_angle"] + 5.0, (slippery, rough)
    assert rough["heap_height"] > 1.3 * slippery["heap_height"], (slippery, rough)
    assert rough["angle_of_repose"] > slippery["angle_of_repose"] + 4.0, (slippery, rough)
