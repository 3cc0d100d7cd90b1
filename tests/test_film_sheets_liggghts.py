"""Flexible film flakes in the real cylinder lift: 200 sheets of 3 x 3 spheres held by springs
in a 20 mm tube lifted at 0.05 m/s (one run). The springs hold (every sheet keeps its spacing),
the sheets bend where rigid clumps cannot, and the column slumps into a heap on the plate."""

import shutil

import numpy as np
import pytest

from campaign_text import write_campaign
from dem_calib.benchtests import flake
from dem_calib.campaign.loading import load_campaign
from dem_calib.responses.dump import read_dump
from real_runs import run_points
from test_film_flakes_liggghts import SMALL

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

FLEXIBLE = SMALL.replace("side: 0.004,", "side: 0.0042,").replace("thickness: 1.0e-4}", "thickness: 1.0e-4, flexible: true}").replace(
    "film-film.rolling_friction: {low: 0.4, high: 0.8}", "film-steel.static_friction: {low: 0.3, high: 0.6}")   # sheets do not roll
SHEET = flake.Flake(side=0.0042, spheres_per_side=3, thickness=1.0e-4, flexible=True)   # touching spheres of 0.7 mm
R = 0.0007


@pytest.fixture(scope="module")
def heap(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sheets")
    campaign = load_campaign(write_campaign(tmp, FLEXIBLE))
    return run_points(campaign, "lift", {"rough": {"film-film.static_friction": 0.9}}, tmp)["rough"]


def _sheets(run_dir):
    atoms = read_dump(run_dir / "final.dump").atoms.sort_values("id")
    assert len(atoms) == 200 * 9 and np.array_equal(atoms.id.to_numpy(), np.arange(1, 1801))
    return atoms[["x", "y", "z"]].to_numpy().reshape(200, 9, 3)


def test_springs_hold_every_sheet_together(heap):
    """Each spring's length within 2 % of its rest length (the heap's load stretches them by
    microns)."""
    sheets = _sheets(heap[1])
    (_, r1), (_, r2) = flake.spring_constants(SHEET, R, 1.12e6, 0.21)
    for kind, i, j in flake.sheet_bonds(SHEET):
        length = np.linalg.norm(sheets[:, i] - sheets[:, j], axis=1)
        assert np.abs(length / (r1 if kind == 1 else r2) - 1).max() < 0.02, (kind, i, j)


def test_sheets_bend_and_slump_into_a_heap(heap):
    """Rigid clumps stay flat to the dump's digits; some sheets here rest bent, a sphere
    more than a quarter radius off the plane through their spheres."""
    r, run_dir = heap
    sheets = _sheets(run_dir)
    centred = sheets - sheets.mean(axis=1, keepdims=True)
    off_plane = np.array([np.linalg.svd(c, compute_uv=False)[2] for c in centred])   # rms distance x 3
    bent = (off_plane / 3.0 > 0.25 * R).mean()
    assert bent > 0.1, np.percentile(off_plane / 3.0 / R, [50, 90, 99])
    assert r["particles_on_plate"] == 200 and r["runout"] > 1.5, r
