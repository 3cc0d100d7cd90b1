"""What the fast tests of the lid-loaded bench tests (direct_shear, uniaxial_compression)
share: the reference soil and steel, pair values that differ in every entry, their deck
inputs and readers of a rendered deck and mesh."""

import numpy as np

from dem_calib.benchtests.base import DeckInputs
from dem_calib.campaign.schema import Material

SOIL = Material(density=1610, poisson=0.36, shear_modulus=1.0e6, radius=0.001)
STEEL = Material(density=7850, poisson=0.30, shear_modulus=7.9e10)
R = SOIL.radius
#: particle-particle and particle-wall values that differ in every entry
PP = {"restitution": 0.5, "static_friction": 0.5, "rolling_friction": 0.2, "cohesion": 0.0}
PW = {"restitution": 0.6, "static_friction": 0.4, "rolling_friction": 0.1, "cohesion": 0.0}


def inputs(test, s, pp: dict = PP, pw: dict = PW, seed_index: int = 0) -> DeckInputs:
    """As the conformance suite's `inputs`, with the soil-soil and soil-steel pairs apart."""
    names = test.roles(s)
    materials = {"soil": SOIL, "steel": STEEL}
    seeds = (10007 + 6 * seed_index, 10009 + 6 * seed_index, 10037 + 6 * seed_index)
    return DeckInputs(names, {r: materials[m] for r, m in names.items()},
                      {"soil-soil": dict(pp), "soil-steel": dict(pw)}, seeds)


def deck_line(text: str, start: str) -> list[str]:
    """The words after `start` on the deck's one line that begins with it."""
    lines = [line for line in text.splitlines() if line.startswith(start)]
    assert len(lines) == 1, (start, lines)
    return lines[0][len(start):].split()


def vertices(stl: str) -> np.ndarray:
    return np.array([[float(v) for v in line.split()[1:]] for line in stl.splitlines()
                     if line.strip().startswith("vertex")])
