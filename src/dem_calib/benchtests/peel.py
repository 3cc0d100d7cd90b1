"""Film peel: the force that draws a film strip out of a soil bed (Section 3.4).

A soil base settles on the floor of a bed that is periodic in x and y (a field: no side
walls hold the soil up); a rigid strip of the wall material (`wall`, e.g. film),
`strip_width` wide, is laid on it at `base_depth` along the whole bed period in x,
`strip_length`; the grains it would cut are removed and a cover settles on top to about
`burial_depth` above it. The strip is then pulled at `pull_speed` (the study's 0.01 m/s)
for `pull_distance`, at `pull_angle_deg` above the horizontal in the x-z plane: 0 (the
default) draws it along its own plane, as a clamped film is drawn out of the soil along
the path it lies in; 90 lifts it through the cover. The force of the grains on the strip
(`fix mesh/surface/stress`) is averaged over every `sample_distance` of travel; its
component against the pull is the peel force:

- `peel_force` (N): the largest sample over the pull; `peel_force_mean` (N): their mean;
- `normal_load` (N): the mean downward force on the strip during the pull, and
  `resting_load` (N) that before it (what the strip carries);
- `cover_weight` (N): the weight of the grains whose centres lie over the strip's
  footprint, and `cover_depth` (m): the bed surface over it above the strip, both before
  the pull.

Why an endless strip: the strip is a zero-thickness mesh and its edges meet grains as a
blade a grain thick would. A finite strip buried in the bed and drawn along its plane had
to cut its way forward with its leading edge, which tripled the force (0.083 N against a
soil-film friction times cover weight of 0.031 N, in a prototype); a real film is drawn
out along the path it already occupies and has no such edge. Spanning the periodic bed,
the strip has no edge across the pull, and the wall mesh's periodic images carry it on
across the bed's boundary (the load it carries stays constant over the pull).

What to expect: the strip is rigid and does not pass the cover's weight to the base, so a
horizontal pull resists with about the soil-film friction times the cover's weight (only
its top face slides under load) and a vertical one with about the cover's weight plus the
shear of the soil along the lifted strip's sides. A flexible film on soil would rub on
both faces. Bonded-bead films (DESIGN, section 5) gave unphysical forces on this build.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..decks import meshes
from ..materials import rayleigh_time, sphere_mass
from ..responses.dump import read_dump
from .base import M, N, BenchTest, DeckInputs, TestSettings
from .common import InvalidReading, RunFailed, mark_values, marks, read_samples
from .geometry import mm


G = 9.81
PACKING_AT_INSERTION = 0.3   # solid fraction insert/pack reaches in a fill region
PACKING_SETTLED = 0.51       # mean solid fraction of the settled bed to its surface (measured)
FORCE_FILE = "force.txt"
MAX_SLIDE = 0.3             # of the strip length: its two triangles' centres stay in the bed
#: force samples during the pull needed to see whether the force levels off
MIN_PULL_SAMPLES = 8
#: how much the force may still change over the pull's second half (a line through its
#: samples, over their mean) for a steady reading: real pulls of tests/test_peel_liggghts.py
#: changed by +19 % (soil-film mu 0.6, the soil shearing), -13 % (lifted), -9 % (mu 0.8),
#: under 1 % otherwise; a strip still taking up its load rises about 45 % in 0.8 mm
STEADY_CHANGE = 0.3


class Settings(TestSettings):
    """Strip, bed and pull (m, m/s, degrees, s). Defaults: a 30 x 20 mm strip under 9 mm
    of soil, drawn 5 mm along its plane at 0.01 m/s (about 1,800 grains of 1 mm radius)."""
    template: Literal["peel"]
    wall: str = "film"
    strip_length: float = Field(default=0.030, gt=0, description="along the pull: the bed's period in x, m")
    strip_width: float = Field(default=0.020, gt=0, description="m")
    burial_depth: float = Field(default=0.009, gt=0, description="soil over the strip, m")
    base_depth: float = Field(default=0.005, gt=0, description="soil under the strip, m")
    pull_speed: float = Field(default=0.01, gt=0, le=1.0, description="m/s")
    pull_angle_deg: float = Field(default=0.0, ge=0, le=90, description="above the horizontal")
    pull_distance: float = Field(default=0.005, gt=0, description="m")
    bed_margin: float = Field(default=0.008, gt=0, description="soil beside the strip's long edges, m")
    sample_distance: float = Field(default=0.0002, gt=0, description="pull travel per force sample, m")
    timestep_fraction: float = Field(default=0.3, gt=0, le=0.45, description="of the Rayleigh time")
    settle_speed: float = Field(default=0.005, gt=0, description="mean grain speed counted as settled, m/s")
    max_settle_time: float = Field(default=1.5, gt=0, description="for the base and for the cover, s")
    grain_radius: float | None = Field(default=None, gt=0, description=(
        "soil grain radius, m; default the material's. Coarser grains (coarse-graining) make a "
        "lab-size strip affordable: the peel force follows the cover's weight, not the grain size"))
    KEYLESS_DEFAULTS: ClassVar[dict] = {"grain_radius": None}


def _direction(s: Settings) -> np.ndarray:
    """Unit vector of the pull in (x, z)."""
    a = math.radians(s.pull_angle_deg)
    return np.array([math.cos(a), math.sin(a)])


def strip_corner(s: Settings) -> tuple[float, float, float]:
    """(x, y, z) of the strip's lower-x, lower-y corner (m): it spans the bed's period in x
    and lies at `base_depth` above the floor."""
    return -s.strip_length / 2.0, -s.strip_width / 2.0, s.base_depth


def read_force(run_dir: Path) -> np.ndarray:
    """Rows (t, fx, fy, fz) of the force of the grains on the strip (N), each averaged
    over one sample window, from `force.txt`."""
    return read_samples(run_dir, FORCE_FILE, 4)


def cover_of(bed, s: Settings, radius: float) -> tuple[float, float]:
    """Weight (N) of the grains whose centres lie over the strip's footprint above it, and
    the mean height of the bed surface over the footprint above the strip (m): the top of
    the highest grain in every column one grain diameter wide."""
    x0, y0, z_strip = strip_corner(s)
    over = bed[(bed.x >= x0) & (bed.x <= x0 + s.strip_length) & (bed.y >= y0)
               & (bed.y <= y0 + s.strip_width) & (bed.z > z_strip)]
    if len(over) == 0:
        raise RunFailed("not_buried", "no grain lies over the strip")
    columns = [((over.x - x0) // (2.0 * radius)).astype(int), ((over.y - y0) // (2.0 * radius)).astype(int)]
    surface = (over.z + over.radius).groupby(columns).max().mean()
    return G * float(over["mass"].sum()), float(surface - z_strip)


class Peel(BenchTest):
    """A buried film strip drawn out of settled soil: the peel force."""
    name = "peel"
    Settings = Settings
    responses = {"peel_force": N, "peel_force_mean": N, "normal_load": N, "resting_load": N, "cover_weight": N,
                 "cover_depth": M}
    readings = ("peel_force", "peel_force_mean")
    failures = {"not_buried": "the strip has no soil cover", "not_settled": "the bed still moved at its time limit"}
    validity = {"steady_force": (f"the force against the pull levels off: over the pull's second half it changes "
                                 f"by under {STEADY_CHANGE:.0%} of its mean, in at least {MIN_PULL_SAMPLES} samples "
                                 "over the pull; lengthen pull_distance (or shorten sample_distance)")}

    def geometry_warnings(self, s: Settings, material) -> list[tuple[str, str]]:
        """A pull of fewer than MIN_PULL_SAMPLES force samples, which `steady_force` refuses."""
        samples = max(1, math.ceil(s.pull_distance / s.sample_distance))
        if samples >= MIN_PULL_SAMPLES:
            return []
        return [("sample_distance", f"a pull of {mm(s.pull_distance)} mm in samples of {mm(s.sample_distance)} mm "
                 f"gives {samples} force samples, under the {MIN_PULL_SAMPLES} that show whether the force levels "
                 f"off (steady_force): set sample_distance to at most {mm(s.pull_distance / MIN_PULL_SAMPLES)} mm")]

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and the strip mesh for one peel."""
        material, contact, seeds = inputs.material, inputs.contact(), inputs.seeds
        r = s.grain_radius or material.radius
        if min(s.burial_depth, s.base_depth) < 2.0 * r:
            raise ValueError(f"burial and base depths must be at least a grain diameter ({2 * r} m)")
        if min(s.strip_length, s.strip_width) < 4.0 * r:
            raise ValueError(f"the strip must be at least 2 grain diameters ({4 * r} m) on a side")
        direction = _direction(s)
        if s.pull_distance * direction[0] > MAX_SLIDE * s.strip_length:
            raise ValueError(f"a pull of {s.pull_distance} m at {s.pull_angle_deg} degrees slides the strip "
                             f"more than {MAX_SLIDE} of its length: its mesh would leave the bed")
        dt = s.timestep_fraction * rayleigh_time(r, material.density, material.shear_modulus, material.poisson)
        x0, y0, z_strip = strip_corner(s)
        width_y = s.strip_width + 2.0 * s.bed_margin
        area = s.strip_length * width_y
        v_grain = sphere_mass(r, 1.0)
        grains = lambda height: int(round(height * area * PACKING_SETTLED / v_grain))
        n_base = grains(z_strip + r)                      # a grain above the strip: it rests on soil
        n_total = grains(z_strip + s.burial_depth)
        base_fill_top = 2.0 * r + (z_strip + r) * PACKING_SETTLED / PACKING_AT_INSERTION
        cover_bottom = z_strip + 3.0 * r
        cover_fill_top = cover_bottom + 2.0 * r + (n_total - n_base) * v_grain / (PACKING_AT_INSERTION * area)
        strip_top = z_strip + s.pull_distance * direction[1]
        sample_steps = max(1, round(s.sample_distance / s.pull_speed / dt))
        pull_steps = sample_steps * max(1, math.ceil(s.pull_distance / s.sample_distance))
        ctx = contact.context() | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_x": [x0, x0 + s.strip_length], "box_y": [-width_y / 2.0, width_y / 2.0],
            "box_z": [-2.0 * r, max(base_fill_top, cover_fill_top, strip_top) + 4.0 * r],
            "skin": r, "timestep": dt, "radius": r, "density": material.density,
            "seed": seeds[0], "seed_template": seeds[1], "seed_distribution": seeds[2],
            "check_every": 1000, "thermo_every": 2000, "chunk_steps": max(1, int(0.05 / dt)),
            "n_base": n_base, "n_total": n_total, "base_fill_top": base_fill_top,
            "cover_fill": [cover_bottom, cover_fill_top], "max_settle_time": s.max_settle_time,
            "strip_z": z_strip, "cut_y": [y0 - r, y0 + s.strip_width + r],
            "ke_threshold_base": n_base * 0.5 * sphere_mass(r, material.density) * s.settle_speed ** 2,
            "ke_threshold": n_total * 0.5 * sphere_mass(r, material.density) * s.settle_speed ** 2,
            "pull_distance": s.pull_distance, "pull_velocity": list(s.pull_speed * direction),
            "sample_steps": sample_steps, "rest_steps": 5 * sample_steps, "pull_steps": pull_steps,
        }
        strip = meshes.parallelogram((x0, y0, z_strip), (s.strip_length, 0.0, 0.0), (0.0, s.strip_width, 0.0))
        return ctx, {"strip.stl": meshes.to_stl(strip, "strip")}

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Peel force and loads from the force samples; cover from the bed before the pull.
        A force that has not levelled off by the end of the pull (`steady_force`) is no
        peel force."""
        m = marks(run_dir)
        if "final" not in m or "pull" not in m or "bed" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        if mark_values(m["bed"])["settled"] < 1:
            raise RunFailed("not_settled", "the bed had not settled before the pull")
        t, fx, _, fz = read_force(run_dir).T
        pull_start = mark_values(m["pull"])["start"]
        d = _direction(s)
        against = -(fx * d[0] + fz * d[1])          # the grains' force on the strip against the pull
        pulling, resting = t > pull_start, t < pull_start
        if pulling.sum() < 2 or resting.sum() < 1:
            raise RunFailed("missing_output", "too few force samples before or during the pull")
        if pulling.sum() < MIN_PULL_SAMPLES:
            raise InvalidReading("steady_force", f"{int(pulling.sum())} force samples during the pull, at least "
                                 f"{MIN_PULL_SAMPLES} needed")
        late = against[pulling][int(pulling.sum()) // 2:]
        change = np.polyfit(np.arange(len(late)), late, 1)[0] * (len(late) - 1)
        if not abs(change) < STEADY_CHANGE * abs(late.mean()):
            raise InvalidReading("steady_force", f"the force changed by {change * 1e3:+.3g} mN over the pull's second "
                                 f"half, against a mean of {late.mean() * 1e3:.3g} mN")
        bed = read_dump(run_dir / "bed.dump").atoms
        weight, depth = cover_of(bed, s, float(bed.radius.max()))
        return {"peel_force": float(against[pulling].max()), "peel_force_mean": float(against[pulling].mean()),
                "normal_load": float(-fz[pulling].mean()), "resting_load": float(-fz[resting].mean()),
                "cover_weight": weight, "cover_depth": depth}
