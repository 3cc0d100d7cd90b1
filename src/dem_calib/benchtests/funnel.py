"""Funnel angle of repose: soil poured through a funnel onto a fixed circular plate.

The funnel is a cone frustum above the plate, of the plate's material (`wall`) or its own
(`funnel_wall`: then a third atom type, whose pair with the grains acts in the funnel); the heap that builds on the plate is read
by `responses.angle_of_repose.heap_angle` (free-surface fit in azimuthal sectors). Grains
that roll off the plate fall to a catch floor and are not part of the heap.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import ClassVar, Literal

from pydantic import Field

from ..decks import meshes
from ..materials import rayleigh_time, sphere_mass
from ..responses.angle_of_repose import TooFewGrains, heap_angle
from ..responses.dump import read_dump
from .base import COUNT, DEG, M, S, SHORT_INSERTION, BenchTest, DeckInputs, TestSettings
from .geometry import (MIN_HEAP_DIAMETERS, MIN_ORIFICE_DIAMETERS, PLAUSIBLE_REPOSE_DEG, POURED_PACKING, cone_grains,
                       grains_for_height, heap_estimate, mm)
from .common import (RADIUS_SPREAD, InvalidReading, RunFailed, check_heap, mark_values, marks, size_classes,
                     wall_types)

PACKING_AT_INSERTION = 0.3  # solid fraction insert/pack reaches in the fill region


class Settings(TestSettings):
    """Funnel geometry and run control (m, s). Defaults: a 60 mm plate, ~4,000 grains."""
    template: Literal["funnel"]
    plate_radius: float = Field(default=0.03, gt=0)
    n_particles: int = Field(default=4000, ge=200, le=200_000)
    outlet_radius: float = Field(default=0.010, gt=0)
    funnel_top_radius: float = Field(default=0.035, gt=0)
    funnel_half_angle_deg: float = Field(default=30.0, gt=5, lt=80, description="cone wall from vertical")
    outlet_height: float | None = Field(default=None, gt=0, description="above the plate; default 1.3 plate radii + 5 mm")
    timestep_fraction: float = Field(default=0.3, gt=0, le=0.45, description="of the Rayleigh time")
    settle_speed: float = Field(default=0.005, gt=0, description="mean grain speed counted as settled, m/s")
    min_time: float = Field(default=0.3, gt=0)
    max_time: float = Field(default=6.0, gt=0)
    n_sectors: int = Field(default=8, ge=2, le=36)
    radius_spread: float = RADIUS_SPREAD
    funnel_wall: str | None = Field(default=None, description="the funnel's material (acrylic, say); "
                                    "the plate's (`wall`) when not given")
    KEYLESS_DEFAULTS: ClassVar[dict] = {"radius_spread": 0.0, "funnel_wall": None}


def _outlet_height(s: Settings) -> float:
    return s.outlet_height if s.outlet_height is not None else 1.3 * s.plate_radius + 0.005


class Funnel(BenchTest):
    """Grains drain from a funnel onto a plate; the heap's angle, height and reach."""
    name = "funnel"
    Settings = Settings
    extra_roles = ("funnel_wall",)
    advise_variants = {"plate_radius": (1.5,)}
    responses = {"angle_of_repose": DEG, "angle_spread": DEG, "heap_height": M, "r98": M,
                 "height_angle": DEG, "particles_on_plate": COUNT, "settle_time": S}
    readings = ("angle_of_repose", "heap_height", "r98", "height_angle")
    failures = SHORT_INSERTION | {"not_settled": "the heap still moved at max_time",
                "funnel_jammed": "grains stayed in the funnel"}
    validity = {
        "heap_grains": "at least 200 grains rest on the plate; pour more grains, or use a larger plate",
        "sectors": ("a slope is fitted in at least half of the n_sectors azimuthal sectors; pour more grains or "
                    "set fewer n_sectors"),
    }

    def geometry_warnings(self, s: Settings, material) -> list[tuple[str, str]]:
        """The heap of `n_particles` grains (POURED_PACKING) on the plate, a cone at the
        flattest PLAUSIBLE_REPOSE_DEG: under MIN_HEAP_DIAMETERS high it is a layer with no
        slope to read (too small a plate, or too few grains). (A heap that stops short of
        the plate's edge is a free heap, read as one: the advisor proposes larger plates.)
        An outlet under MIN_ORIFICE_DIAMETERS may jam."""
        r = material.radius
        d, out = 2.0 * r, []
        grain = (4.0 / 3.0) * math.pi * r ** 3 * size_classes(r, s.radius_spread).mean_volume_factor
        bulk = s.n_particles * grain / POURED_PACKING
        flattest, steepest = PLAUSIBLE_REPOSE_DEG
        if 2.0 * s.outlet_radius < MIN_ORIFICE_DIAMETERS * d:
            out.append(("outlet_radius", f"the funnel's {mm(2.0 * s.outlet_radius)} mm outlet is "
                        f"{2.0 * s.outlet_radius / d:.1f} grain diameters wide (grains of {mm(r)} mm radius), under "
                        f"the {MIN_ORIFICE_DIAMETERS:g} a flow needs to run without arches: it may jam "
                        f"(funnel_jammed); use an outlet radius of at least {mm(MIN_ORIFICE_DIAMETERS * r)} mm"))
        low = heap_estimate(bulk, flattest, s.plate_radius, grain, POURED_PACKING)
        if low.height < MIN_HEAP_DIAMETERS * d:
            if low.full:                      # the plate's cone is the heap: a larger plate
                plate = MIN_HEAP_DIAMETERS * d / math.tan(math.radians(flattest))
                out.append(("plate_radius", f"a heap on the {mm(s.plate_radius)} mm plate stands at most "
                            f"{low.height / d:.1f} grain diameters high at a {flattest:g}-degree angle of repose "
                            f"(the plate's cone holds {low.capacity:.0f} of the {s.n_particles} grains of "
                            f"{mm(r)} mm radius), under the {MIN_HEAP_DIAMETERS:g} a slope can be read from: use a "
                            f"plate radius of at least {mm(plate)} mm, with at least "
                            f"{cone_grains(plate, steepest, grain, POURED_PACKING):.0f} grains to cover it"))
            else:
                need = grains_for_height(MIN_HEAP_DIAMETERS * d, flattest, grain, POURED_PACKING)
                out.append(("n_particles", f"{s.n_particles} grains of {mm(r)} mm radius make a heap about "
                            f"{low.height / d:.1f} grain diameters high at a {flattest:g}-degree angle of repose, "
                            f"under the {MIN_HEAP_DIAMETERS:g} a slope can be read from: pour at least {need:.0f} "
                            "grains"))
            return out
        return out

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and mesh files for one funnel run. With a radius spread the timestep
        is the smallest grain's, the margins the largest grain's, and the fill region holds
        the larger mean volume (`common.size_classes`)."""
        material, contact, seeds = inputs.material, inputs.contact(), inputs.seeds
        sizes = size_classes(material.radius, s.radius_spread)
        r_max, r_min = max(sizes.radii), min(sizes.radii)
        if 2.0 * material.radius * 4 > 2.0 * s.outlet_radius:     # mean grains, as for one size
            raise ValueError(f"funnel outlet radius {s.outlet_radius} m is under 4 grain diameters: it would jam")
        dt = s.timestep_fraction * rayleigh_time(r_min, material.density, material.shear_modulus, material.poisson)
        outlet_h = _outlet_height(s)
        cone_h = (s.funnel_top_radius - s.outlet_radius) / math.tan(math.radians(s.funnel_half_angle_deg))
        fill_radius = s.funnel_top_radius - 2.0 * r_max
        fill_bottom = outlet_h + cone_h + 2.0 * r_max
        fill_volume = (s.n_particles * (4.0 / 3.0) * math.pi * material.radius ** 3 * sizes.mean_volume_factor
                       / PACKING_AT_INSERTION)
        # all_in keeps centres one radius inside every face: the region is 2 r_max taller than the packing
        fill_top = fill_bottom + 2.0 * r_max + fill_volume / (math.pi * (fill_radius - r_max) ** 2)
        ctx = contact.context() | wall_types(inputs, ("wall", "funnel_wall")) | sizes.context(seeds[1]) | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_half": 1.8 * max(s.plate_radius, s.funnel_top_radius), "floor_z": -0.02,
            "box_top": fill_top + 4.0 * r_max, "skin": r_max, "timestep": dt,
            "catch_radius": 1.7 * max(s.plate_radius, s.funnel_top_radius),
            "n_particles": s.n_particles, "density": material.density,
            "seed": seeds[0], "seed_distribution": seeds[2],
            "fill_radius": fill_radius, "fill_bottom": fill_bottom, "fill_top": fill_top,
            "check_every": 1000, "thermo_every": 2000, "chunk_steps": max(1, int(0.05 / dt)),
            "min_time": s.min_time, "max_time": s.max_time,
            "ke_threshold": (s.n_particles * 0.5 * sphere_mass(material.radius, material.density)
                             * sizes.mean_volume_factor * s.settle_speed ** 2),
        }
        files = {"plate.stl": meshes.to_stl(meshes.disk(s.plate_radius, 0.0), "plate"),
                 "funnel.stl": meshes.to_stl(meshes.frustum(s.outlet_radius, s.funnel_top_radius,
                                                            outlet_h, outlet_h + cone_h), "funnel")}
        return ctx, files

    def contact_roles(self, s: Settings) -> list[tuple[str, str]]:
        """The grains among themselves, on the plate and in the funnel."""
        return [("material", "material"), ("material", "wall")] + [("material", "funnel_wall")] * bool(s.funnel_wall)

    def heap(self, run_dir: Path, s: Settings):
        """The heap readings (HeapAngle) of a finished run, for the parser and the report."""
        atoms = read_dump(run_dir / "final.dump").atoms
        return heap_angle(atoms.x.to_numpy(), atoms.y.to_numpy(), atoms.z.to_numpy(),
                          atoms.radius.to_numpy(), base_z=0.0, base_radius=s.plate_radius,
                          n_sectors=s.n_sectors, axis=(0.0, 0.0))

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Responses from the final dump; a jammed, unsettled or short-filled run fails, and
        so does a heap too small or too patchy to read (`validity`)."""
        m = marks(run_dir)
        if "final" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        final = mark_values(m["final"])
        inserted = mark_values(m.get("inserted", ["atoms", "0"]))["atoms"]
        if inserted < 0.95 * s.n_particles:
            raise RunFailed("short_insertion", f"inserted {inserted:.0f} of {s.n_particles} grains")
        if final["settled"] < 1:
            raise RunFailed("not_settled", f"kinetic energy still {final['ke']:.3g} J at {final['time']:.2f} s")
        atoms = read_dump(run_dir / "final.dump").atoms
        in_funnel = int((atoms.z > _outlet_height(s)).sum())
        if in_funnel > 0.02 * len(atoms):
            raise RunFailed("funnel_jammed", f"{in_funnel} grains still in the funnel")
        try:
            heap = self.heap(run_dir, s)
        except TooFewGrains as exc:
            raise InvalidReading("heap_grains", f"{exc.count} grains on the plate, at least {exc.needed} needed") from None
        check_heap(heap, s.n_sectors)
        return {"angle_of_repose": heap.angle_deg, "angle_spread": heap.angle_std_deg,
                "heap_height": heap.height, "r98": heap.r98, "height_angle": heap.height_angle_deg,
                "particles_on_plate": float(heap.n_particles), "settle_time": final["time"]}
