"""Direct shear box (ASTM D3080): the shear strength of a grain bed at a normal stress.

A square box of inner width `box_width`, split at half the sample's height: the lower
half (floor, walls, and a rim at the shear plane that keeps grains from escaping through
the opening it leaves) moves along +x at `shear_speed`; the upper half (walls and a rim)
stands still. Grains are packed into the box and settle; a lid lands on them, a layer of
grains of the material held as one rigid plate (one shared force, no sideways motion, no
spin: a dead load, as a lab's hanger gives), loaded over `RAMP_TIME` to `normal_stress`
times the box's area. (A servo wall, `fix mesh/surface/stress/servo`, was tried first: on
soft soil grains it either chattered, pumping the sample's kinetic energy to 0.1 m/s
grain speeds and halving the strength of rough grains, or lagged its target by 6-12 %.)
Once the lid is at rest, the lower half travels `shear_travel` of the box's width. The
deck averages the grains' force on the lower half along x, on the lid along z, and the
lid's height over every sample interval.

Stresses are over the box's nominal area (ASTM D3080's convention; the area in contact
shrinks by the travel, 15 % by default, and so does a corrected stress's denominator):

- `shear_strength` (Pa): the largest shear stress (a running mean of five samples) over
  the travel, the failure stress ASTM reads (the peak, or the end of a curve that levels
  off; for a loose sample still hardening at the end, the stress at `shear_travel`, as a
  lab reports a curve without a peak at a stated displacement, with `levelled` 0);
  `residual_shear_stress` (Pa): the mean over the last fifth of the travel;
- `normal_stress` (Pa): the lid's mean stress over the travel (what the sample felt);
  `stress_ratio`: shear strength over it (tan of the mobilised friction angle);
- `dilation` (m): the lid's rise over the travel (negative: the sample contracted);
- `bulk_density` (kg/m3): the grains' mass over the box's area times the lid's height
  once consolidated; `peak_found`: 1 when the strength lies before the last fifth of
  the travel and 5 % above the residual (a dense sample's peak), else 0; `levelled`: 1 when
  the stress ratio's mean over the last fifth of the travel is at most 10 % (of the
  strength's ratio) above the fifth before's, else 0 (a lab and a campaign then compare
  strengths at the same travel).

Mohr-Coulomb's c and phi come from `shear_strength` at three or more normal stresses
(`dem-calib measure shear` for lab rows). The shear is quasi-static when the inertial
number I = gamma_dot d / sqrt(sigma / rho) stays under 1e-3 (gamma_dot = v / (10 d), a
shear band ten grains thick): the default speed is the one that gives 1e-3 at the test's
normal stress; a speed giving over 1e-2 is refused.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field

from ..decks import meshes
from ..materials import rayleigh_time
from .base import KG_M3, M, ONE, PA, SHORT_INSERTION, DeckInputs
from .common import InvalidReading, RunFailed, marks, read_samples, running_mean, size_classes
from .geometry import mm
from .lid import (LID_CLEARANCE, PACKING_AT_INSERTION, LidSettings, LidTest, consolidated, grain_count,
                  lid_context, lid_grid)

QUASI_STATIC = 1e-3            # inertial number of the default shear speed
MAX_INERTIAL = 1e-2            # a faster shear is refused
SHEAR_BAND = 10.0              # grain diameters over which the shear rate is taken
HELD_BAND = 0.10               # the lid's mean stress over the travel within this fraction of the target
LEVELLED = 0.10                # the last fifth of the travel's stress ratio over the fifth before's, at most
LAST = 0.2                     # the residual's share of the travel
SMOOTH = 5                     # samples in the running mean the strength is read from
#: ASTM D3080's least box width and sample thickness, in the largest grain's diameters (the
#: deck refuses less): fewer grains across the box let single chains carry the shear
BOX_DIAMETERS = 10.0
SAMPLE_DIAMETERS = 6.0


class Settings(LidSettings):
    """Box, normal stress and shear (m, s, Pa). Defaults: a 24 mm box (12 diameters of
    1 mm-radius grains, over ASTM D3080's 10) and a 16 mm sample, 5 kPa."""
    template: Literal["direct_shear"]
    normal_stress: float = Field(default=5000.0, gt=0, le=1.0e6, description="Pa, on the lid")
    box_width: float = Field(default=0.024, gt=0, description="inner width of the square box, m")
    sample_height: float = Field(default=0.016, gt=0, description="poured sample's height, split at its half, m")
    shear_travel: float = Field(default=0.2, gt=0, le=0.3, description="of the box width")
    shear_speed: float | None = Field(default=None, gt=0, le=1.0, description=(
        "m/s; default: the quasi-static speed, inertial number 1e-3 at the normal stress"))
    n_samples: int = Field(default=60, ge=20, le=1000, description="samples of the shear curve over the travel")


def quasi_static_speed(normal_stress: float, density: float, inertial: float = QUASI_STATIC) -> float:
    """The lower half's speed (m/s) at which the inertial number I = gamma_dot d /
    sqrt(sigma / rho), with gamma_dot = v / (SHEAR_BAND d), is `inertial`."""
    return inertial * SHEAR_BAND * math.sqrt(normal_stress / density)


def inertial_number(speed: float, normal_stress: float, density: float) -> float:
    """I of a shear at `speed` (m/s) under `normal_stress` (Pa), grain density (kg/m3)."""
    return speed / (SHEAR_BAND * math.sqrt(normal_stress / density))


class DirectShear(LidTest):
    """The lower half of a split box shears a bed under a lid loaded at a normal stress."""
    name = "direct_shear"
    advise_library = "cohesion"
    lab_reduction = "shear"
    Settings = Settings
    advise_variants = {"normal_stress": (0.5, 2.0)}
    responses = {"shear_strength": PA, "residual_shear_stress": PA, "normal_stress": PA, "stress_ratio": ONE,
                 "dilation": M, "bulk_density": KG_M3, "peak_found": ONE, "levelled": ONE}
    readings = ("shear_strength", "residual_shear_stress", "dilation", "bulk_density")
    failures = SHORT_INSERTION | {
        "not_consolidated": "at max_time the lid still moved"}
    validity = {
        "normal_stress_held": (f"the lid's mean stress over the travel is within {HELD_BAND:.0%} of normal_stress; "
                               "lengthen min_time (the lid had not come to rest) or lower shear_speed"),
        "sample_height": ("the consolidated sample stands at least two grain diameters above the shear plane; "
                          "raise sample_height")}

    def geometry_warnings(self, s: Settings, material) -> list[tuple[str, str]]:
        """ASTM D3080's box of BOX_DIAMETERS and sample of SAMPLE_DIAMETERS of the largest
        grains (which the deck refuses, with no line to point at)."""
        d_max = 2.0 * material.radius * (1.0 + s.radius_spread)
        out = []
        for field, value, least, what in (("box_width", s.box_width, BOX_DIAMETERS, "wide"),
                                          ("sample_height", s.sample_height, SAMPLE_DIAMETERS, "high")):
            if value < least * d_max:
                out.append((field, f"the {mm(value)} mm {'box' if field == 'box_width' else 'sample'} is "
                            f"{value / d_max:.1f} of the largest grains ({mm(d_max)} mm) {what}, under ASTM D3080's "
                            f"{least:g}: the deck refuses it; use {field} of at least {mm(least * d_max)} mm"))
        return out

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and mesh files for one shear run."""
        material, contact, seeds = inputs.material, self.contact(s, inputs), inputs.seeds
        r = material.radius
        sizes = size_classes(r, s.radius_spread)
        r_max, r_min = max(sizes.radii), min(sizes.radii)
        if s.box_width < BOX_DIAMETERS * 2.0 * r_max:
            raise ValueError(f"a {s.box_width} m box is under {BOX_DIAMETERS:g} of the largest grains wide "
                             "(ASTM D3080)")
        if s.sample_height < SAMPLE_DIAMETERS * 2.0 * r_max:
            raise ValueError(f"a {s.sample_height} m sample is under {SAMPLE_DIAMETERS:g} of the largest grains high")
        speed = s.shear_speed or quasi_static_speed(s.normal_stress, material.density)
        if inertial_number(speed, s.normal_stress, material.density) > MAX_INERTIAL:
            raise ValueError(f"shear_speed {speed} m/s is not quasi-static at {s.normal_stress} Pa: inertial number "
                             f"{inertial_number(speed, s.normal_stress, material.density):.2g}, at most {MAX_INERTIAL} "
                             f"(the default speed gives {QUASI_STATIC})")
        dt = s.timestep_fraction * rayleigh_time(r_min, material.density, material.shear_modulus, material.poisson)
        a = s.box_width / 2.0
        area = s.box_width ** 2
        grain_volume = 4.0 / 3.0 * math.pi * r ** 3 * sizes.mean_volume_factor
        n = grain_count(s, r, area * s.sample_height)
        fill_half = a - r_max                               # all_in keeps centres a further r_max inside
        fill_bottom = r_max
        fill_top = fill_bottom + 2.0 * r_max + n * grain_volume / (PACKING_AT_INSERTION * (2.0 * fill_half) ** 2)
        split = s.sample_height / 2.0
        travel = s.shear_travel * s.box_width
        rim = travel + 2.0 * r_max
        ring_top = fill_top + 4.0 * r_max
        gap = 0.1 * r_min                                   # between the halves, far under a grain
        lid = lid_grid(a, r, LID_CLEARANCE * r)
        shear_steps = max(1, int(round(travel / speed / dt)))
        ctx = contact.context() | sizes.context(seeds[1]) | lid_context(s, material, s.normal_stress * area, lid, n, dt) | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_x": a + rim + travel + 2.0 * r_max, "box_y": a + rim + 2.0 * r_max, "box_top": ring_top + 2.0 * r_max,
            "skin": r_max, "timestep": dt, "n_particles": n, "seed": seeds[0], "seed_distribution": seeds[2],
            "fill_half": fill_half, "fill_bottom": fill_bottom, "fill_top": fill_top,
            "check_every": 1000, "thermo_every": 2000,
            "travel": travel, "shear_speed": speed, "shear_steps": shear_steps,
            "sample_steps": max(1, shear_steps // s.n_samples),
        }
        files = {"lower.stl": meshes.to_stl(np.concatenate([meshes.rectangle(-a, a, -a, a, 0.0),
                                                            meshes.square_ring(a, 0.0, split, rim, split)]), "lower"),
                 "upper.stl": meshes.to_stl(meshes.square_ring(a, split + gap, ring_top, rim, split + gap), "upper")}
        return ctx, files

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Readings of the shear curve; a short fill and a sample that did not consolidate
        fail; a lid that lost its stress and a sample under the shear plane are invalid
        readings."""
        run_dir = Path(run_dir)
        m = marks(run_dir)
        if "final" not in m or "consolidated" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        area = s.box_width ** 2
        cons = consolidated(m, lambda radius: grain_count(s, radius, area * s.sample_height))
        samples = read_samples(run_dir, "shear.txt", 5)
        u, f_lower, lid_force, lid_z = samples[:, 0], samples[:, 1], samples[:, 3], samples[:, 4]
        r = cons["radius"]
        if cons["lid"] - s.sample_height / 2.0 < 4.0 * r:
            raise InvalidReading("sample_height", f"the lid stands {(cons['lid'] - s.sample_height / 2) * 1e3:.1f} mm "
                                 f"above the shear plane, {4.0 * r * 1e3:.1f} mm needed")
        if len(u) < 2 * SMOOTH:
            raise RunFailed("missing_output", f"shear.txt has {len(u)} samples, at least {2 * SMOOTH} needed")
        tau, sigma = -f_lower / area, lid_force / area
        normal = float(sigma.mean())
        if not abs(normal / s.normal_stress - 1.0) <= HELD_BAND:
            raise InvalidReading("normal_stress_held", f"the lid's mean stress over the travel was {normal:.4g} Pa "
                                 f"against {s.normal_stress:.4g} Pa ({normal / s.normal_stress - 1:+.0%})")
        smooth = running_mean(tau, SMOOTH)
        i_peak = int(np.argmax(smooth))
        strength = float(smooth[i_peak])
        last = u >= (1.0 - LAST) * u[-1]
        before = (u >= (1.0 - 2.0 * LAST) * u[-1]) & ~last
        rise = (np.mean(tau[last] / sigma[last]) - np.mean(tau[before] / sigma[before])) / (strength / normal)
        residual = float(tau[last].mean())
        u_peak = u[i_peak + SMOOTH // 2]                    # the window's middle sample
        peak_found = u_peak < (1.0 - LAST) * u[-1] and strength >= 1.05 * residual
        height = cons["lid"] - r                            # the sample's top: the lid grains' underside
        return {"shear_strength": strength, "residual_shear_stress": residual, "normal_stress": normal,
                "stress_ratio": strength / normal, "dilation": float(lid_z[-1] - lid_z[0]),
                "bulk_density": cons["mass"] / (area * height), "peak_found": float(peak_found),
                "levelled": float(rise <= LEVELLED)}

