"""A FAKE LIGGGHTS for unit tests only: writes the files a funnel deck would, with a
synthetic heap whose angle is a known function of the deck's friction values.

The product never uses this; every bench test also has tests on the real binary.
"""

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from dem_calib.execution.launcher import LOG, Outcome
from dem_calib.materials import prime_seed
from dem_calib.stages.verify import VERIFY_SEED_BASE
from synthetic import dump_text, make_heap


def fake_angle(friction: float, rolling: float) -> float:
    """The heap angle (degrees) this fake returns for particle-particle mu and mu_r."""
    return 20.0 + 15.0 * friction + 12.0 * rolling


def fake_angle_by_size(friction: float, rolling: float, n_particles: int) -> float:
    """The heap angle with `rolling_by_size`: equal to `fake_angle` at 1,500 grains."""
    return 20.0 + 15.0 * friction + 12.0 * rolling * 1500 / n_particles


def _pp_value(deck: str, name: str) -> float:
    return float(re.search(rf"{name} peratomtypepair 2 (\S+)", deck).group(1))


def fake_cohesion_deg(cohesion_j_m3: float, n_particles: int) -> float:
    """What cohesion adds to the fake's heap angle (degrees): more on smaller heaps, so
    that two heap sizes tell cohesion from friction."""
    return cohesion_j_m3 / 10_000 * (1500 / n_particles) ** 2


def fake_liggghts_run(run_dir: Path, timeout_s: float, calls: list | None = None,
                      verify_bias: float = 0.0, cohesive: bool = False, rolling_by_size: bool = False) -> Outcome:
    """`verify_bias` (degrees) is added to runs with verification seeds, so that the
    design's surface is off by that much where the verification runs. With `cohesive`,
    particle-particle cohesion in the deck adds `fake_cohesion_deg`. With `rolling_by_size`
    the rolling friction's part of the angle scales with 1500 / n_particles, so that two
    heap sizes tell friction from rolling friction (`fake_angle_by_size`)."""
    deck = (run_dir / "in.deck").read_text()
    for line in re.findall(r"property/global \w+ \w+ (.*)", deck):
        try:
            [float(v) for v in line.split()]
        except ValueError:  # as LIGGGHTS would stop
            (run_dir / "screen.txt").write_text("ERROR: Expected floating point parameter in input script\n")
            return Outcome(1, 0.01, False)
    n = int(re.search(r"particles_in_region (\d+)", deck).group(1))
    mu, mu_r = _pp_value(deck, "coefficientFriction"), _pp_value(deck, "coefficientRollingFriction")
    angle = fake_angle_by_size(mu, mu_r, n) if rolling_by_size else fake_angle(mu, mu_r)
    cohesion = re.search(r"cohesionEnergyDensity peratomtypepair 2 (\S+)", deck)
    angle += fake_cohesion_deg(float(cohesion.group(1)), n) if cohesive and cohesion else 0.0
    seed = int(re.search(r"insert/pack seed (\d+)", deck).group(1))
    if seed > prime_seed(VERIFY_SEED_BASE * 3 - 1):
        angle += verify_bias
    x, y, z = make_heap(angle, r_foot=0.03, seed=seed % 1000)
    (run_dir / "final.dump").write_text(dump_text(1000, x, y, z - 0.01, range(1, len(x) + 1)))
    (run_dir / LOG).write_text(f"DEMCALIB inserted atoms {n}\n"
                               f"DEMCALIB final settled 1 time 1.0 ke 1e-9 atoms {n}\nDEMCALIB done\n")
    if calls is not None:
        calls.append(run_dir.name)
    return Outcome(0, 0.01, False)


def fake_crash(run_dir: Path, timeout_s: float) -> Outcome:
    """A run that dies with a LIGGGHTS error on its screen."""
    (run_dir / "screen.txt").write_text("ERROR: Lost atoms: original 4000 current 3990\n")
    return Outcome(1, 0.01, False)


def fake_angles(rows) -> np.ndarray:
    return np.array([fake_angle(f, r) for f, r in rows])


@dataclass(frozen=True)
class FakeLauncher:
    """A FAKE launcher for unit tests, in place of `execution.launcher.Launcher`: `fake`
    (a function of the run directory and the timeout, e.g. `fake_liggghts_run`) writes
    what LIGGGHTS would have written."""
    fake: Callable = fake_liggghts_run
    version: str = "fake"
    mpi_ranks: int = 1

    def run(self, run_dir: Path, timeout_s: float) -> Outcome:
        return self.fake(run_dir, timeout_s)
