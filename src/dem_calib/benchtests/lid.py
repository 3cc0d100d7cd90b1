"""What the compression bench tests share (`direct_shear`, `uniaxial_compression`): grains
poured into a container with frictionless walls, pressed by a dead-load lid.

The lid (`templates/_dead_load_lid.j2`) is a layer of grains of the material held as one
rigid plate: `fix aveforce` gives them one force, `fix setforce` keeps them from moving
sideways and `fix nve` from spinning; its load rises over `RAMP_TIME` to the normal
force, a dead load as a lab's hanger gives. (A servo wall, `fix mesh/surface/stress/servo`,
was tried first: on soft soil grains it either chattered, its force alternating between
none and twice its target and the grains moving at 0.07-0.16 m/s, or at a gain low
enough to be quiet lagged its target by 6-12 % while the sample crept.)
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Callable, Literal

import numpy as np
from pydantic import Field

from ..materials import sphere_mass
from .base import BenchTest, DeckInputs, TestSettings
from .common import RADIUS_SPREAD, Contact, RunFailed, mark_values, size_classes

RAMP_TIME = 0.05               # the lid's load rises from none to the normal force over this time, s
LID_CLEARANCE = 0.1            # between the lid's grains and the walls, in grain radii
PACKING_AT_INSERTION = 0.3     # solid fraction insert/pack reaches in the fill region
PACKING_SETTLED = 0.58         # a poured bed's, for the sample's grain count
CONSOLIDATED = ("done", "time", "force", "lid", "speed", "mass", "radius")


class LidSettings(TestSettings):
    """Settings of a test whose sample a dead-load lid consolidates (m, s)."""
    wall_friction: Literal["none", "declared"] = Field(default="none", description=(
        "none: the container's walls are frictionless, as a polished box and DEM shear boxes are (in a "
        "12-grain shear box the soil-steel pair's 0.49 raised the stress ratio at 5 kPa from 0.78 to 1.12, "
        "the walls carrying what the shear plane should); declared: the material-wall pair's values"))
    timestep_fraction: float = Field(default=0.2, gt=0, le=0.45, description=(
        "of the Rayleigh time; at the heap tests' 0.3 a loaded bed of soft rough grains (soil, "
        "mu 0.9, 5 kPa) vibrates at 0.15 m/s and loses half its strength"))
    settle_speed: float = Field(default=0.002, gt=0, description="the lid's speed counted as at rest, m/s")
    min_time: float = Field(default=0.05, gt=0, description="of consolidation after the load's ramp, s")
    max_time: float = Field(default=1.0, gt=0, description="of consolidation, s")
    radius_spread: float = RADIUS_SPREAD


class LidTest(BenchTest):
    """A bench test whose container's walls may be frictionless (`LidSettings.wall_friction`)."""

    def contact(self, s: LidSettings, inputs: DeckInputs) -> Contact:
        """The deck's contact table: the pair values, the walls' friction dropped for `none`."""
        contact = inputs.contact()
        return frictionless_walls(contact) if s.wall_friction == "none" else contact

    def contact_roles(self, s: LidSettings) -> list[tuple[str, str]]:
        """The grains among themselves, and against the walls only when these have friction."""
        return super().contact_roles(s) if s.wall_friction == "declared" else [("material", "material")]


def frictionless_walls(contact: Contact) -> Contact:
    """The contact table with no friction, rolling friction or cohesion against the walls
    (nor between walls, which never touch: a wall pair's cohesion would switch SJKR on)."""
    wall = lambda v: (v[0], 0.0, 0.0)
    return replace(contact, friction=wall(contact.friction), rolling=wall(contact.rolling),
                   cohesion_ed=wall(contact.cohesion_ed))


def lid_grid(half_width: float, radius: float, clearance: float, round: bool = False) -> list[tuple[float, float]]:
    """(x, y) of the lid's grains, `clearance` from the walls of a square of `half_width`
    (a square grid as many grains wide as fit, evenly spread) or, `round`, of a circle of
    that radius (rings two radii apart from the rim inwards, as many grains on each as fit):
    the holes between neighbours are too small for a grain of `radius` to pass."""
    reach = half_width - clearance - radius           # of the outermost centres
    if round:
        out = []
        for k in range(int(reach / (2.0 * radius)) + 1):
            ring = reach - 2.0 * k * radius
            n = int(math.pi / math.asin(radius / ring)) if ring > radius else 1   # chords of 2 radii or more
            out += [(ring * math.cos(2 * math.pi * i / n), ring * math.sin(2 * math.pi * i / n)) for i in range(n)]
        return [(float(x), float(y)) for x, y in out]
    n = int(2.0 * reach / (2.0 * radius)) + 1
    xs = np.linspace(-reach, reach, n)
    return [(float(x), float(y)) for x in xs for y in xs]


def grain_count(s: LidSettings, radius: float, volume: float) -> int:
    """The sample's grain count (the lid's grains not counted): a poured bed's packing of a
    container `volume` (m3) of grains of `radius` (m) with the settings' size spread."""
    grain = 4.0 / 3.0 * math.pi * radius ** 3 * size_classes(1.0, s.radius_spread).mean_volume_factor
    return int(PACKING_SETTLED * volume / grain)


def lid_context(s: LidSettings, material, normal_force: float, positions: list, n: int, dt: float) -> dict:
    """The template values of the fill, the lid and its consolidation."""
    r = material.radius
    sizes = size_classes(r, s.radius_spread)
    lid_weight = len(positions) * sphere_mass(r, material.density) * 9.81
    grain_mass = sphere_mass(r, material.density) * sizes.mean_volume_factor
    return {"radius": r, "radius_max": max(sizes.radii), "density": material.density,
            "chunk_steps": max(1, int(round(0.01 / dt))), "min_fill_time": 0.1, "max_fill_time": 2.0,
            "ke_threshold": n * 0.5 * grain_mass * 0.005 ** 2,
            "lid_positions": positions, "load_per_grain": -(normal_force - lid_weight) / len(positions),
            "ramp_time": RAMP_TIME, "min_time": s.min_time, "max_time": s.max_time, "settle_speed": s.settle_speed}


def consolidated(marks: dict, expected: Callable[[float], int]) -> dict[str, float]:
    """The consolidated mark's values; a garbled one is `missing_output`, fewer inserted
    grains than 95 % of `expected(radius)` (the count the deck asked for, of the material's
    radius the mark states) `short_insertion`, a lid still moving `not_consolidated`."""
    try:
        cons = mark_values(marks["consolidated"])
        inserted = mark_values(marks.get("inserted", ["atoms", "0"]))["atoms"]
        missing = set(CONSOLIDATED) - set(cons)
        if missing:
            raise KeyError(", ".join(sorted(missing)))
    except (KeyError, ValueError) as exc:
        raise RunFailed("missing_output", f"a DEMCALIB line is short or garbled: {exc}") from None
    if inserted < 0.95 * expected(cons["radius"]):
        raise RunFailed("short_insertion", f"inserted {inserted:.0f} of {expected(cons['radius'])} grains")
    if cons["done"] < 1:
        raise RunFailed("not_consolidated", f"at {cons['time']:.2f} s the lid still moved at "
                        f"{abs(cons['speed']) * 1e3:.2g} mm/s")
    return cons
