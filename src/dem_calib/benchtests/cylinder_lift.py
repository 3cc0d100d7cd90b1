"""Cylinder lift: static angle of repose of material slumping out of a lifted tube.

Grains are packed into a vertical tube (`cylinder_radius`, mesh; of the plate's material or
its own, `tube_wall`: a third atom type) standing on a circular plate and settle into a
column; the tube then rises at `lift_speed` (m/s, `fix move/mesh
linear`) until its lower edge is `clearance` above the column, and the column slumps into a
heap. Grains that roll off the plate fall to a catch floor. The heap is read by the
funnel's extractor (`responses.angle_of_repose.heap_angle`, centred on the tube axis):

- `angle_of_repose`, `angle_spread` (degrees): sector free-surface fit and its spread;
- `height_angle` (degrees): atan(H / R98); `heap_height` H and `r98` (m);
- `runout`: R98 over the tube radius; `column_height` (m): the settled column before the lift;
- `particles_on_plate`; `settle_time` (s): from the start of the lift to settled.

The material may be film flakes (`flake`, see `benchtests.flake`): flat rigid clumps of
the material's spheres (`fix multisphere`, inserted at random orientations) with the real
film's mass; `n_particles` then counts flakes, and the heap is read from the spheres'
positions. Light flakes need a short timestep (the Rayleigh time at the film's mass): a
run costs several times a sphere run of the same sphere count. Flexible flakes
(`flake: {flexible: true}`) are sheets of springs read from a data file (`sheets.data`,
placed from the template seed) instead of inserted clumps.

The lift speed changes the angles by 7-15 degrees between 0.005 and 0.05 m/s (DESIGN
section 6): set it to the lab's. The default plate is wide enough for a 10-degree heap of
the column's volume; a heap that reaches the plate edge fails (`heap_truncated`), since its
runout would be the plate's. A column that does not slump (strong cohesion) fails as
`column_stands` rather than having a slope fitted to it. Particle-wall cohesion is not
modelled (as in the funnel test).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from ..decks import meshes
from ..materials import rayleigh_time, sphere_mass
from ..responses.angle_of_repose import TooFewGrains, heap_angle, runout
from ..responses.dump import read_dump
from . import flake as flakes
from .base import COUNT, DEG, M, ONE, S, SHORT_INSERTION, BenchTest, DeckInputs, TestSettings
from .common import (RADIUS_SPREAD, InvalidReading, RunFailed, check_heap, mark_values, marks, size_classes,
                     wall_types)
from .geometry import EDGE_DIAMETERS, MIN_HEAP_DIAMETERS, PLAUSIBLE_REPOSE_DEG, heap_estimate, mm


PACKING_AT_INSERTION = 0.3   # solid fraction insert/pack reaches in the fill region
PACKING_SETTLED = 0.55       # solid fraction of the settled column (a low estimate: taller)
FLATTEST_HEAP_DEG = 10.0     # the default plate holds a cone this flat of the column's volume
STANDING = (0.8, 1.3)        # heap height over column height above, runout below: not slumped
FLAKE_PACKING_AT_INSERTION = 0.2   # of the flakes' box volume (side^2 x 2r), measured: all inserted
FLAKE_PACKING_SETTLED = 0.45       # of the box volume in the settled column (0.53 measured)
#: a column lower than this fraction of its radius slumps only at its rim when lifted: the
#: heap keeps its flat top (Lube et al. 2004, axisymmetric collapses), which the slope fit takes in
MIN_COLUMN_ASPECT = 0.74


class Settings(TestSettings):
    """Tube, fill and lift (m, m/s, s). Defaults: a 20 mm tube, 1,500 grains, 0.01 m/s."""
    template: Literal["cylinder_lift"]
    cylinder_radius: float = Field(default=0.010, gt=0, description="inner radius of the tube, m")
    cylinder_height: float | None = Field(default=None, gt=0, description="m; default: the fill region's top")
    n_particles: int = Field(default=1500, ge=200, le=200_000)
    lift_speed: float = Field(default=0.01, gt=0, le=2.0, description="m/s")
    plate_radius: float | None = Field(default=None, gt=0, description="m; default holds a 10-degree heap")
    clearance: float | None = Field(default=None, gt=0, description="tube edge above the column when the lift stops, m; default 3 grain diameters")
    timestep_fraction: float = Field(default=0.3, gt=0, le=0.45, description="of the Rayleigh time")
    settle_speed: float = Field(default=0.005, gt=0, description="mean grain speed counted as settled, m/s")
    min_time: float = Field(default=0.2, gt=0, description="after the lift, s")
    max_time: float = Field(default=12.0, gt=0, description="from the start of the lift, s")
    n_sectors: int = Field(default=8, ge=2, le=36)
    flake: flakes.Flake | None = Field(default=None, description="film flakes instead of spheres")
    radius_spread: float = RADIUS_SPREAD
    tube_wall: str | None = Field(default=None, description="the tube's material (acrylic, say); the "
                                  "plate's (`wall`) when not given")
    KEYLESS_DEFAULTS: ClassVar[dict] = {"flake": None, "radius_spread": 0.0, "tube_wall": None}

    @model_validator(mode="after")
    def _flakes_have_one_size(self):
        if self.flake is not None and self.radius_spread != 0:
            raise ValueError("radius_spread is for sphere grains: film flakes are built of one sphere size")
        return self


def _column_volume(s: Settings, r: float) -> float:
    if s.flake is not None:
        return s.n_particles * flakes.box_volume(s.flake, r) / FLAKE_PACKING_SETTLED
    return (s.n_particles * (4.0 / 3.0) * math.pi * r ** 3 * size_classes(r, s.radius_spread).mean_volume_factor
            / PACKING_SETTLED)


def plate_radius(s: Settings, r: float) -> float:
    """The plate radius (m): the setting, or 1.3 R of a FLATTEST_HEAP_DEG cone holding the
    settled column's volume, at least 3 tube radii; r is the material's radius."""
    if s.plate_radius is not None:
        return s.plate_radius
    cone = (3.0 * _column_volume(s, r) / (math.pi * math.tan(math.radians(FLATTEST_HEAP_DEG)))) ** (1 / 3)
    return max(3.0 * s.cylinder_radius, 1.3 * cone)


@dataclass(frozen=True)
class Particles:
    """What the particle shape decides in the deck: timestep (s), how far insertion keeps
    centres inside the fill region (m; all_in: the bounding radius), the fill volume (m3),
    one particle's mass (kg), the default clearance (m) and the template's particle values."""
    timestep: float
    margin: float
    fill_volume: float
    mass: float
    clearance: float
    context: dict = field(default_factory=dict)


def particles(s: Settings, material) -> Particles:
    """Spheres of the material's radius (or of three sizes about it, `common.size_classes`:
    the smallest sets the timestep, the largest the margin, the mass is the mean grain's),
    or flakes of them with the film's mass."""
    r, f = material.radius, s.flake
    if f is None:
        sizes = size_classes(r, s.radius_spread)
        r_max, r_min = max(sizes.radii), min(sizes.radii)
        if s.cylinder_radius < 4.0 * 2.0 * r:       # mean grains: a spread must not refuse a deck that ran
            raise ValueError(f"cylinder radius {s.cylinder_radius} m is under 4 grain diameters")
        dt = s.timestep_fraction * rayleigh_time(r_min, material.density, material.shear_modulus, material.poisson)
        fill = s.n_particles * (4.0 / 3.0) * math.pi * r ** 3 * sizes.mean_volume_factor / PACKING_AT_INSERTION
        return Particles(dt, r_max, fill, sphere_mass(r, material.density) * sizes.mean_volume_factor,
                         6.0 * r, {"flake": False, "sheets": False})
    if s.cylinder_radius < 2.0 * f.side:
        raise ValueError(f"cylinder radius {s.cylinder_radius} m is under 2 flake sides")
    elastic = (material.shear_modulus, material.poisson)
    dt = flakes.flake_timestep(f, r, material.density, *elastic, s.timestep_fraction)
    if f.flexible:
        context = {"flake": False, "sheets": True, "flake_nspheres": f.spheres_per_side ** 2,
                   "springs": flakes.spring_constants(f, r, *elastic)}
    else:
        context = flakes.deck_context(f, r, material.density) | {"sheets": False}
    return Particles(dt, flakes.bounding_radius(f, r),
                     s.n_particles * flakes.box_volume(f, r) / FLAKE_PACKING_AT_INSERTION,
                     flakes.mass(f, material.density), f.side, context)


def _sheets_data(s: Settings, material, ctx: dict) -> str:
    """The data file of the flexible flakes, placed at random in the fill region from the
    template seed."""
    f, r = s.flake, material.radius
    centres = flakes.sheet_placements(f, r, s.n_particles, ctx["fill_radius"], ctx["fill_bottom"], ctx["fill_top"],
                                      ctx["seed_template"])
    box = (-ctx["box_half"], ctx["box_half"], -ctx["box_half"], ctx["box_half"], ctx["floor_z"] - 0.002, ctx["box_top"])
    return flakes.sheets_data(f, r, material.density, centres, box)


def _check_slumped(atoms, s: Settings, column_height: float) -> None:
    """A column still standing (most of its height left, little runout) fails: no slope to fit."""
    on = atoms[atoms.z >= 0.0]
    if len(on) == 0:
        raise RunFailed("heap_lost", "no grain is left on the plate")
    reach = runout(float(np.quantile(np.hypot(on.x, on.y), 0.98)), s.cylinder_radius)
    top = float((on.z + on.radius).nlargest(3).median())
    if top > STANDING[0] * column_height and reach < STANDING[1]:
        raise RunFailed("column_stands", f"the column did not slump: {top * 1e3:.1f} mm of a "
                        f"{column_height * 1e3:.1f} mm column stand, runout {reach:.2f} tube radii")


class CylinderLift(BenchTest):
    """A column in a tube slumps into a heap as the tube is lifted."""
    name = "cylinder_lift"
    Settings = Settings
    extra_roles = ("tube_wall",)
    advise_variants = {"lift_speed": (0.2,), "cylinder_radius": (1.5,)}
    deck_variants = {k: v | {"cylinder_radius": 0.015, "n_particles": 200} for k, v in flakes.DECK_VARIANTS.items()}
    responses = {"angle_of_repose": DEG, "angle_spread": DEG, "height_angle": DEG, "heap_height": M, "r98": M,
                 "runout": ONE, "column_height": M, "particles_on_plate": COUNT, "settle_time": S}
    readings = ("angle_of_repose", "height_angle", "heap_height", "r98", "runout")
    failures = SHORT_INSERTION | {"not_settled": "the heap still moved at max_time",
                "column_stands": "the column did not slump", "heap_truncated": "the heap reached the plate edge",
                "heap_lost": "grains left the plate"}
    validity = {
        "heap_grains": "at least 200 grains (or flakes' spheres) rest on the plate; use more grains",
        "sectors": ("a slope is fitted in at least half of the n_sectors azimuthal sectors; use more grains or "
                    "set fewer n_sectors"),
    }

    def geometry_warnings(self, s: Settings, material) -> list[tuple[str, str]]:
        """The settled column (`_column_volume`) in the tube and the cone it slumps into at
        the flattest PLAUSIBLE_REPOSE_DEG: a column under MIN_COLUMN_ASPECT of the tube's
        radius keeps its flat top, a cone under MIN_HEAP_DIAMETERS grains (flake sides) high
        is a layer with no slope to read, and one whose toe comes within EDGE_DIAMETERS of
        the plate's edge is truncated (`heap_truncated`)."""
        r = material.radius
        size, sizes = (2.0 * r, "grain diameters") if s.flake is None else (s.flake.side, "flake sides")
        what = f"{s.n_particles} {'grains' if s.flake is None else 'flakes'} of {mm(r)} mm radius"
        volume, flattest, out = _column_volume(s, r), PLAUSIBLE_REPOSE_DEG[0], []
        column = volume / (math.pi * s.cylinder_radius ** 2)
        if column < MIN_COLUMN_ASPECT * s.cylinder_radius:
            need = s.n_particles * MIN_COLUMN_ASPECT * s.cylinder_radius / column
            out.append(("cylinder_radius", f"{what} settle into a column {mm(column)} mm high in the "
                        f"{mm(s.cylinder_radius)} mm-radius tube, {column / s.cylinder_radius:.2f} of its radius, "
                        f"under the {MIN_COLUMN_ASPECT:g} below which a lifted column slumps only at its rim and "
                        f"the heap keeps a flat top: use a narrower tube or at least {need:.0f} "
                        f"{'grains' if s.flake is None else 'flakes'}"))
        cone = heap_estimate(volume, flattest, None, 1.0, 1.0)
        if cone.height < MIN_HEAP_DIAMETERS * size:
            need = s.n_particles * (MIN_HEAP_DIAMETERS * size / cone.height) ** 3
            out.append(("n_particles", f"{what} slump into a heap about {cone.height / size:.1f} {sizes} high at a "
                        f"{flattest:g}-degree angle of repose, under the {MIN_HEAP_DIAMETERS:g} a slope can be read "
                        f"from: use at least {need:.0f} {'grains' if s.flake is None else 'flakes'}"))
        plate = plate_radius(s, r)
        if cone.base_radius > plate - EDGE_DIAMETERS * 2.0 * r:
            out.append(("plate_radius", f"the heap of {what} reaches {mm(cone.base_radius)} mm out at a "
                        f"{flattest:g}-degree angle of repose, within {EDGE_DIAMETERS:g} grain diameters of the "
                        f"{mm(plate)} mm plate's edge: it would be truncated (heap_truncated); use a plate radius "
                        f"of at least {mm(cone.base_radius + EDGE_DIAMETERS * 2.0 * r)} mm, or leave it out (the "
                        f"default holds a {FLATTEST_HEAP_DEG:g}-degree heap)"))
        return out

    def heap(self, run_dir: Path, s: Settings):
        """The heap readings (HeapAngle) of a finished run, for the parser and the report."""
        atoms = read_dump(run_dir / "final.dump").atoms
        rad = atoms.radius.to_numpy()
        r = float(rad.max()) / (1.0 + s.radius_spread)     # the material's radius: the largest is r(1+s)
        return heap_angle(atoms.x.to_numpy(), atoms.y.to_numpy(), atoms.z.to_numpy(), rad, base_z=0.0,
                          base_radius=plate_radius(s, r), n_sectors=s.n_sectors,
                          axis=(0.0, 0.0))

    def contact_roles(self, s: Settings) -> list[tuple[str, str]]:
        """The grains among themselves, on the plate and in the tube."""
        return [("material", "material"), ("material", "wall")] + [("material", "tube_wall")] * bool(s.tube_wall)

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and mesh files for one cylinder lift."""
        material, contact, seeds = inputs.material, inputs.contact(), inputs.seeds
        r = material.radius
        shape = particles(s, material)
        dt = shape.timestep
        fill_radius = s.cylinder_radius - r          # all_in keeps centres a further margin inside
        fill_bottom = 0.0
        fill_top = fill_bottom + 2.0 * shape.margin + shape.fill_volume / (math.pi * (fill_radius - shape.margin) ** 2)
        tube_h = s.cylinder_height if s.cylinder_height is not None else fill_top + 2.0 * r
        if tube_h < fill_top:
            raise ValueError(f"cylinder height {tube_h} m is under the {fill_top:.4g} m that "
                             f"insertion of {s.n_particles} grains needs")
        plate = plate_radius(s, r)
        if plate < s.cylinder_radius + 2.0 * r:
            raise ValueError(f"plate radius {plate} m must exceed the cylinder radius by a grain diameter")
        clearance = s.clearance if s.clearance is not None else shape.clearance
        catch = 1.15 * plate
        chunk = max(1, int(0.05 / dt))
        walls = wall_types(inputs, ("wall", "tube_wall"))
        if shape.context.get("sheets") and walls["ntypes"] > 2:
            raise ValueError("flexible sheets read their two atom types from their data file: the tube "
                             "takes the plate's material (leave tube_wall out)")
        ctx = contact.context() | walls | size_classes(r, s.radius_spread).context(seeds[1]) | shape.context | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_half": 1.1 * catch, "floor_z": -0.02,
            # the tube rises by at most its own height plus the clearance
            "box_top": 2.0 * tube_h + clearance + 4.0 * r, "skin": r, "timestep": dt,
            "catch_radius": catch, "n_particles": s.n_particles, "density": material.density, "radius": r,
            "seed": seeds[0], "seed_template": seeds[1], "seed_distribution": seeds[2],
            "fill_radius": fill_radius, "fill_bottom": fill_bottom, "fill_top": fill_top,
            "check_every": 1000, "thermo_every": 2000, "chunk_steps": chunk,
            "lift_chunk_steps": max(1, min(chunk, int(2.0 * r / s.lift_speed / dt))),
            "min_fill_time": 0.2, "max_fill_time": 2.0, "lift_speed": s.lift_speed, "clearance": clearance,
            "min_time": s.min_time, "max_time": s.max_time,
            "ke_threshold": s.n_particles * 0.5 * shape.mass * s.settle_speed ** 2,
        }
        files = {"plate.stl": meshes.to_stl(meshes.disk(plate, 0.0), "plate"),
                 "tube.stl": meshes.to_stl(meshes.frustum(s.cylinder_radius, s.cylinder_radius, 0.0, tube_h), "tube")}
        if shape.context.get("sheets"):
            files["sheets.data"] = _sheets_data(s, material, ctx)
        return ctx, files

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Responses from the final dump; a short fill, an unsettled heap, a heap reaching the
        plate edge, a column that stands and a heap too small or too patchy to read
        (`validity`) fail."""
        m = marks(run_dir)
        if "final" not in m or "column" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        final, column = mark_values(m["final"]), mark_values(m["column"])
        per_particle = 1 if s.flake is None else s.flake.spheres_per_side ** 2   # spheres
        inserted = mark_values(m.get("inserted", ["atoms", "0"]))["atoms"] / per_particle
        if inserted < 0.95 * s.n_particles:
            raise RunFailed("short_insertion", f"inserted {inserted:.0f} of {s.n_particles} "
                            f"{'grains' if s.flake is None else 'flakes'}")
        if final["settled"] < 1:
            raise RunFailed("not_settled", f"kinetic energy still {final['ke']:.3g} J at {final['time']:.2f} s")
        atoms = read_dump(run_dir / "final.dump").atoms
        _check_slumped(atoms, s, column["height"])
        try:
            heap = self.heap(run_dir, s)
        except TooFewGrains as exc:
            raise InvalidReading("heap_grains", f"{exc.count} spheres on the plate, at least {exc.needed} needed") from None
        if heap.truncated:
            raise RunFailed("heap_truncated", f"the heap reaches the plate edge (r98 {heap.r98 * 1e3:.1f} mm); "
                            "use a larger plate_radius")
        check_heap(heap, s.n_sectors)
        return {"angle_of_repose": heap.angle_deg, "angle_spread": heap.angle_std_deg,
                "height_angle": heap.height_angle_deg, "heap_height": heap.height, "r98": heap.r98,
                "runout": runout(heap.r98, s.cylinder_radius), "column_height": column["height"],
                "particles_on_plate": heap.n_particles / per_particle, "settle_time": final["time"] - final["start"]}
