"""What bench tests share: the contact table of a deck, grain sizes and the run-log readers."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydantic import Field

from ..materials import HARD_LIMIT_PA, SOFT_LIMIT_PA, next_prime, youngs_modulus


#: the size-distribution setting of the sphere tests (see `size_classes`)
RADIUS_SPREAD = Field(default=0.0, ge=0.0, lt=0.5, description=(
    "relative spread s of three sphere sizes r(1-s), r, r(1+s), a third of the grains each; 0: one size"))


@dataclass(frozen=True)
class SizeClasses:
    """The sphere sizes of a deck: radii (m) and the fraction of the grains of each."""
    radius: float                       # the material's radius, m: the mean and median grain
    radii: tuple[float, ...]
    number_fractions: tuple[float, ...]

    @property
    def mass_fractions(self) -> tuple[float, ...]:
        """What `particledistribution/discrete` takes: the fraction of the mass in each size."""
        m = [x * r ** 3 for x, r in zip(self.number_fractions, self.radii)]
        return tuple(v / sum(m) for v in m)

    @property
    def mean_volume_factor(self) -> float:
        """Mean grain volume (and mass) over that of a grain of `radius`: 1 + 2 s^2."""
        return sum(x * (r / self.radius) ** 3 for x, r in zip(self.number_fractions, self.radii))

    def context(self, seed_template: int) -> dict:
        """Deck values: one `particletemplate/sphere` per size, each with its own prime seed
        (the first is `seed_template`, the others the primes after it)."""
        seeds = [seed_template]
        while len(seeds) < len(self.radii):
            seeds.append(next_prime(seeds[-1]))
        return {"template_radii": list(self.radii), "template_fractions": list(self.mass_fractions),
                "template_seeds": seeds}


def size_classes(radius: float, spread: float) -> SizeClasses:
    """One size at spread 0; else r(1-s), r, r(1+s) with equal NUMBER fractions.

    Equal numbers keep the material's radius the mean and the median grain, and keep a
    test's `n_particles` a count of grains; the mean grain volume, so the total mass, grows
    by 1 + 2 s^2 (1.22 at s = 1/3). LIGGGHTS' discrete distribution takes mass fractions:
    (1-s)^3 : 1 : (1+s)^3, normalised.
    """
    if spread == 0:
        return SizeClasses(radius, (radius,), (1.0,))
    return SizeClasses(radius, (radius * (1.0 - spread), radius, radius * (1.0 + spread)), (1 / 3,) * 3)


class RunFailed(Exception):
    """A run that finished without a usable result; `kind` is the failure class."""

    def __init__(self, kind: str, reason: str):
        self.kind, self.reason = kind, reason
        super().__init__(f"{kind}: {reason}")


@dataclass(frozen=True)
class Contact:
    """Per-type and per-pair values for a two-type deck (1 = particles, 2 = wall)."""
    youngs: tuple[float, float]
    poisson: tuple[float, float]
    restitution: tuple[float, float, float]   # 11, 12, 22
    friction: tuple[float, float, float]
    rolling: tuple[float, float, float]
    cohesion_ed: tuple[float, float, float]

    def context(self) -> dict:
        e_min, e_max = min(self.youngs), max(self.youngs)
        return {"youngs": list(self.youngs), "poisson": list(self.poisson),
                "restitution": list(self.restitution), "friction": list(self.friction),
                "rolling": list(self.rolling), "cohesion_ed": list(self.cohesion_ed),
                "cohesion": any(c > 0 for c in self.cohesion_ed),
                "soft_particles": e_min < SOFT_LIMIT_PA, "hard_particles": e_max > HARD_LIMIT_PA}


def contact(material, wall, pp: dict, pw: dict, ww: dict | None = None) -> Contact:
    """The contact table from the particle and wall materials and pair values (LIGGGHTS
    rolling convention). `ww` (wall-wall) never acts; pp's values stand in for it."""
    ww = ww or pw
    pick = lambda key: (pp[key], pw[key], ww[key])
    return Contact(
        youngs=(youngs_modulus(material.shear_modulus, material.poisson),
                youngs_modulus(wall.shear_modulus, wall.poisson)),
        poisson=(material.poisson, wall.poisson),
        restitution=pick("restitution"), friction=pick("static_friction"),
        rolling=pick("rolling_friction"), cohesion_ed=pick("cohesion"))


_MARK = re.compile(r"^DEMCALIB (\w+)(.*)$", re.MULTILINE)


def marks(run_dir: Path) -> dict[str, list[str]]:
    """The `DEMCALIB <word> values...` lines a deck prints, by word (log or screen)."""
    text = ""
    for name in ("log.liggghts", "screen.txt"):
        p = run_dir / name
        if p.exists():
            text = p.read_text(errors="replace")
            if "DEMCALIB" in text:
                break
    return {m.group(1): m.group(2).split() for m in _MARK.finditer(text)}


def mark_values(words: list[str]) -> dict[str, float]:
    """'settled 1 time 0.9' -> {'settled': 1.0, 'time': 0.9}."""
    return {k: float(v) for k, v in zip(words[::2], words[1::2])}


def read_samples(run_dir: Path, name: str, columns: int) -> np.ndarray:
    """The rows of a `fix ave/time` file with `columns` values after the step column (the
    step dropped); fewer than 3 rows or another width is `missing_output`."""
    path = Path(run_dir) / name
    if not path.exists():
        raise RunFailed("missing_output", f"no {name}")
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[0] < 3 or data.shape[1] != columns + 1:
        raise RunFailed("missing_output", f"{name} has {data.shape[0]} rows of {data.shape[1]} columns")
    return data[:, 1:]
