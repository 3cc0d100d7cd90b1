"""Unconfined compression (ASTM D2166): the strength of a column that stands on its own.

Grains are packed into a cylindrical mould (`column_diameter`) on a base plate (both, and
the platen, of the wall material with the declared pair's friction) and compacted by
the dead-load lid (`lid`) at `compaction_stress`; the lid is taken away, the column rests
in the mould, and the mould is removed at once (its wall fix deleted, as a split mould
opens). A column that stands is compressed by a platen coming down at `strain_rate` of
the column's height per second until `max_strain`. Readings:

- `unconfined_strength` (Pa): the peak axial stress (a running mean of five samples), the
  platen's force over the column's area corrected for the strain as ASTM D2166 does,
  A = A0 / (1 - strain); `strain_at_peak`: the strain there;
- `column_height` (m): the standing column's height; `slump`: the height it lost when
  the mould went, over its moulded height; `bulk_density` (kg/m3): the column's mass
  over the mould's area times the moulded height.

A column that slumps by more than `COLLAPSED` of its height when the mould goes has no
unconfined strength: the run fails as `column_collapsed`, a reading in itself
(cohesionless grains, or too little cohesion to carry the column's own weight). Mohr-
Coulomb links the test to the shear box: q_u = 2 c cos(phi) / (1 - sin(phi))
(`mohr_coulomb_strength`).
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
from .common import InvalidReading, RunFailed, mark_values, marks, read_samples, running_mean, size_classes
from .geometry import mm
from .lid import (LID_CLEARANCE, PACKING_AT_INSERTION, RAMP_TIME, LidSettings, LidTest, consolidated, grain_count,
                  lid_context, lid_grid)

COLLAPSED = 0.2                # a column that loses this fraction of its height without its mould has fallen
SMOOTH = 5                     # samples in the running mean the strength is read from
LAST = 0.2                     # the peak must lie before the last fifth of the compression
#: ASTM D2166: the column at least this many of the largest grains across, so that its
#: failure plane crosses many grains rather than a few chains of them
COLUMN_DIAMETERS = 10.0
#: ASTM D2166: height over diameter; shorter, the failure plane meets the platens (their
#: friction raises the strength); taller, the column buckles
ASPECT = (2.0, 2.5)


class Settings(LidSettings):
    """Mould, compaction and compression (m, s, Pa). Defaults: a 16 mm column (8 diameters
    of 1 mm-radius grains) 32 mm high (ASTM D2166's 2 diameters), compacted at 10 kPa."""
    template: Literal["uniaxial_compression"]
    wall_friction: Literal["none", "declared"] = Field(default="declared", description=(
        "declared: the base, mould and platen have the material-wall pair's values (a frictionless base lets "
        "a fallen column's grains roll out of the box); none: frictionless"))
    column_diameter: float = Field(default=0.016, gt=0, description="m")
    column_height: float = Field(default=0.032, gt=0, description="poured column's height in the mould, m")
    compaction_stress: float = Field(default=10_000.0, gt=0, le=1.0e6, description="Pa, on the lid")
    strain_rate: float = Field(default=0.2, gt=0, le=5.0, description="of the column's height per second, 1/s")
    max_strain: float = Field(default=0.25, gt=0, le=0.5, description="of the column's height")
    stand_time: float = Field(default=0.1, gt=0, description="the column stands this long before it is pressed, s")
    n_samples: int = Field(default=60, ge=20, le=1000, description="samples of the compression over max_strain")


def mohr_coulomb_strength(cohesion_pa: float, friction_angle_deg: float) -> float:
    """The unconfined compressive strength (Pa) of a Mohr-Coulomb material:
    q_u = 2 c cos(phi) / (1 - sin(phi))."""
    phi = math.radians(friction_angle_deg)
    return 2.0 * cohesion_pa * math.cos(phi) / (1.0 - math.sin(phi))


class UniaxialCompression(LidTest):
    """A compacted column, its mould removed, pressed by a platen to failure."""
    name = "uniaxial_compression"
    advise_library = "cohesion"
    Settings = Settings
    responses = {"unconfined_strength": PA, "strain_at_peak": ONE, "column_height": M, "slump": ONE,
                 "bulk_density": KG_M3}
    readings = ("unconfined_strength", "strain_at_peak", "bulk_density")
    failures = SHORT_INSERTION | {
        "not_consolidated": "at max_time the lid still moved",
        "column_collapsed": f"the column lost over {COLLAPSED:.0%} of its height when the mould was removed: no "
                            "unconfined strength (a reading in itself)",
        "not_standing": "the column still moved stand_time after the mould was removed, until max_time"}
    validity = {"compressed_to_failure": ("the axial stress peaks before the last fifth of the compression; "
                                          "raise max_strain")}

    def geometry_warnings(self, s: Settings, material) -> list[tuple[str, str]]:
        """ASTM D2166's column of COLUMN_DIAMETERS of the largest grains across, ASPECT
        times as high as it is wide."""
        d_max = 2.0 * material.radius * (1.0 + s.radius_spread)
        out = []
        if s.column_diameter < COLUMN_DIAMETERS * d_max:
            out.append(("column_diameter", f"the {mm(s.column_diameter)} mm column is {s.column_diameter / d_max:.1f} "
                        f"of the largest grains ({mm(d_max)} mm) across, under ASTM D2166's {COLUMN_DIAMETERS:g}: its "
                        f"failure crosses a few grain chains; use a column diameter of at least "
                        f"{mm(COLUMN_DIAMETERS * d_max)} mm"))
        aspect = s.column_height / s.column_diameter
        if not ASPECT[0] - 1e-9 <= aspect <= ASPECT[1] + 1e-9:
            out.append(("column_height", f"the {mm(s.column_height)} mm column is {aspect:.2f} times as high as its "
                        f"{mm(s.column_diameter)} mm diameter, outside ASTM D2166's {ASPECT[0]:g} to {ASPECT[1]:g}: "
                        + ("the failure plane meets the platens, whose friction raises the strength"
                           if aspect < ASPECT[0] else "the column may buckle rather than shear")
                        + f"; use a column height of {mm(ASPECT[0] * s.column_diameter)} to "
                        f"{mm(ASPECT[1] * s.column_diameter)} mm"))
        return out

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and mesh files for one compression run."""
        material, contact, seeds = inputs.material, self.contact(s, inputs), inputs.seeds
        r = material.radius
        sizes = size_classes(r, s.radius_spread)
        r_max, r_min = max(sizes.radii), min(sizes.radii)
        R = s.column_diameter / 2.0
        if s.column_diameter < 6.0 * 2.0 * r_max:
            raise ValueError(f"a {s.column_diameter} m column is under 6 of the largest grains across")
        if s.column_height < s.column_diameter:
            raise ValueError(f"a column {s.column_height} m high is lower than its {s.column_diameter} m diameter")
        dt = s.timestep_fraction * rayleigh_time(r_min, material.density, material.shear_modulus, material.poisson)
        area = math.pi * R ** 2
        n = grain_count(s, r, area * s.column_height)
        grain_volume = 4.0 / 3.0 * math.pi * r ** 3 * sizes.mean_volume_factor
        fill_radius = R - r_max                             # all_in keeps centres a further r_max inside
        fill_top = r_max + 2.0 * r_max + n * grain_volume / (PACKING_AT_INSERTION * math.pi * fill_radius ** 2)
        mould_top = fill_top + 4.0 * r_max
        speed = s.strain_rate * s.column_height
        press = 2.0 * r_max + s.max_strain * s.column_height      # the gap to the column, then the strain
        press_steps = max(1, int(round(press / speed / dt)))
        lid = lid_grid(R, r, LID_CLEARANCE * r, round=True)
        ctx = contact.context() | sizes.context(seeds[1]) | lid_context(s, material, s.compaction_stress * area,
                                                                        lid, n, dt) | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_half": 10.0 * R + 2.0 * r_max, "box_top": mould_top + 2.0 * r_max,
            "skin": r_max, "timestep": dt, "n_particles": n, "seed": seeds[0], "seed_distribution": seeds[2],
            "fill_radius": fill_radius, "fill_bottom": r_max, "fill_top": fill_top,
            "check_every": 1000, "thermo_every": 2000, "stand_time": s.stand_time,
            "unload_steps": max(1, int(round(RAMP_TIME / dt))), "collapsed": COLLAPSED,
            "platen_speed": speed, "press_steps": press_steps, "sample_steps": max(1, press_steps // s.n_samples),
        }
        files = {"mould.stl": meshes.to_stl(meshes.frustum(R, R, 0.0, mould_top), "mould"),
                 "platen.stl": meshes.to_stl(meshes.disk(2.0 * R, 0.0), "platen")}
        return ctx, files

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Readings of the compression curve; a column that fell when its mould went fails
        as `column_collapsed`, one whose stress has not peaked is an invalid reading."""
        run_dir = Path(run_dir)
        m = marks(run_dir)
        if "final" not in m or "consolidated" not in m or "stood" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        R = s.column_diameter / 2.0
        area = math.pi * R ** 2
        cons = consolidated(m, lambda radius: grain_count(s, radius, area * s.column_height))
        try:
            stood = mark_values(m["stood"])
            moulded, standing, platen = stood["moulded"], stood["standing"], stood["platen"]
            done = stood["done"]
        except (KeyError, ValueError) as exc:
            raise RunFailed("missing_output", f"the stood line is short or garbled: {exc}") from None
        r = cons["radius"]
        height0, height = moulded + r, standing + r         # grain tops
        slump = 1.0 - standing / moulded                    # of the highest centres, as the deck judges it
        if slump > COLLAPSED:
            raise RunFailed("column_collapsed", f"the column fell from {height0 * 1e3:.1f} to {height * 1e3:.1f} mm "
                            f"({slump:.0%}) when the mould was removed")
        if done < 1:
            raise RunFailed("not_standing", f"the column still moved at {stood.get('time', float('nan')):.2f} s")
        samples = read_samples(run_dir, "compression.txt", 2)
        travel, force = samples[:, 0], samples[:, 1]
        if len(travel) < 2 * SMOOTH:
            raise RunFailed("missing_output", f"compression.txt has {len(travel)} samples, at least {2 * SMOOTH} needed")
        strain = np.clip(travel - (platen - height), 0.0, None) / height
        stress = force * (1.0 - strain) / area              # ASTM D2166: A = A0 / (1 - strain)
        smooth = running_mean(stress, SMOOTH)
        i = int(np.argmax(smooth))
        peak_strain = float(strain[i + SMOOTH // 2])
        if not peak_strain < (1.0 - LAST) * float(strain[-1]):
            raise InvalidReading("compressed_to_failure", f"the axial stress was still at its highest, "
                                 f"{smooth[i]:.4g} Pa, at strain {peak_strain:.3f} of {float(strain[-1]):.3f}")
        return {"unconfined_strength": float(smooth[i]), "strain_at_peak": peak_strain, "column_height": height,
                "slump": slump, "bulk_density": cons["mass"] / (area * height0)}
