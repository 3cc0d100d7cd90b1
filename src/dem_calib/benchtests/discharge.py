"""Silo discharge: mass flow rate through a circular orifice and poured bulk density.

Grains are packed into a vertical tube (`silo_radius`, mesh) standing on a flat floor (an
annulus mesh of the wall material) whose central orifice (`orifice_diameter`) is closed by
a gate, a disk mesh edge to edge with the floor. The bed settles; the gate then drops away
at `gate_speed` (`fix move/mesh linear`, faster than free fall can follow) and the grains
drain. The deck samples the mass that has left the silo (every `sample_time`, `fix
ave/time`) and deletes grains that have fallen below the floor; the run ends when the
flow has stalled (under `stall_rate` of the bed's mass per second for 0.1 s), the silo
is empty or at `max_time` after opening.

- `bulk_density` (kg/m3) and `solid_fraction`: the settled bed's grains (by centre) in a
  measuring cylinder two grain diameters clear of the silo wall, the floor and the bed's
  top, over its volume: the material's poured packing, free of the wall's loose layer;
  `bed_height` (m): the mean over square columns (two grain diameters wide) of the highest
  grain top in each; `fill_density` (kg/m3): the whole bed's mass over the silo's
  cross-section times that height (a container's bulk density, wall layer and rough top
  included: about 10 % under `bulk_density` in a 40 mm silo);
- `mass_flow_rate` (kg/s): the slope of a straight-line fit of the discharged mass against
  time between 20 % and 80 % of the finally discharged mass (the steady part: the start-up
  and the slowing tail, as the bed drops to the dead zones of a flat floor, are left out);
  `flow_rate_spread` (kg/s): the standard deviation of the slopes of four equal time
  slices of that window (how steady the flow was);
- `discharged_fraction`: the mass that left over the settled mass (a flat floor keeps the
  dead zones beside the orifice); `discharge_time` (s): from opening to 95 % of the
  finally discharged mass.

The orifice must be wide enough not to arch: the default is 8 grain diameters (at 7 the
reference soil, rolling friction 0.44, arched after 4 % of a 3,000-grain bed), and under 4
is refused. A flow that stalls before `min_discharged_fraction` has left fails as
`jammed`; one still running at `max_time`, as `still_flowing`. Compare flow rates with
Beverloo's law W = C rho_b sqrt(g) (D - k d)^(5/2) (`beverloo_rate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from ..decks import meshes
from ..materials import rayleigh_time, sphere_mass
from ..responses.dump import read_dump
from .base import KG_M3, KG_S, M, ONE, S, SHORT_INSERTION, BenchTest, DeckInputs, TestSettings
from .common import RADIUS_SPREAD, InvalidReading, RunFailed, mark_values, marks, read_samples, size_classes
from .geometry import MIN_ORIFICE_DIAMETERS, POURED_PACKING, mm

PACKING_AT_INSERTION = 0.3   # solid fraction insert/pack reaches in the fill region
FIT_WINDOW = (0.2, 0.8)      # of the finally discharged mass: the steady part of the flow
DISCHARGED_AT_END = 0.95     # discharge_time: until this fraction of the final discharged mass
MIN_WINDOW_SAMPLES = 8       # samples of the discharged mass in the fit window
#: the rates of the fit window's four quarters spread (flow_rate_spread) by at most this
#: fraction of the window's rate. Real runs: 12-24 % (12, 16 and 24 mm orifices, soil-soil
#: mu 0.3-0.9; the last quarter slowest, as the bed drops to the flat floor's dead zones);
#: a flow held for 0.2 s by an arch halfway through its window: 59 %
STEADY_SPREAD = 0.4


class Settings(TestSettings):
    """Silo, orifice, fill and run control (m, s). Defaults: a 40 mm silo, a 16 mm orifice
    (8 diameters of 1 mm-radius grains), 3,000 grains (a bed about 20 mm deep)."""
    template: Literal["discharge"]
    silo_radius: float = Field(default=0.020, gt=0, description="inner radius of the silo, m")
    orifice_diameter: float = Field(default=0.016, gt=0, description="m")
    n_particles: int = Field(default=3000, ge=200, le=200_000)
    timestep_fraction: float = Field(default=0.3, gt=0, le=0.45, description="of the Rayleigh time")
    settle_speed: float = Field(default=0.005, gt=0, description="mean grain speed counted as settled, m/s")
    min_fill_time: float = Field(default=0.2, gt=0, description="s")
    max_fill_time: float = Field(default=2.0, gt=0, description="s")
    gate_speed: float = Field(default=1.0, gt=0.2, le=10.0, description="m/s; the gate drops faster than the grains fall")
    sample_time: float = Field(default=0.005, gt=0, description="between samples of the discharged mass, s")
    min_flow_time: float = Field(default=0.2, gt=0, description="after opening, before a stall counts, s")
    max_time: float = Field(default=5.0, gt=0, description="after opening, s")
    stall_rate: float = Field(default=0.05, gt=0, lt=1, description=(
        "fraction of the settled mass per second under which the flow counts as stopped (0.1 s in a row)"))
    min_discharged_fraction: float = Field(default=0.5, gt=0, lt=1, description="less is a jam")
    radius_spread: float = RADIUS_SPREAD

    @model_validator(mode="after")
    def _orifice_inside_silo(self):
        if self.orifice_diameter >= 2.0 * self.silo_radius:
            raise ValueError(f"orifice diameter {self.orifice_diameter} m must be under the silo's {2 * self.silo_radius} m")
        return self


@dataclass(frozen=True)
class Flow:
    """The steady discharge: rate (kg/s) and its spread over four slices of the fit
    window, the window (s, from opening) and the discharge time (s)."""
    rate: float
    spread: float
    window: tuple[float, float]
    discharge_time: float


class NoFlowWindow(ValueError):
    """A discharge curve with too few samples in its fit window for a flow rate."""


def flow_rate(t: np.ndarray, mass: np.ndarray, window: tuple[float, float] = FIT_WINDOW) -> Flow:
    """Straight-line fit of discharged `mass` (kg) against `t` (s) between window[0] and
    window[1] of the final discharged mass; NoFlowWindow (a ValueError) when the window
    holds under MIN_WINDOW_SAMPLES samples."""
    t, mass = np.asarray(t, dtype=float), np.asarray(mass, dtype=float)
    final = float(mass[-1])
    inside = (mass >= window[0] * final) & (mass <= window[1] * final)
    if final <= 0 or inside.sum() < MIN_WINDOW_SAMPLES:
        raise NoFlowWindow(f"{int(inside.sum())} samples between {window[0]:.0%} and {window[1]:.0%} "
                           f"of the discharged mass, at least {MIN_WINDOW_SAMPLES} needed: too few for a flow rate")
    tw, mw = t[inside], mass[inside]
    rate = float(np.polyfit(tw, mw, 1)[0])
    edges = np.linspace(tw[0], tw[-1], 5)
    slices = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (tw >= lo) & (tw <= hi)
        if sel.sum() >= 2:
            slices.append(np.polyfit(tw[sel], mw[sel], 1)[0])
    spread = float(np.std(slices, ddof=1)) if len(slices) >= 2 else float("nan")
    end = float(t[np.argmax(mass >= DISCHARGED_AT_END * final)])
    return Flow(rate, spread, (float(tw[0]), float(tw[-1])), end)


def bed_height(x, y, top, silo_radius: float, cell: float) -> float:
    """Mean over square columns of side `cell` (centres inside the silo less half a cell)
    of the highest grain top (`top`: z + radius) in each: the settled bed's height (m)."""
    x, y, top = (np.asarray(a, dtype=float) for a in (x, y, top))
    n = int(math.ceil(silo_radius / cell))
    centres = (np.arange(-n, n) + 0.5) * cell
    highest = []
    ix = np.floor(x / cell).astype(int) + n
    iy = np.floor(y / cell).astype(int) + n
    for i, cx in enumerate(centres):
        for j, cy in enumerate(centres):
            if math.hypot(cx, cy) > silo_radius - 0.5 * cell:
                continue
            sel = (ix == i) & (iy == j)
            if sel.any():
                highest.append(top[sel].max())
    if not highest:
        raise ValueError("no grain in the silo's columns")
    return float(np.mean(highest))


def measured_packing(atoms, silo_radius: float, height: float, clearance: float) -> tuple[float, float]:
    """(mass per volume kg/m3, solid fraction) of the grains whose centres lie in the
    cylinder `clearance` inside the silo wall, above the floor and below the bed top
    `height`; ValueError when the bed is too shallow for it."""
    z_lo, z_hi, r_in = clearance, height - clearance, silo_radius - clearance
    if z_hi - z_lo < clearance or r_in <= 0:
        raise ValueError(f"a bed {height * 1e3:.1f} mm deep leaves no measuring region {clearance * 1e3:.1f} mm clear")
    inside = ((np.hypot(atoms.x, atoms.y) < r_in) & (atoms.z > z_lo) & (atoms.z < z_hi)).to_numpy()
    volume = math.pi * r_in ** 2 * (z_hi - z_lo)
    rad = atoms.radius.to_numpy()[inside]
    mass = float(atoms["mass"].to_numpy()[inside].sum())
    return mass / volume, float((4.0 / 3.0 * math.pi * rad ** 3).sum()) / volume


def beverloo_rate(bulk_density: float, orifice_diameter: float, grain_diameter: float,
                  c: float = 0.58, k: float = 1.5, g: float = 9.81) -> float:
    """Beverloo's mass flow rate W = C rho_b sqrt(g) (D - k d)^(5/2), kg/s."""
    return c * bulk_density * math.sqrt(g) * max(orifice_diameter - k * grain_diameter, 0.0) ** 2.5


class Discharge(BenchTest):
    """A settled bed drains from a flat-bottomed silo through a central orifice."""
    name = "discharge"
    advise_library = "pair"
    Settings = Settings
    advise_variants = {"orifice_diameter": (0.75, 1.5)}
    responses = {"mass_flow_rate": KG_S, "flow_rate_spread": KG_S, "bulk_density": KG_M3,
                 "solid_fraction": ONE, "fill_density": KG_M3, "bed_height": M, "discharged_fraction": ONE,
                 "discharge_time": S}
    readings = ("mass_flow_rate", "bulk_density", "fill_density", "discharge_time")
    failures = SHORT_INSERTION | {"not_settled": "the bed still moved at max_fill_time",
                "jammed": "the flow stopped before min_discharged_fraction of the mass had left",
                "still_flowing": "grains still flowed at max_time",
                "shallow_bed": "the settled bed is too shallow for the bulk density's measuring region"}
    validity = {"steady_flow": (f"the flow has a steady window: at least {MIN_WINDOW_SAMPLES} samples between "
                                f"{FIT_WINDOW[0]:.0%} and {FIT_WINDOW[1]:.0%} of the discharged mass, the rates of its "
                                f"four quarters spread by at most {STEADY_SPREAD:.0%} of its rate; shorten "
                                "sample_time, or widen the orifice if the flow stalls in the window")}

    def geometry_warnings(self, s: Settings, material) -> list[tuple[str, str]]:
        """An orifice under MIN_ORIFICE_DIAMETERS grain diameters jams; at Beverloo's rate
        (`beverloo_rate`, the bed at POURED_PACKING) a bed that drains its fit window in
        under MIN_WINDOW_SAMPLES samples has no steady window (`steady_flow`), and one that
        takes longer than max_time to drain is still flowing at it."""
        r, out = material.radius, []
        d = 2.0 * r
        if s.orifice_diameter < MIN_ORIFICE_DIAMETERS * d:
            out.append(("orifice_diameter", f"the {mm(s.orifice_diameter)} mm orifice is "
                        f"{s.orifice_diameter / d:.1f} grain diameters wide (grains of {mm(r)} mm radius), under the "
                        f"{MIN_ORIFICE_DIAMETERS:g} a flow needs to run without arches: it may jam (jammed); use an "
                        f"orifice of at least {mm(MIN_ORIFICE_DIAMETERS * d)} mm"))
        rate = beverloo_rate(material.density * POURED_PACKING, s.orifice_diameter, d)
        if rate <= 0:
            return out
        mass = s.n_particles * sphere_mass(r, material.density) * size_classes(r, s.radius_spread).mean_volume_factor
        window = (FIT_WINDOW[1] - FIT_WINDOW[0]) * mass / rate
        if window / s.sample_time < MIN_WINDOW_SAMPLES:
            out.append(("sample_time", f"at Beverloo's {rate * 1e3:.3g} g/s the {mass * 1e3:.3g} g bed drains its fit "
                        f"window ({FIT_WINDOW[0]:.0%} to {FIT_WINDOW[1]:.0%} of its mass) in about {window:.3g} s, "
                        f"{window / s.sample_time:.1f} samples of {s.sample_time:g} s, under the {MIN_WINDOW_SAMPLES} "
                        f"a flow rate is fitted to: set sample_time to at most "
                        f"{window / MIN_WINDOW_SAMPLES:.2g} s, or pour more grains"))
        if mass / rate > s.max_time:
            out.append(("max_time", f"at Beverloo's {rate * 1e3:.3g} g/s the {mass * 1e3:.3g} g bed takes about "
                        f"{mass / rate:.3g} s to drain, over max_time ({s.max_time:g} s): the run would end still "
                        f"flowing (still_flowing); raise max_time well above {mass / rate:.2g} s"))
        return out

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and mesh files for one discharge run."""
        material, contact, seeds = inputs.material, inputs.contact(), inputs.seeds
        r = material.radius
        sizes = size_classes(r, s.radius_spread)
        r_max, r_min = max(sizes.radii), min(sizes.radii)
        if s.orifice_diameter < 4.0 * 2.0 * r:
            raise ValueError(f"orifice diameter {s.orifice_diameter} m is under 4 grain diameters: it would jam")
        if s.silo_radius - s.orifice_diameter / 2.0 < 2.0 * r:
            raise ValueError(f"the floor beside the {s.orifice_diameter} m orifice is under a grain diameter wide")
        densest_bed = s.n_particles * (4.0 / 3.0) * math.pi * r ** 3 * sizes.mean_volume_factor / (
            0.64 * math.pi * s.silo_radius ** 2)
        if densest_bed < 6.0 * 2.0 * r:
            raise ValueError(f"{s.n_particles} grains make a bed under 6 grain diameters deep in the silo: "
                             "too shallow to measure its bulk density")
        dt = s.timestep_fraction * rayleigh_time(r_min, material.density, material.shear_modulus, material.poisson)
        fill_radius = s.silo_radius - r               # all_in keeps centres a further r_max inside
        fill_bottom = r_max                           # the gate and floor stay clear of new grains
        fill_volume = s.n_particles * (4.0 / 3.0) * math.pi * r ** 3 * sizes.mean_volume_factor / PACKING_AT_INSERTION
        fill_top = fill_bottom + 2.0 * r_max + fill_volume / (math.pi * (fill_radius - r_max) ** 2)
        tube_h = fill_top + 2.0 * r
        gate_drop = 0.05
        floor_z = -gate_drop - 0.015
        grain_mass = sphere_mass(r, material.density) * sizes.mean_volume_factor
        chunk = max(1, int(0.05 / dt))
        ctx = contact.context() | sizes.context(seeds[1]) | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_half": s.silo_radius + 4.0 * r, "floor_z": floor_z, "box_top": tube_h + 4.0 * r,
            "skin": r_max, "timestep": dt,
            "n_particles": s.n_particles, "density": material.density,
            "seed": seeds[0], "seed_distribution": seeds[2],
            "fill_radius": fill_radius, "fill_bottom": fill_bottom, "fill_top": fill_top,
            "check_every": 1000, "thermo_every": 2000, "chunk_steps": chunk,
            "min_fill_time": s.min_fill_time, "max_fill_time": s.max_fill_time,
            "ke_threshold": s.n_particles * 0.5 * grain_mass * s.settle_speed ** 2,
            "delete_z": -5.0 * r,
            "gate_drop": gate_drop, "gate_speed": s.gate_speed,
            "gate_steps": max(1, int(round(gate_drop / s.gate_speed / dt))),
            "sample_steps": max(1, int(round(s.sample_time / dt))),
            # a chunk of 0.02 s: a grain falls about 10 mm in it, far above the dropped gate
            "flow_chunk_steps": max(1, int(round(0.02 / dt))), "stall_chunks": 5,
            # a chunk adding under stall_rate x 0.02 s of the bed's mass (or half a grain) is stalled
            "stall_fraction": max(s.stall_rate * 0.02, 0.5 * grain_mass / (s.n_particles * grain_mass)),
            "min_flow_time": s.min_flow_time, "max_time": s.max_time,
        }
        orifice_r = s.orifice_diameter / 2.0
        files = {"floor.stl": meshes.to_stl(meshes.annulus(orifice_r, s.silo_radius + 2.0 * r, 0.0), "floor"),
                 "tube.stl": meshes.to_stl(meshes.frustum(s.silo_radius, s.silo_radius, 0.0, tube_h), "tube"),
                 "gate.stl": meshes.to_stl(meshes.disk(orifice_r, 0.0), "gate")}
        return ctx, files

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Responses from the settled dump and the discharge curve; a short fill, an
        unsettled bed, a jam, a flow still running at max_time and one with no steady
        window (`steady_flow`) fail."""
        run_dir = Path(run_dir)
        m = marks(run_dir)
        if "final" not in m or "settled" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        try:
            final, settled = mark_values(m["final"]), mark_values(m["settled"])
            inserted = mark_values(m.get("inserted", ["atoms", "0"]))["atoms"]
            missing = ({"stopped", "discharged", "time", "open"} - set(final)) | (
                {"filled", "mass", "ke", "time"} - set(settled))
            if missing:
                raise KeyError(", ".join(sorted(missing)))
        except (KeyError, ValueError) as exc:
            raise RunFailed("missing_output", f"a DEMCALIB line is short or garbled: {exc}") from None
        if inserted < 0.95 * s.n_particles:
            raise RunFailed("short_insertion", f"inserted {inserted:.0f} of {s.n_particles} grains")
        if settled["filled"] < 1:
            raise RunFailed("not_settled", f"kinetic energy still {settled['ke']:.3g} J at {settled['time']:.2f} s")
        try:
            atoms = read_dump(run_dir / "settled.dump").atoms
        except (OSError, ValueError) as exc:
            raise RunFailed("missing_output", f"settled.dump: {exc}") from None
        try:
            samples = read_samples(run_dir, "discharge.txt", 2)
        except ValueError as exc:                    # a line cut short by a crash
            raise RunFailed("missing_output", f"discharge.txt: {exc}") from None
        t, mass = samples[:, 0], samples[:, 1]
        total = settled["mass"]
        fraction = final["discharged"] / total
        if final["stopped"] < 1:
            raise RunFailed("still_flowing", f"{fraction:.0%} discharged and still flowing at "
                            f"{final['time'] - final['open']:.2f} s after opening; raise max_time")
        if fraction < s.min_discharged_fraction:
            raise RunFailed("jammed", f"the flow stopped with {fraction:.0%} of the mass discharged")
        try:
            flow = flow_rate(t, mass)
        except NoFlowWindow as exc:
            raise InvalidReading("steady_flow", str(exc)) from None
        if not flow.spread <= STEADY_SPREAD * flow.rate:
            raise InvalidReading("steady_flow", f"the rates of the window's quarters spread by {flow.spread:.3g} kg/s, "
                                 f"{flow.spread / flow.rate:.0%} of its {flow.rate:.3g} kg/s, at most "
                                 f"{STEADY_SPREAD:.0%} allowed")
        rad = atoms.radius.to_numpy()
        r = float(rad.max()) / (1.0 + s.radius_spread)      # the material's radius: the largest is r(1+s)
        height = bed_height(atoms.x, atoms.y, atoms.z + atoms.radius, s.silo_radius, 4.0 * r)
        try:
            bulk, solid = measured_packing(atoms, s.silo_radius, height, 4.0 * r)
        except ValueError as exc:
            raise RunFailed("shallow_bed", str(exc)) from None
        return {"mass_flow_rate": flow.rate, "flow_rate_spread": flow.spread, "bulk_density": bulk,
                "solid_fraction": solid,
                "fill_density": float(atoms["mass"].sum()) / (math.pi * s.silo_radius ** 2 * height),
                "bed_height": height, "discharged_fraction": fraction, "discharge_time": flow.discharge_time}
