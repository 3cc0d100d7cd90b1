"""Rotating drum: the dynamic angle of repose of a bed rolling in a slowly turning drum.

A horizontal drum (axis along y through the origin, inner radius `drum_radius`, length
`drum_length`) is filled to `fill_fraction` of its volume: grains are packed loosely into
the whole drum (`insert/pack`), fall and settle into a bed. The drum mesh then turns at
`rpm` (`fix move/mesh rotate`, axis +y, so the bed climbs the -x side). After
`revolutions` of transient, `frames` snapshots are dumped over `measure_revolutions`; in
each the free surface of the x-z cross-section is fitted (`surface_line`: the top-most
grains in bins along the surface over its middle part, a straight line), and:

- `dynamic_angle`, `dynamic_angle_spread` (degrees): mean and standard deviation over the
  frames of the free surface's angle to the horizontal;
- `fill_fraction_actual`: the bed's cross-section (below the fitted surface) over the drum's;
- `wall_speed_ratio`: the median speed of grains touching the drum wall over the wall's;
- `frames`, `particles` (counts).

`ends: periodic` makes the box periodic along the axis (no end walls: an infinitely long
drum); `walled` closes it with two flat end caps that turn with the drum (every mesh in
one `wall/gran`), of the wall material or their own (`cap_wall`, glass say: a third atom
type). The default rolling regime is slow: Froude number
omega^2 R / g = 1.0e-2 at 15 rpm in a 40 mm drum.

Failures: a short fill, a bed still moving when the drum starts (`not_settled`), grains
outside the drum (`grains_lost`) and a bed that slides on the wall as a block instead of
turning with it (`bed_slides`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from ..decks import meshes
from ..materials import rayleigh_time, sphere_mass
from ..responses.dump import read_dump
from .base import COUNT, DEG, ONE, SHORT_INSERTION, BenchTest, DeckInputs, TestSettings
from .common import RADIUS_SPREAD, InvalidReading, RunFailed, mark_values, marks, size_classes, wall_types
from .geometry import mm

PACKING_SETTLED = 0.5     # bulk solid fraction of the rolling bed (measured: see README)
MAX_INSERTION_PACKING = 0.3   # insert/pack fills the whole drum; above this it places fewer
SEGMENTS = 96             # facets around the drum
SLIDING = 0.5             # wall grains slower than this fraction of the wall: the bed slides
#: the bed's kinetic energy when the frames start and when they end agree within this
#: factor in steady rolling: 0.88-1.26 in real runs at 15 rpm (periodic and walled, mu_r
#: 0.05 and 0.4), 4.2 after a transient of 0.05 revolutions (the bed still turning with
#: the drum, its surface rising 9 degrees a frame before its first avalanche)
STEADY_KE = 2.0
#: a bed under this fraction of the drum is a thin crescent that slips on the wall as a
#: block more than it rolls (the slipping regime of low fills, Mellmann 2001)
MIN_FILL = 0.2
#: in a drum under this many grain diameters across, the bed's few grains of depth and the
#: wall's curvature set the dynamic angle along with the contacts (the size effect fades above)
MIN_DRUM_DIAMETERS = 30.0


class Settings(TestSettings):
    """Drum, fill, rotation and run control (m, rpm, s). Defaults: a 40 mm drum 8 mm long,
    periodic along its axis, 35 % full (1,680 grains of 1 mm), at 15 rpm."""
    template: Literal["drum"]
    drum_radius: float = Field(default=0.04, gt=0, description="inner radius, m")
    drum_length: float = Field(default=0.008, gt=0, description="along the axis, m")
    ends: Literal["periodic", "walled"] = Field(default="periodic", description="periodic axis or end caps")
    fill_fraction: float = Field(default=0.35, gt=0.05, le=0.5, description="bed volume over drum volume")
    rpm: float = Field(default=15.0, gt=0, le=60.0, description="revolutions per minute")
    timestep_fraction: float = Field(default=0.3, gt=0, le=0.45, description="of the Rayleigh time")
    settle_speed: float = Field(default=0.005, gt=0, description="mean grain speed counted as settled, m/s")
    min_settle_time: float = Field(default=0.3, gt=0, description="s")
    max_settle_time: float = Field(default=2.0, gt=0, description="s")
    revolutions: float = Field(default=0.25, ge=0.05, le=5.0, description="of transient before measuring")
    measure_revolutions: float = Field(default=0.25, gt=0, le=5.0, description="over which the frames are taken")
    frames: int = Field(default=10, ge=2, le=200)
    fit_fraction: float = Field(default=0.6, gt=0.2, le=0.9, description="middle part of the surface chord fitted")
    radius_spread: float = RADIUS_SPREAD
    cap_wall: str | None = Field(default=None, description="the end caps' material (glass, say; `walled` "
                                 "only); the drum's (`wall`) when not given")
    KEYLESS_DEFAULTS: ClassVar[dict] = {"cap_wall": None}

    @model_validator(mode="after")
    def _times(self):
        if self.max_settle_time < self.min_settle_time:
            raise ValueError("max_settle_time is under min_settle_time")
        return self


@dataclass(frozen=True)
class Fill:
    """The fill of a drum: grains, the solid fraction insertion needs, one grain's mass."""
    n_particles: int
    insertion_packing: float
    grain_mass: float


def fill(s: Settings, material) -> Fill:
    """Grains for `fill_fraction` of the drum at PACKING_SETTLED; ValueError if the drum is
    under 8 grain diameters across or insertion cannot place them."""
    r = material.radius
    sizes = size_classes(r, s.radius_spread)
    if s.drum_radius < 8.0 * 2.0 * r:
        raise ValueError(f"drum radius {s.drum_radius} m is under 8 grain diameters")
    if s.drum_length < 3.0 * 2.0 * r * (1.0 + s.radius_spread):
        raise ValueError(f"drum length {s.drum_length} m is under 3 grain diameters")
    grain = (4.0 / 3.0) * math.pi * r ** 3 * sizes.mean_volume_factor
    drum = math.pi * s.drum_radius ** 2 * s.drum_length
    n = int(round(s.fill_fraction * drum * PACKING_SETTLED / grain))
    fill_radius = s.drum_radius - 2.0 * r * (1.0 + s.radius_spread)
    packing = n * grain / (math.pi * fill_radius ** 2 * s.drum_length)
    if packing > MAX_INSERTION_PACKING:
        raise ValueError(f"{n} grains fill {packing:.2f} of the drum at insertion (at most {MAX_INSERTION_PACKING})")
    return Fill(n, packing, sphere_mass(r, material.density) * sizes.mean_volume_factor)


def period(rpm: float) -> float:
    """One revolution, s."""
    return 60.0 / rpm


def _to_y_axis(tris: np.ndarray) -> np.ndarray:
    """A mesh built around the z axis turned onto the y axis: (x, y, z) -> (x, z, -y)."""
    return np.stack([tris[..., 0], tris[..., 2], -tris[..., 1]], axis=-1)


def drum_meshes(s: Settings) -> dict[str, str]:
    """The drum's lateral surface (y from 0 to the length) and, walled, its two end caps."""
    out = {"drum.stl": meshes.to_stl(_to_y_axis(meshes.frustum(s.drum_radius, s.drum_radius, 0.0,
                                                                 s.drum_length, SEGMENTS)), "drum")}
    if s.ends == "walled":
        for name, y in (("cap0", 0.0), ("cap1", s.drum_length)):
            out[f"{name}.stl"] = meshes.to_stl(_to_y_axis(meshes.disk(s.drum_radius, y, SEGMENTS)), name)
    return out


@dataclass(frozen=True)
class Surface:
    """A fitted free surface: its angle to the horizontal (deg), its distance from the drum
    axis (m, the bed below it), the bed's fraction of the cross-section below it and the
    number of bins fitted."""
    angle_deg: float
    distance: float
    fill_fraction: float
    bins: int


def _segment_fraction(distance: float, radius: float) -> float:
    """Area of the circle's segment beyond a chord at `distance` from the centre, over the circle's."""
    d = min(max(distance / radius, -1.0), 1.0)
    theta = 2.0 * math.acos(d)
    return (theta - math.sin(theta)) / (2.0 * math.pi)


def surface_line(x, z, radius, drum_radius: float, fit_fraction: float = 0.6,
                 bin_width: float | None = None) -> Surface:
    """The straight free surface of a bed in a drum's cross-section (x, z about the axis).

    The bed's centroid gives a first surface direction (normal to the axis-to-centroid line);
    along that direction the grains are binned (bins two mean grain diameters wide) over the
    middle `fit_fraction` of the bed's extent, the top of each bin (median of its three
    highest grain tops) is fitted by a line, and the frame is turned onto the fit once more.
    """
    x, z, rad = (np.asarray(a, dtype=float) for a in (x, z, radius))
    if len(x) < 20:
        raise ValueError("too few grains for a surface")
    width = bin_width if bin_width is not None else 4.0 * float(np.mean(rad))
    cx, cz = float(np.mean(x)), float(np.mean(z))
    up = -np.array([cx, cz]) / math.hypot(cx, cz)       # from the bed towards the axis
    for _ in range(3):
        t = np.array([up[1], -up[0]])                   # along the surface
        u, v = x * t[0] + z * t[1], x * up[0] + z * up[1]
        lo, hi = np.quantile(u, [0.005, 0.995])
        mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo) * fit_fraction
        edges = np.arange(mid - half, mid + half + 1e-12, width)
        centres, tops = [], []
        for a, b in zip(edges[:-1], edges[1:]):
            inside = (u >= a) & (u < b)
            if inside.sum() >= 3:
                top = np.sort(v[inside] + rad[inside])[-3:]
                centres.append(0.5 * (a + b))
                tops.append(float(np.median(top)))
        if len(centres) < 3:
            raise ValueError("too few surface bins for a line")
        slope, level = np.polyfit(centres, tops, 1)
        direction = t + slope * up
        direction /= np.linalg.norm(direction)
        up = np.array([-direction[1], direction[0]])
        if up @ np.array([cx, cz]) > 0:
            up = -up
    # the fitted line in the last frame: v = level + slope u; its distance from the axis
    distance = -level / math.sqrt(1.0 + slope ** 2)
    angle = math.degrees(math.atan2(abs(direction[1]), abs(direction[0])))
    return Surface(angle, distance, _segment_fraction(distance, drum_radius), len(centres))


def _frame_paths(run_dir: Path, frames: int) -> list[Path]:
    return [run_dir / f"frame{i}.dump" for i in range(1, frames + 1)]


class Drum(BenchTest):
    """A bed rolls in a turning drum; the dynamic angle of its free surface."""
    name = "drum"
    advise_library = "pair"
    Settings = Settings
    extra_roles = ("cap_wall",)
    advise_variants = {"rpm": (3.0,)}
    responses = {"dynamic_angle": DEG, "dynamic_angle_spread": DEG, "fill_fraction_actual": ONE,
                 "wall_speed_ratio": ONE, "frames": COUNT, "particles": COUNT}
    readings = ("dynamic_angle",)
    failures = SHORT_INSERTION | {"not_settled": "the bed still moved when the drum was to start",
                "grains_lost": "grains left the drum or the simulation box",
                "bed_slides": "the bed slides on the drum wall as a block instead of turning with it"}
    validity = {"steady": (f"the bed rolls steadily through the frames (its kinetic energy when they start and "
                           f"when they end within a factor {STEADY_KE:g}); raise revolutions, the transient "
                           "before the frames")}

    def geometry_warnings(self, s: Settings, material) -> list[tuple[str, str]]:
        """A fill under MIN_FILL (the schema refuses one over half the drum) and a drum
        under MIN_DRUM_DIAMETERS grain diameters across."""
        d, out = 2.0 * material.radius, []
        if s.fill_fraction < MIN_FILL:
            try:
                grains = f" ({fill(s, material).n_particles} grains)"
            except ValueError:                  # a drum the deck refuses: build says why
                grains = ""
            out.append(("fill_fraction", f"the bed fills {s.fill_fraction:.0%} of the drum{grains}, under the "
                        f"{MIN_FILL:.0%} below which a bed slips on the wall as a block rather than rolling: set "
                        f"fill_fraction between {MIN_FILL:g} and 0.5"))
        if 2.0 * s.drum_radius < MIN_DRUM_DIAMETERS * d:
            out.append(("drum_radius", f"the {mm(2.0 * s.drum_radius)} mm drum is {2.0 * s.drum_radius / d:.0f} grain "
                        f"diameters across (grains of {mm(material.radius)} mm radius), under the "
                        f"{MIN_DRUM_DIAMETERS:g} above which its size no longer sets the dynamic angle: use a drum "
                        f"radius of at least {mm(MIN_DRUM_DIAMETERS * d / 2.0)} mm"))
        return out

    def contact_roles(self, s: Settings) -> list[tuple[str, str]]:
        """The grains among themselves, on the drum and on its end caps."""
        return [("material", "material"), ("material", "wall")] + [("material", "cap_wall")] * bool(s.cap_wall)

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and mesh files for one drum run."""
        material, contact, seeds = inputs.material, inputs.contact(), inputs.seeds
        r = material.radius
        sizes = size_classes(r, s.radius_spread)
        f = fill(s, material)
        dt = s.timestep_fraction * rayleigh_time(min(sizes.radii), material.density, material.shear_modulus,
                                                 material.poisson)
        T = period(s.rpm)
        frame_steps = max(1, int(round(s.measure_revolutions * T / s.frames / dt)))
        r_max = max(sizes.radii)
        half = s.drum_radius + 6.0 * r_max
        walled = s.ends == "walled"
        if s.cap_wall and not walled:
            raise ValueError("cap_wall is the material of the end caps: set ends: walled, or leave it out")
        ctx = contact.context() | wall_types(inputs, ("wall", "cap_wall")) | sizes.context(seeds[1]) | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce, "walled": walled,
            "box_half": half, "y_lo": -4.0 * r_max if walled else 0.0,
            "y_hi": s.drum_length + 4.0 * r_max if walled else s.drum_length,
            "skin": r, "timestep": dt, "n_particles": f.n_particles, "density": material.density,
            "seed": seeds[0], "seed_distribution": seeds[2],
            "fill_radius": s.drum_radius - 2.0 * r_max, "length": s.drum_length,
            "check_every": 1000, "thermo_every": 2000, "chunk_steps": max(1, int(0.02 / dt)),
            "min_settle_time": s.min_settle_time, "max_settle_time": s.max_settle_time,
            "ke_threshold": f.n_particles * 0.5 * f.grain_mass * s.settle_speed ** 2,
            "period": T, "transient_steps": max(1, int(round(s.revolutions * T / dt))),
            "frames": s.frames, "frame_steps": frame_steps,
        }
        return ctx, drum_meshes(s)

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Responses from the frames; a short fill, an unsettled bed, lost grains, a
        sliding bed and a bed not yet rolling steadily (`steady`) fail."""
        run_dir = Path(run_dir)
        m = marks(run_dir)
        if "final" not in m or "settled" not in m or "inserted" not in m or "transient" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        paths = _frame_paths(run_dir, s.frames)
        missing = [p.name for p in paths if not p.exists()]
        if missing:
            raise RunFailed("missing_output", f"no {missing[0]}")
        inserted = mark_values(m["inserted"])["atoms"]
        wanted = mark_values(m["inserted"]).get("wanted", inserted)
        if inserted < 0.95 * wanted:
            raise RunFailed("short_insertion", f"inserted {inserted:.0f} of {wanted:.0f} grains")
        settled = mark_values(m["settled"])
        if settled["settled"] < 1:
            raise RunFailed("not_settled", f"kinetic energy still {settled['ke']:.3g} J at {settled['time']:.2f} s")
        final = mark_values(m["final"])
        if final["atoms"] < inserted:
            raise RunFailed("grains_lost", f"{inserted - final['atoms']:.0f} grains left the box")
        ke = (mark_values(m["transient"])["ke"], final["ke"])
        if min(ke) <= 0 or max(ke) > STEADY_KE * min(ke):
            raise InvalidReading("steady", f"the bed's kinetic energy went from {ke[0]:.3g} J to {ke[1]:.3g} J "
                                 "over the frames")
        omega = 2.0 * math.pi / period(s.rpm)
        angles, fills, ratios = [], [], []
        for path in paths:
            try:
                atoms = read_dump(path).atoms
            except ValueError as exc:
                raise RunFailed("missing_output", str(exc)) from None
            x, y, z = (atoms[c].to_numpy() for c in ("x", "y", "z"))
            rad = atoms.radius.to_numpy()
            rho = np.hypot(x, z)
            out = (rho > s.drum_radius + 0.5 * rad) | (
                (s.ends == "walled") & ((y < -0.5 * rad) | (y > s.drum_length + 0.5 * rad)))
            if len(atoms) < inserted or out.any():
                raise RunFailed("grains_lost", f"{int(out.sum()) + int(inserted - len(atoms))} grains "
                                f"outside the drum in {path.name}")
            wall = rho > s.drum_radius - 1.2 * rad
            if wall.sum() >= 5:
                # the wall turns about +y: its velocity at (x, z) is omega (z, -x)
                tangential = (atoms.vx.to_numpy() * z - atoms.vz.to_numpy() * x) / rho
                ratios.append(float(np.median(tangential[wall] / (omega * rho[wall]))))
            try:
                surf = surface_line(x, z, rad, s.drum_radius, s.fit_fraction)
            except ValueError as exc:
                raise RunFailed("missing_output", f"{path.name}: {exc}") from None
            angles.append(surf.angle_deg)
            fills.append(surf.fill_fraction)
        ratio = float(np.median(ratios)) if ratios else float("nan")
        if ratio < SLIDING:
            raise RunFailed("bed_slides", f"grains at the wall move at {ratio:.2f} of the wall's speed")
        return {"dynamic_angle": float(np.mean(angles)), "dynamic_angle_spread": float(np.std(angles, ddof=1)),
                "fill_fraction_actual": float(np.mean(fills)), "wall_speed_ratio": ratio,
                "frames": float(len(angles)), "particles": float(inserted)}
