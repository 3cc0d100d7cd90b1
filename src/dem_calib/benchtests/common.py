"""What bench tests share: the contact table of a deck, grain sizes and the run-log readers."""

from __future__ import annotations

import io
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


class InvalidReading(RunFailed):
    """A reading that fails one of its test's validity conditions (`BenchTest.validity`):
    the run finished and its outputs were read, but they do not measure what the response
    means (a layer three grains thick has no angle of repose). `condition` names the
    condition, `detail` carries the numbers ("a slope fitted in 2 of 8 sectors, at least
    4 needed"); `remedy`, what to change, is added by `BenchTest.read` from the declaration."""

    def __init__(self, condition: str, detail: str, remedy: str = ""):
        self.condition, self.detail, self.remedy = condition, detail, remedy
        super().__init__("invalid_reading", f"{condition}: {detail}" + (f"; {remedy}" if remedy else ""))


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
        return {"youngs": list(self.youngs), "poisson": list(self.poisson),
                "restitution": list(self.restitution), "friction": list(self.friction),
                "rolling": list(self.rolling), "cohesion_ed": list(self.cohesion_ed),
                "cohesion": any(c > 0 for c in self.cohesion_ed), **modulus_flags(self.youngs)}

    def property_lines(self) -> list[str]:
        """The deck's `fix property/global` lines for these two types (as the templates
        write them)."""
        def matrix(v):
            return [[v[0], v[1]], [v[1], v[2]]]
        return property_lines(self.youngs, self.poisson, matrix(self.restitution), matrix(self.friction),
                              matrix(self.rolling), matrix(self.cohesion_ed))


def modulus_flags(youngs) -> dict[str, bool]:
    """LIGGGHTS refuses Young's moduli below 5e6 Pa unless `soft_particles yes` and above
    1e9 Pa unless `hard_particles yes`: which of the two a deck of these moduli needs."""
    return {"soft_particles": min(youngs) < SOFT_LIMIT_PA, "hard_particles": max(youngs) > HARD_LIMIT_PA}


def property_lines(youngs, poisson, restitution, friction, rolling, cohesion_ed, number=lambda v: str(float(v))) -> list[str]:
    """`fix property/global` lines of an N-type deck: moduli and Poisson ratios per atom
    type, pair values as symmetric N x N matrices (LIGGGHTS' rolling convention). The
    cohesion line only when some pair has cohesion (the deck then adds `cohesion sjkr`).
    Numbers are written by `number`: by default as the templates render them (Python's
    float text, which the run keys hash)."""
    n = len(youngs)

    def flat(m):
        return " ".join(number(m[i][j]) for i in range(n) for j in range(n))
    lines = [f"fix m1 all property/global youngsModulus peratomtype {' '.join(number(e) for e in youngs)}",
             f"fix m2 all property/global poissonsRatio peratomtype {' '.join(number(p) for p in poisson)}",
             f"fix m3 all property/global coefficientRestitution peratomtypepair {n} {flat(restitution)}",
             f"fix m4 all property/global coefficientFriction peratomtypepair {n} {flat(friction)}",
             f"fix m5 all property/global coefficientRollingFriction peratomtypepair {n} {flat(rolling)}"]
    if any(c > 0 for row in cohesion_ed for c in row):
        lines.append(f"fix m6 all property/global cohesionEnergyDensity peratomtypepair {n} {flat(cohesion_ed)}")
    return lines


def wall_types(inputs, walls: tuple[str, ...]) -> dict:
    """Deck context of grains (type 1) meeting walls of several materials: `walls` are
    roles, each a mesh's material; a role without a material, or with one an earlier role
    already has, shares that role's type. Gives `ntypes`, `type_of` (role -> atom type),
    per-type `youngs` and `poisson`, and the pair values as flattened N x N lists
    (`pair_restitution`, `pair_friction`, `pair_rolling`, `pair_cohesion_ed`; LIGGGHTS'
    rolling convention), with the modulus flags and `cohesion`. Wall-wall entries never
    act: the grains' values against the lower type stand in (as `contact` does for two
    types, whose lists this reproduces)."""
    names = {r: inputs.names[r] for r in walls if inputs.names.get(r)}
    order = list(dict.fromkeys(names.values()))
    type_of = {r: 2 + order.index(names.get(r, names[walls[0]])) for r in walls}
    roles = {m: next(r for r in walls if names.get(r) == m) for m in order}
    mats = [inputs.material] + [inputs.materials[roles[m]] for m in order]
    values = [inputs.pair("material", "material")] + [inputs.pair("material", roles[m]) for m in order]
    n = len(mats)

    def flat(key):
        return [values[0][key] if i == j == 0 else values[max(i, j) if min(i, j) == 0 else min(i, j)][key]
                for i in range(n) for j in range(n)]
    youngs = [youngs_modulus(m.shear_modulus, m.poisson) for m in mats]
    cohesion = flat("cohesion")
    return {"ntypes": n, "type_of": type_of, "youngs": youngs, "poisson": [m.poisson for m in mats],
            "pair_restitution": flat("restitution"), "pair_friction": flat("static_friction"),
            "pair_rolling": flat("rolling_friction"), "pair_cohesion_ed": cohesion,
            "cohesion": any(c > 0 for c in cohesion), **modulus_flags(youngs)}


def contact(material, wall, pp: dict, pw: dict, ww: dict | None = None) -> Contact:
    """The contact table from the particle and wall materials and pair values (LIGGGHTS
    rolling convention). `ww` (wall-wall) never acts; pp's values stand in for it."""
    ww = ww or pw
    pick = lambda key: (pp[key], pw[key], ww[key])
    return Contact(
        youngs=(youngs_modulus(material.shear_modulus, material.poisson),     # from G: as a dumped campaign has it
                youngs_modulus(wall.shear_modulus, wall.poisson)),
        poisson=(material.poisson, wall.poisson),
        restitution=pick("restitution"), friction=pick("static_friction"),
        rolling=pick("rolling_friction"), cohesion_ed=pick("cohesion"))


def check_heap(heap, n_sectors: int) -> None:
    """The heap tests' validity condition `sectors` on a `HeapAngle`: a slope fitted in at
    least half of the `n_sectors`, as the angle's mean needs. (A layer a few grains thick,
    read as a 2.5-3 degree "slope", passes: the loop tests' own designs read such layers at
    their low-friction corners, and a height rule waits for those campaigns to be rebuilt.)"""
    needed = (n_sectors + 1) // 2
    if len(heap.sectors) < needed:
        raise InvalidReading("sectors", f"a slope fitted in {len(heap.sectors)} of {n_sectors} sectors, "
                             f"at least {needed} needed")


def running_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Mean of each window of n samples (len(x) - n + 1 values)."""
    return np.convolve(x, np.ones(n) / n, mode="valid")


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
    step dropped); fewer than 3 rows, another width or a file ending mid-line (its last
    number may be cut) is `missing_output`, text that is not numbers a ValueError."""
    path = Path(run_dir) / name
    if not path.exists():
        raise RunFailed("missing_output", f"no {name}")
    text = path.read_text()
    if text and not text.endswith("\n"):
        raise RunFailed("missing_output", f"{name} ends mid-line")
    data = np.loadtxt(io.StringIO(text), comments="#", ndmin=2)
    if data.shape[0] < 3 or data.shape[1] != columns + 1:
        raise RunFailed("missing_output", f"{name} has {data.shape[0]} rows of {data.shape[1]} columns")
    return data[:, 1:]
