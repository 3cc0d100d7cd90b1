"""Three sphere sizes on the real LIGGGHTS binary: the funnel inserts a third of its grains
at each of r(1-s), r and r(1+s), weighing n m(r) (1 + 2 s^2), and its plate keeps fewer of
the (on average larger) grains than with one size."""

import math
import shutil

import numpy as np
import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor
from dem_calib.responses.dump import read_dump

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

N, R, DENSITY, SPREAD = 1000, 0.001, 1610.0, 1 / 3
SMALL = {"plate_radius": 0.015, "n_particles": N}


def test_three_sizes_in_equal_numbers_and_the_documented_mass(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path, CAMPAIGN.replace("cohesion: 50000", "cohesion: 0")))
    launcher = Launcher()
    specs = [build_run(campaign, "funnel", {}, 0, launcher.version, settings_override=SMALL | {"radius_spread": s})
             for s in (SPREAD, 0.0)]
    records = {s.key: r for s, r in LocalExecutor(2).map(specs, tmp_path / "out", launcher, 300)}
    three, one = (records[s.key] for s in specs)
    assert three["state"] == "done" and one["state"] == "done", (three, one)

    radius = read_dump(tmp_path / "out" / "runs" / specs[0].key / "final.dump").atoms.radius.to_numpy()
    assert len(radius) == N                                    # n_particles counts grains
    sizes = np.array([R * (1 - SPREAD), R, R * (1 + SPREAD)])
    nearest = np.abs(radius[:, None] / sizes[None, :] - 1).argmin(axis=1)
    assert np.allclose(radius, sizes[nearest], rtol=1e-5)      # exactly three radii (the dump's 6 digits)
    counts = np.bincount(nearest, minlength=3)
    sigma = math.sqrt(N * (1 / 3) * (2 / 3))                  # multinomial spread of one count
    assert np.all(np.abs(counts - N / 3) < 4 * sigma), counts
    # the total mass: n m(r) (1 + 2 s^2), within the spread that the counts allow
    grain = DENSITY * 4 / 3 * math.pi * sizes ** 3
    mass = DENSITY * 4 / 3 * math.pi * float(np.sum(radius ** 3))
    expected = N * DENSITY * 4 / 3 * math.pi * R ** 3 * (1 + 2 * SPREAD ** 2)
    mass_sigma = math.sqrt(N * (np.mean(grain ** 2) - np.mean(grain) ** 2))
    assert abs(mass - expected) < 4 * mass_sigma, (mass, expected)
    # the 30 mm plate holds a heap of about the same volume: fewer, on average larger grains
    # (measured over 5 seeds each: 379-421 grains with the spread, 437-452 without)
    assert three["responses"]["particles_on_plate"] < one["responses"]["particles_on_plate"] - 10, (three, one)
