"""Film picking: an elastic-tooth wheel lifts film pieces out of a soil bin (Sections 2.1, 3.3-3.4).

The machine is given at full size, as the study gives it (rpm, forward speed, tooth-tip
radius, teeth, tooth length and width, tip penetration below the soil surface, bin
length, width and depth, burial depths), and simulated Froude-scaled by `scale` (model /
full length): lengths times k, speeds times sqrt(k), rpm over sqrt(k), so the speed ratio
lambda = omega R / v0 (`kinematics`) and R omega^2 / g stay the study's. The soil grains
(`grain_radius`) and the film pieces (`flake`) are model sizes and are not scaled: the
bin is a few grains deep where the field is hundreds, and the default tooth (30 mm full,
6 mm model) is wider than a real spring tine so that the grains can see it.

The soil and film pieces (`benchtests.flake`: flat rigid clumps of touching spheres, `fix
multisphere`, with the mass of `flake.thickness` of film; the default is 150 times a 10 um
film's mass, which a timestep of this size cannot carry; with `flake.flexible` sheets of
touching spheres held by springs, as the film-film calibration used, placed by dem-calib
and read from a data file, since LIGGGHTS cannot insert bonded pieces) settle in a box bin of the wall
material with the pieces `burial_top`..`burial_bottom` below the surface, over the part of
the bin the wheel crosses at full depth. The wheel (`tooth_rows` rows of `teeth` square
bars, each its own mesh with the stress module) then turns at `rpm` (up-cut as the
study's Eq. 1 or down-cut) while moving forward at `forward_speed`; it enters the soil on
a ramp of `entry_slope` (vertical / forward) until its tips are `penetration` deep, and
stops at the far end. Responses (full-size equivalents unless said):

- `torque_mean`, `torque_peak` (N m): the torque the soil and film put on the wheel about
  its axle against its turning, averaged over the full-depth part of the pass and its
  largest `sample_time` average; the model's torque times k^-4 (Froude: forces k^3, arms k);
- `tooth_torque_root_mean`, `tooth_torque_root_peak` (N m): one tooth's torque about its
  root (the bar's inner end, where an elastic tooth bends) against the turning, over the
  samples at full depth where its tip is below the settled surface, mean of every tooth's
  and the largest; `tooth_torque_axis_mean`, `tooth_torque_axis_peak` the same about the
  axle (the study's 5-6 N m is "the torque of the elastic teeth": the root's);
- `tooth_deflection_mean`, `tooth_deflection_peak` (deg): with `tooth_stiffness`, how far
  a tooth turned back about its root over the same samples (0 for rigid teeth);
- `pick_rate`: the fraction of the film pieces whose centre rose `lift_height` above the
  settled soil surface during the pass (lifted out of the soil, as the suction takes it);
- `exposed_rate`: the fraction whose centre ends above that surface, after `rest_time`;
- `penetration_model` (m): the tips' depth below the settled surface in the model;
- `film_pieces`: how many pieces were buried.

Elastic teeth (`tooth_stiffness`, N m/rad about the root at full size, k^4 times that in
the model): a third `fix move/mesh` per tooth, superposed on the wheel's travel and turn
(so its origin, the root, moves with them), turns the tooth about its root at
w = (T_root / k - theta) / `deflection_time`, with T_root the tooth's torque about its root
from its own stress module and theta the turn so far (the running mean of w since the pass
began times the time since): the tooth follows its quasi-static deflection T_root / k
with a short first-order lag, which keeps the explicit coupling stable. The tooth has no
mass of its own in this coupling; the tips' depth and the tooth's place in the soil are
read as for a rigid tooth.

The study (EDEM-RecurDyn, 2 mm grains, full size) found 5-6 N m and a 90% pick rate (92%
in the field). Its Eq. 10 asks for tips h0 below the depth to clear: the default
penetration is `kinematics.design(...).required_penetration_m` for `burial_bottom`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, model_validator

from .. import kinematics
from ..decks import meshes
from ..materials import rayleigh_time, sphere_mass
from ..responses.dump import read_dump
from . import flake as flakes
from .base import COUNT, DEG, M, NM, ONE, BenchTest, DeckInputs, TestSettings
from .common import InvalidReading, RunFailed, mark_values, marks, read_samples


PACKING_AT_INSERTION = 0.3   # solid fraction insert/pack reaches in a fill region
PACKING_SETTLED = 0.52       # solid fraction of the settled bed (0.51-0.52 measured, 4 mm grains)
FORCE_FILE = "force.txt"
FILM_FILE = "film.dump"
G = 9.81
#: the tips must run at least this fraction of the asked penetration below the settled
#: surface (real passes of tests/test_film_picking_liggghts.py: 5.5-5.8 mm of 8 mm asked,
#: 28.7 of 31 mm, model)
ENGAGED = 0.5
#: an elastic tooth's lag (`deflection_time`) spans at least this many timesteps: the
#: explicit coupling of its turn to its own torque needs it
MIN_LAG_STEPS = 20
#: 8 mm pieces of 3 x 3 touching spheres, as heavy as 1.5 mm of film (150 times a 10 um
#: film's mass): a 10 um film would need a timestep 12 times shorter
FLAKE = flakes.Flake(side=0.008, spheres_per_side=3, thickness=0.0015)


class Settings(TestSettings):
    """The machine and bin at full size (m, m/s, rpm) and the model's grains and film
    pieces (m). Defaults: the study's wheel (80 rpm, 1.38 m/s, R 0.30 m, 6 teeth) at 1:5 in
    a 1.75 x 0.2 x 0.225 m bin (0.35 x 0.04 x 0.045 m model) with 4 mm grains."""
    template: Literal["film_picking"]
    film: str = Field(default="film", description="material of the film pieces")
    scale: float = Field(default=0.2, gt=0, le=1, description="model length / full length")
    rpm: float = Field(default=80.0, gt=0, le=1000)
    forward_speed: float = Field(default=1.38, gt=0, le=10, description="m/s")
    radius: float = Field(default=0.30, gt=0, description="tooth-tip radius, m")
    teeth: int = Field(default=6, ge=1, le=24, description="around the wheel")
    tooth_length: float = Field(default=0.15, gt=0, description="m, inward from the tip")
    tooth_width: float = Field(default=0.03, gt=0, description="side of the square bar, m")
    tooth_rows: int = Field(default=2, ge=1, le=8, description="rows of teeth across the bin")
    rotation: Literal["up-cut", "down-cut"] = "up-cut"
    penetration: float | None = Field(default=None, gt=0, description="tips below the surface, m; "
                                      "default: Eq. 10's required penetration for burial_bottom")
    bin_length: float = Field(default=1.75, gt=0, description="m, along the travel")
    bin_width: float = Field(default=0.2, gt=0, description="m, along the axle")
    bin_depth: float = Field(default=0.225, gt=0, description="soil depth, m")
    grain_radius: float = Field(default=0.002, gt=0, description="model m (not scaled)")
    film_pieces: int = Field(default=16, ge=1, le=500)
    burial_top: float = Field(default=0.0, ge=0, description="shallowest film below the surface, m")
    burial_bottom: float = Field(default=0.15, gt=0, description="deepest film below the surface, m")
    flake: flakes.Flake = Field(default=FLAKE, description="model m (not scaled)")
    entry_slope: float = Field(default=0.5, gt=0, le=5, description="vertical over forward speed while entering")
    lift_height: float | None = Field(default=None, gt=0, description="model m above the surface counted as "
                                      "picked; default one flake side")
    rest_time: float = Field(default=0.15, ge=0, description="model s after the wheel stops")
    sample_time: float = Field(default=0.004, gt=0, description="model s per torque sample")
    timestep_fraction: float = Field(default=0.2, gt=0, le=0.45, description="of the Rayleigh time")
    settle_speed: float = Field(default=0.01, gt=0, description="mean grain speed counted as settled, m/s")
    max_settle_time: float = Field(default=0.8, gt=0, description="model s")
    tooth_stiffness: float | None = Field(default=None, gt=0, description="N m/rad at full size, about the "
                                          "tooth's root: each tooth turns back about its root by its root "
                                          "torque over this (an elastic tooth); default rigid teeth")
    deflection_time: float = Field(default=0.002, gt=0, description="model s: an elastic tooth follows its "
                                   "torque with this first-order lag (keeps the coupling stable)")

    KEYLESS_DEFAULTS: ClassVar[dict] = {"tooth_stiffness": None, "deflection_time": 0.002}

    @model_validator(mode="after")
    def _burial(self):
        if self.burial_bottom <= self.burial_top:
            raise ValueError(f"burial_bottom {self.burial_bottom} must be below burial_top {self.burial_top}")
        if self.tooth_length > self.radius:
            raise ValueError(f"tooth_length {self.tooth_length} is longer than the radius {self.radius}")
        return self


def wheel_design(s: Settings) -> kinematics.WheelDesign:
    """The full-size wheel's design numbers (Eqs. 1-10) for clearing `burial_bottom`."""
    return kinematics.design(s.forward_speed, s.rpm, s.radius, s.teeth, s.burial_bottom,
                             s.penetration, s.rotation)


def penetration(s: Settings) -> float:
    """Tip depth below the surface at full size (m): the setting or Eq. 10's requirement."""
    return s.penetration if s.penetration is not None else wheel_design(s).required_penetration_m


def model(s: Settings) -> dict[str, float]:
    """The Froude-scaled model's lengths (m), speeds (m/s) and angular speed (rad/s)."""
    k, root = s.scale, math.sqrt(s.scale)
    return {"radius": k * s.radius, "tooth_length": k * s.tooth_length, "tooth_width": k * s.tooth_width,
            "penetration": k * penetration(s), "bin_length": k * s.bin_length, "bin_width": k * s.bin_width,
            "bin_depth": k * s.bin_depth, "burial": (k * s.burial_top, k * s.burial_bottom),
            "forward_speed": root * s.forward_speed, "omega": kinematics.angular_speed(s.rpm) / root}


def torque_to_full_size(s: Settings, torque_model_n_m: np.ndarray | float):
    """Model torque -> full-size equivalent (N m): Froude scaling, forces k^3 times arms k."""
    return np.asarray(torque_model_n_m) / s.scale ** 4


def _square_bar(r_in: float, r_out: float, width: float, y: float) -> np.ndarray:
    """A closed square bar pointing down (-z) from r_in to r_out below the origin, centred
    on y (12 triangles)."""
    h = width / 2.0
    v = {(i, j, k): np.array([(-h, h)[i], y + (-h, h)[j], (-r_in, -r_out)[k]])
         for i in (0, 1) for j in (0, 1) for k in (0, 1)}
    quads = [((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)), ((0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)),
             ((0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)), ((1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)),
             ((0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)), ((0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0))]
    return np.array([[v[a], v[b], v[c]] for a, b, c, d in quads] + [[v[a], v[c], v[d]] for a, b, c, d in quads])


def tooth_angle(s: Settings, k: int) -> float:
    """Tooth k's angle (rad) from straight down, about +y, when the pass starts."""
    return 2.0 * math.pi * (k + 0.5) / s.teeth


def tooth_meshes(s: Settings, hub: tuple[float, float]) -> list[np.ndarray]:
    """Every tooth's mesh (model m) of a wheel with its hub at (x, z) = `hub`: `teeth` per
    row at `tooth_angle`, `tooth_rows` rows across the bin; tooth k of row j is item
    k * tooth_rows + j."""
    m = model(s)
    lane = m["bin_width"] / s.tooth_rows
    bars = []
    for k in range(s.teeth):
        a = tooth_angle(s, k)
        turn = np.array([[math.cos(a), 0.0, math.sin(a)], [0.0, 1.0, 0.0], [-math.sin(a), 0.0, math.cos(a)]])
        for row in range(s.tooth_rows):
            y = -m["bin_width"] / 2.0 + (row + 0.5) * lane
            bar = _square_bar(m["radius"] - m["tooth_length"], m["radius"], m["tooth_width"], y)
            bars.append(bar @ turn.T + np.array([hub[0], 0.0, hub[1]]))
    return bars


def wheel_mesh(s: Settings, hub: tuple[float, float]) -> np.ndarray:
    """All the teeth (model m) as one set of triangles."""
    return np.concatenate(tooth_meshes(s, hub))


def flake_radius(s: Settings) -> float:
    """Radius (m) of a film piece's spheres: `spheres_per_side` across its side, for a
    rigid piece 5% larger than touching so that they overlap a little (a closed sheet), for
    a flexible one touching."""
    return (1.0 if s.flake.flexible else 1.05) * s.flake.side / (2.0 * s.flake.spheres_per_side)


def film_context(s: Settings, film, flake_r: float, low_m, high_m, box, seed: int) -> tuple[dict, dict[str, str]]:
    """Deck values of the film pieces (type 3 of 3) to go in the box from `low_m` to
    `high_m` (x, y, z; m): rigid pieces are inserted there by the deck; flexible ones
    (`benchtests.flake`: sheets of springs) are placed here from `seed` and read from
    `sheets.data` (the deck's `box`, xlo..zhi, m)."""
    f = s.flake
    if not f.flexible:
        return flakes.deck_context(f, flake_r, film.density) | {"sheets": False}, {}
    try:
        centres = flakes.sheet_placements_in_box(f, flake_r, s.film_pieces, low_m, high_m, seed)
    except ValueError as e:
        raise ValueError(f"film_pieces: {s.film_pieces} sheets do not fit in the burial layer "
                         f"(burial_top {s.burial_top} m to burial_bottom {s.burial_bottom} m, full size): {e}; "
                         "bury fewer pieces or widen the layer") from None
    return ({"sheets": True, "springs": flakes.spring_constants(f, flake_r, film.shear_modulus, film.poisson)},
            {"sheets.data": flakes.sheets_data(f, flake_r, film.density, centres, box, atom_types=3, atom_type=3)})


def three_type_context(table, film_tables) -> dict:
    """The 3-type contact lists of the deck (1 soil, 2 wall, 3 film) from the soil-wall
    table and the (soil-film, film-wall) tables, all `common.Contact`."""
    sf, fw = film_tables
    out = {"youngs": [*table.youngs, sf.youngs[1]], "poisson": [*table.poisson, sf.poisson[1]]}
    for key in ("restitution", "friction", "rolling", "cohesion_ed"):
        ss, sw, ww = getattr(table, key)
        sff, ff = getattr(sf, key)[1:]
        wf = getattr(fw, key)[1]
        out[key] = [ss, sw, sff, sw, ww, wf, sff, wf, ff]   # row-major 3 x 3
    return out


def travel(s: Settings) -> tuple[tuple[float, float], float, float]:
    """The axle's path in the model (m): its start (x, z), with the tips above the expected
    surface, where it reaches full depth on the entry ramp (x), and where it stops (x), a
    wheel radius short of the end wall so that the teeth rising ahead of it never press
    soil against the wall."""
    m, r = model(s), s.grain_radius
    radius, depth = m["radius"], m["bin_depth"]
    hub0 = (radius + 2.0 * r, depth + radius + max(0.1 * depth, 2.0 * r))
    full_depth_x = hub0[0] + (hub0[1] - (depth + radius - m["penetration"])) / s.entry_slope
    return hub0, full_depth_x, m["bin_length"] - 2.0 * radius - 2.0 * r


def torque_about(force: np.ndarray, torque: np.ndarray, point: np.ndarray, centre: np.ndarray,
                 sense: int) -> np.ndarray:
    """The torque (N m) of a force F with torque T_P about P, about a line through `centre`
    along the axle, against the wheel's turning: (T_P + (P - centre) x F) . (0, -sense, 0)
    taken with the sign that makes resisting the turn positive."""
    return sense * (torque + np.cross(point - centre, force))[..., 1]


def tooth_direction(s: Settings, k: int, turned: np.ndarray) -> np.ndarray:
    """Unit vectors from the axle along tooth k after the wheel turned `turned` rad (in
    its sense of turning): the deck turns it about (0, -sense, 0)."""
    phi = tooth_angle(s, k) - kinematics.ROTATIONS[s.rotation] * np.asarray(turned)
    return np.stack([-np.sin(phi), np.zeros_like(phi), -np.cos(phi)], axis=-1)


def axle_path(t: np.ndarray, start: float, dive_end: float, hub0, v0: float, plunge: float) -> np.ndarray:
    """Axle positions (m) at times `t`: forward at v0 from `start`, diving at `plunge`
    until `dive_end`."""
    moving = np.clip(t - start, 0.0, None)
    diving = np.clip(np.minimum(t, dive_end) - start, 0.0, None)
    return np.stack([hub0[0] + v0 * moving, np.zeros_like(t), hub0[1] - plunge * diving], axis=1)


@dataclass(frozen=True)
class TorqueSeries:
    """A pass's torque samples (model N m, against the turning) at times `t` (s): the
    wheel's about its axle, and every tooth's (columns as in `tooth_meshes`) about its root
    (where an elastic tooth bends) and about the axle; whether each tooth's tip was below
    the settled `surface` (m), which samples are at full depth (`working`), and the tips'
    mean depth below the surface there (m); with elastic teeth, every tooth's turn about its
    root against the wheel's turning (`deflection`, rad; else zeros)."""
    t: np.ndarray
    wheel: np.ndarray
    root: np.ndarray
    axis: np.ndarray
    in_soil: np.ndarray
    working: np.ndarray
    surface: float
    tip_depth: float
    deflection: np.ndarray

    @property
    def engaged(self) -> np.ndarray:
        """Samples x teeth: at full depth with the tooth's tip in the soil."""
        return self.in_soil & self.working[:, None]


def tooth_torques(s: Settings, t: np.ndarray, per_tooth: np.ndarray, point: np.ndarray, axle: np.ndarray,
                  start: float, surface: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each tooth's torque about its root and about the axle from its force and torque
    about its reference point P (`per_tooth`: samples x teeth x (F xyz, T xyz); `point`:
    samples x teeth x 3), and whether its tip is below
    `surface`: the root and tip follow the wheel's turn, omega (t - start), from
    `tooth_angle` -> (root, axis, in_soil), samples x teeth."""
    m = model(s)
    turned = m["omega"] * np.clip(t - start, 0.0, None)
    k = np.arange(s.teeth * s.tooth_rows) // s.tooth_rows          # the tooth's place around the wheel
    direction = tooth_direction(s, k[None, :], turned[:, None])   # samples x teeth x 3
    root = axle[:, None, :] + (m["radius"] - m["tooth_length"]) * direction
    tip_z = axle[:, None, 2] + m["radius"] * direction[..., 2]
    force, torque, sense = per_tooth[..., :3], per_tooth[..., 3:], kinematics.ROTATIONS[s.rotation]
    return (torque_about(force, torque, point, root, sense),
            torque_about(force, torque, point, axle[:, None, :], sense), tip_z < surface)


def torque_series(run_dir: Path, s: Settings) -> TorqueSeries:
    """The pass's torques from its force samples (`FORCE_FILE`), the axle's path and the
    settled surface (bed.dump)."""
    m = marks(run_dir)
    if "pass" not in m:
        raise RunFailed("missing_output", "the deck did not start the pass")
    pass_marks, mod = mark_values(m["pass"]), model(s)
    n_teeth = s.teeth * s.tooth_rows
    elastic = s.tooth_stiffness is not None
    samples = read_samples(run_dir, FORCE_FILE, 1 + 6 * n_teeth + 3 + 4 * n_teeth * elastic)
    t, point = samples[:, 0], samples[:, 1 + 6 * n_teeth:4 + 6 * n_teeth]
    per_tooth = samples[:, 1:1 + 6 * n_teeth].reshape(len(t), n_teeth, 6)   # F xyz (N), T xyz (N m) about P
    sense = kinematics.ROTATIONS[s.rotation]
    point = np.repeat(point[:, None, :], n_teeth, axis=1)                    # samples x teeth x 3
    deflection = np.zeros((len(t), n_teeth))
    if elastic:                 # an elastic tooth's turn carries its reference point with it
        turn_and_point = samples[:, 4 + 6 * n_teeth:].reshape(len(t), n_teeth, 4)
        deflection, point = sense * turn_and_point[..., 0], turn_and_point[..., 1:]
    hub0, _, end_x = travel(s)
    v0 = mod["forward_speed"]
    axle = axle_path(t, pass_marks["start"], pass_marks["dive_end"], hub0, v0, s.entry_slope * v0)
    working = (t > pass_marks["dive_end"]) & (axle[:, 0] <= end_x)
    if working.sum() < 3:
        raise RunFailed("missing_output", "too few torque samples at full depth")
    surface = bed_surface(read_dump(run_dir / "bed.dump").atoms, s.grain_radius)
    root, axis, in_soil = tooth_torques(s, t, per_tooth, point, axle, pass_marks["start"], surface)
    return TorqueSeries(t, axis.sum(axis=1), root, axis, in_soil, working, surface,
                        surface - (axle[working, 2].mean() - mod["radius"]), deflection)


def film_positions(run_dir: Path, spheres_per_piece: int) -> np.ndarray:
    """Every film sphere's centre (m) over the snapshots of `film.dump`, as (snapshots,
    pieces, spheres_per_piece, xyz): a piece is `spheres_per_piece` spheres of consecutive
    ids. A snapshot cut short (a line cut mid-way included) is left out, and those after it."""
    path = Path(run_dir) / FILM_FILE
    if not path.exists():
        raise RunFailed("missing_output", f"no {FILM_FILE}")
    text = path.read_text()
    lines = text.splitlines() if text.endswith("\n") else text.splitlines()[:-1]
    snapshots = []
    for i, line in enumerate(lines):
        if line.startswith("ITEM: NUMBER OF ATOMS"):
            n = int(lines[i + 1])
            rows = np.array([ln.split() for ln in lines[i + 7:i + 7 + n]], dtype=float)
            if len(rows) != n or n % spheres_per_piece:
                break                                   # a snapshot cut short: stop before it
            rows = rows[np.argsort(rows[:, 0])]
            snapshots.append(rows[:, 2:5].reshape(-1, spheres_per_piece, 3))
    if not snapshots:
        raise RunFailed("missing_output", f"{FILM_FILE} holds no complete snapshot")
    return np.array(snapshots)


def film_heights(run_dir: Path, spheres_per_piece: int) -> tuple[np.ndarray, np.ndarray]:
    """(highest, last) centre heights (m) of every film piece over the snapshots of
    `film.dump` (`film_positions`)."""
    z = film_positions(run_dir, spheres_per_piece)[..., 2].mean(axis=2)
    return z.max(axis=0), z[-1]


def bed_surface(bed, radius: float) -> float:
    """The settled soil surface (m): the mean top of the highest grain in columns one grain
    diameter wide."""
    soil = bed[bed.type == 1]
    columns = [(soil.x // (2.0 * radius)).astype(int), (soil.y // (2.0 * radius)).astype(int)]
    return float((soil.z + soil.radius).groupby(columns).max().mean())


class FilmPicking(BenchTest):
    """An elastic-tooth wheel lifts buried film pieces out of a soil bin."""
    name = "film_picking"
    Settings = Settings
    extra_roles = ("film",)
    responses = {"torque_mean": NM, "torque_peak": NM,
                 "tooth_torque_root_mean": NM, "tooth_torque_root_peak": NM,
                 "tooth_torque_axis_mean": NM, "tooth_torque_axis_peak": NM,
                 "tooth_deflection_mean": DEG, "tooth_deflection_peak": DEG,
                 "pick_rate": ONE, "exposed_rate": ONE, "penetration_model": M, "film_pieces": COUNT}
    readings = ("torque_mean", "torque_peak", "tooth_torque_root_mean", "tooth_torque_root_peak",
                "tooth_torque_axis_mean", "pick_rate")
    failures = {"not_settled": "the bin had not settled before the pass",
                "short_insertion": "fewer film pieces were buried than asked"}
    validity = {"engaged": (f"the teeth work the soil at full depth: their tips at least {ENGAGED:.0%} of the "
                            "asked penetration below the settled surface, the soil resisting their turning (a "
                            "positive mean torque); raise penetration (the deck dives to it below a level bed's surface, twice "
                            "the soil's centre of mass height)")}

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and the wheel mesh for one pass: soil (type 1), the wheel and bin
        (2, the wall material) and the film pieces (3, the `film` material)."""
        material, contact, seeds = inputs.material, inputs.contact(), inputs.seeds
        film = inputs.materials["film"]
        film_tables = (inputs.contact("material", "film", wall_wall="film"), inputs.contact("film", "wall"))
        m, r = model(s), s.grain_radius
        flake_r = flake_radius(s)
        if m["tooth_width"] < 2.0 * r:
            raise ValueError(f"the model tooth ({m['tooth_width']} m) is narrower than a grain diameter")
        if m["bin_depth"] < m["penetration"] + 2.0 * r:
            raise ValueError(f"the model bin ({m['bin_depth']} m deep) must be a grain diameter deeper "
                             f"than the tips reach ({m['penetration']:.4g} m)")
        if m["burial"][1] > m["bin_depth"] - 2.0 * r:
            raise ValueError("burial_bottom must lie a grain diameter above the bin floor")
        if m["penetration"] >= m["radius"] - m["tooth_length"] + m["radius"]:
            raise ValueError("the tips cannot reach that deep")
        dt = min(s.timestep_fraction * rayleigh_time(r, material.density, material.shear_modulus, material.poisson),
                 flakes.flake_timestep(s.flake, flake_r, film.density, film.shear_modulus, film.poisson,
                                       s.timestep_fraction))
        v0, omega, radius = m["forward_speed"], m["omega"], m["radius"]
        sense = kinematics.ROTATIONS[s.rotation]
        length, width, depth = m["bin_length"], m["bin_width"], m["bin_depth"]
        hub0, full_depth_x, end_x = travel(s)
        plunge_speed = s.entry_slope * v0
        pitch = kinematics.tooth_pitch(v0, omega, s.teeth)
        if end_x - full_depth_x < 2.0 * pitch:
            raise ValueError(f"the bin is too short: {end_x - full_depth_x:.3g} m at full depth, under two "
                             f"tooth pitches ({2 * pitch:.3g} m model); lengthen bin_length or steepen entry_slope")
        n_soil = int(round(depth * length * width * PACKING_SETTLED / sphere_mass(r, 1.0)))
        stretch = PACKING_SETTLED / PACKING_AT_INSERTION    # loose fill height / settled height
        fill_top = 2.0 * r + depth * stretch
        half_flake = flakes.bounding_radius(s.flake, flake_r)
        # the burial layer in the loose fill; insertion keeps whole pieces inside (all_in), so a
        # layer thinner than a piece is widened about its middle to 2.2 bounding radii
        film_z = [stretch * (depth - m["burial"][1]), stretch * (depth - m["burial"][0])]
        mid, half = sum(film_z) / 2.0, max(film_z[1] - film_z[0], 2.2 * half_flake) / 2.0
        film_z = [max(mid - half, 0.0), mid + half]
        if width < 2.2 * half_flake:
            raise ValueError(f"the model bin ({width} m wide) is narrower than a film piece")
        sample_steps = max(1, round(s.sample_time / dt))
        pass_steps = sample_steps * math.ceil((end_x - hub0[0]) / v0 / dt / sample_steps)
        lift = s.lift_height if s.lift_height is not None else s.flake.side
        ctx = contact.context() | three_type_context(contact, film_tables) | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_x": [-2.0 * r, length + 2.0 * r], "box_y": [-width / 2.0 - 2.0 * r, width / 2.0 + 2.0 * r],
            "box_z": [-2.0 * r, max(fill_top, hub0[1] + radius) + 4.0 * r],
            "bin": [length, width / 2.0], "skin": r, "timestep": dt, "radius": r, "density": material.density,
            "seed": seeds[0], "seed_template": seeds[1], "seed_distribution": seeds[2],
            "n_soil": n_soil, "fill_top": fill_top, "film_pieces": s.film_pieces,
            "film_x": [full_depth_x, end_x], "film_y": width / 2.0, "film_z": film_z,
            "flake_nspheres": s.flake.spheres_per_side ** 2, "film_density": film.density,
            "ke_threshold": n_soil * 0.5 * sphere_mass(r, material.density) * s.settle_speed ** 2,
            "chunk_steps": max(1, int(0.02 / dt)), "max_settle_time": s.max_settle_time,
            "min_settle_time": math.sqrt(2.0 * fill_top / G) + 0.1,
            "hub": list(hub0), "penetration": m["penetration"], "wheel_radius": radius,
            "forward_speed": v0, "plunge_speed": plunge_speed, "axis_y": -sense,
            "period": 2.0 * math.pi / omega, "sample_steps": sample_steps, "pass_steps": pass_steps,
            "film_every": sample_steps, "rest_steps": max(1, round(s.rest_time / dt)),
            "check_every": 1000, "thermo_every": 2000, "lift_height": lift,
        }
        film_ctx, files = film_context(s, film, flake_r, (full_depth_x, -width / 2.0, film_z[0]),
                                       (end_x, width / 2.0, film_z[1]),
                                       (*ctx["box_x"], *ctx["box_y"], *ctx["box_z"]), seeds[1])
        ctx |= film_ctx
        # insert/pack fills its region up to a count that includes what is in it: a rigid piece
        # counts once, a sheet by its spheres; the soil gets the same grains either way
        ctx["fill_count"] = n_soil + s.film_pieces * (s.flake.spheres_per_side ** 2 - 1) * ctx["sheets"]
        teeth = tooth_meshes(s, hub0)
        ctx["teeth_ids"], ctx["elastic"] = list(range(len(teeth))), s.tooth_stiffness is not None
        if ctx["elastic"]:
            if s.deflection_time < MIN_LAG_STEPS * dt:
                raise ValueError(f"deflection_time {s.deflection_time:.3g} s is under {MIN_LAG_STEPS} timesteps "
                                 f"({MIN_LAG_STEPS * dt:.2g} s): the elastic teeth's coupling would not be stable")
            arm = radius - m["tooth_length"]
            phase = [tooth_angle(s, i // s.tooth_rows) for i in ctx["teeth_ids"]]
            ctx |= {"stiffness": s.tooth_stiffness * s.scale ** 4, "deflection_time": s.deflection_time,
                    "sense": sense, "omega": omega, "root_arm": arm, "tooth_phase": phase,
                    "roots": [[hub0[0] - arm * math.sin(a), hub0[1] - arm * math.cos(a)] for a in phase]}
        return ctx, files | {f"tooth{i}.stl": meshes.to_stl(tooth, f"tooth{i}") for i, tooth in enumerate(teeth)}

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Torque from the force samples over the full-depth part of the pass, pick and
        exposed rates from the film pieces' heights against the settled surface; a pass
        whose teeth did not work the soil (`engaged`) reads nothing."""
        m = marks(run_dir)
        if "final" not in m or "pass" not in m or "bed" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        bed_marks = mark_values(m["bed"])
        if bed_marks["settled"] < 1:
            raise RunFailed("not_settled", "the bin had not settled before the pass")
        mod = model(s)
        n_spheres = s.flake.spheres_per_side ** 2
        inserted = mark_values(m.get("inserted", ["film_spheres", "0"]))["film_spheres"] / n_spheres
        if inserted < s.film_pieces:
            raise RunFailed("short_insertion", f"buried {inserted:.0f} of {s.film_pieces} film pieces")
        series = torque_series(run_dir, s)
        surface, working, torque = series.surface, series.working, series.wheel
        highest, last = film_heights(run_dir, n_spheres)
        lift = s.lift_height if s.lift_height is not None else s.flake.side
        tip_depth = series.tip_depth
        if tip_depth < ENGAGED * mod["penetration"]:
            raise InvalidReading("engaged", f"the tips ran {tip_depth * 1e3:.1f} mm below the settled surface "
                                 f"(model), under {ENGAGED:.0%} of the {mod['penetration'] * 1e3:.1f} mm asked")
        if not torque[working].mean() > 0:
            raise InvalidReading("engaged", f"a mean torque of {torque[working].mean():.3g} N m (model) at full depth")
        engaged = series.engaged
        if not engaged.any():
            raise InvalidReading("engaged", "no tooth's tip was below the settled surface at full depth")
        return {"torque_mean": float(torque_to_full_size(s, torque[working].mean())),
                "torque_peak": float(torque_to_full_size(s, torque[working].max())),
                "tooth_torque_root_mean": float(torque_to_full_size(s, series.root[engaged].mean())),
                "tooth_torque_root_peak": float(torque_to_full_size(s, series.root[engaged].max())),
                "tooth_torque_axis_mean": float(torque_to_full_size(s, series.axis[engaged].mean())),
                "tooth_torque_axis_peak": float(torque_to_full_size(s, series.axis[engaged].max())),
                "tooth_deflection_mean": float(np.degrees(series.deflection[engaged].mean())),
                "tooth_deflection_peak": float(np.degrees(series.deflection[engaged].max())),
                "pick_rate": float(np.mean(highest > surface + lift)),
                "exposed_rate": float(np.mean(last > surface)),
                "penetration_model": float(tip_depth), "film_pieces": float(len(highest))}
