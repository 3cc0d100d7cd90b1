"""Incline roll: rolling friction of a ball against a wall material (Eq. 12).

A ball (the test material's radius) is released at rest touching a plane of angle
`slope_angle_deg`, `slope_length` up from its foot (the lab's L; its height H = L sin
theta), rolls down onto the horizontal floor of the same wall material and stops. The deck
prints the ball's state to `trajectory.txt`. Responses:

- `roll_distance` (S, m): from the slope's foot to where the ball stops, the raw quantity
  the lab measures;
- `rolling_friction`: from the deceleration a of the ball while it rolls without slipping
  on the flat, mu_r = 7 a / (5 g) for a solid sphere (missing when it never rolls there). LIGGGHTS limits the rolling torque
  by mu_r R* |Fn| with R* = R for a particle on a wall (epsd2 and cdt alike), so this
  recovers the particle-wall `coefficientRollingFriction` of the deck;
- `rolling_friction_eq12`: the lab formula H / (L cos theta + S) applied to the simulated
  S. It is biased high: the ball hits the floor where the slope meets it and loses energy
  that Eq. 12 books as rolling friction;
- `rolled`: 1 if the ball rolled down the slope without slipping (median slip under 5 %),
  0 if it slid (static friction below (2 tan theta + 5 mu_r) / 7); `slope_slip` is that
  median slip |v - omega R| / |v|;
- `stop_time` (s).

The floor is `floor_length` long (default: twice the ideal Eq. 12 distance for the deck's
rolling friction, 0.1-3 m); a ball that reaches its end fails the run (`ran_off`).

A film piece (`flake`, `benchtests.flake`): one flat rigid clump, or a flexible sheet,
lying on the slope, its centre of mass `slope_length` up from the foot. It slides (static
friction below tan theta), so `roll_distance` is where its centre of mass stops and Eq. 12
applied to it is the friction of a lossless slide, S = L (sin theta / mu - cos theta);
`rolled` is 0 and there is no `rolling_friction` to read. The floor's default is twice
that slide.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..decks import meshes
from . import flake as flakes
from ..materials import rayleigh_time
from ..responses import lab
from .base import M, ONE, S, BenchTest, DeckInputs, TestSettings
from .common import InvalidReading, RunFailed, mark_values, marks
from .trajectory import read_trajectory


G = 9.81
NO_SLIP = 0.02      # |v - omega R| below this fraction of v counts as rolling on the flat
FLAKE_DRIFT = 0.03  # m either side of a flake's width: room to drift sideways on the way


class Settings(TestSettings):
    """Lab geometry (m, degrees) and run control. Defaults: the study's Section 2.4.1."""
    template: Literal["incline_roll"]
    slope_angle_deg: float = Field(default=45.0, gt=5, lt=85)
    slope_length: float = Field(default=0.100, gt=0, description="L: release point to the slope's foot, m")
    floor_length: float | None = Field(default=None, gt=0, le=5.0, description="m; default from Eq. 12")
    timestep_fraction: float = Field(default=0.2, gt=0, le=0.45, description="of the Rayleigh time")
    stop_speed: float = Field(default=0.002, gt=0, description="ball speed counted as stopped, m/s")
    max_time: float = Field(default=8.0, gt=0)
    flake: flakes.Flake | None = Field(default=None, description="a film flake instead of the ball")
    KEYLESS_DEFAULTS: ClassVar[dict] = {"flake": None}


def _floor_length(s: Settings, mu: float) -> float:
    """`mu`: the rolling friction of a ball, the static friction of a sliding flake."""
    if s.floor_length is not None:
        return s.floor_length
    ideal = lab.roll_distance(mu, s.slope_length, s.slope_angle_deg)
    return float(min(3.0, max(0.1, 2.0 * ideal + 0.05)))


def _flat_rolling_friction(t, x, z, vx, wy, r) -> float | None:
    """mu_r = 7 a / (5 g) from a line through v(t) where the ball rolls without slipping on
    the floor, above 15 % of the speed it starts that phase with (epsd2's rolling spring
    rocks the ball as it stops). None when it never rolls there: a ball that slid down
    the slope may stop sliding and bouncing on the floor with no rolling phase to read."""
    good = (z < r) & (x > 2.0 * r) & (np.abs(vx - r * wy) <= NO_SLIP * np.abs(vx) + 1e-5) & (vx > 0)
    runs = np.split(np.arange(len(t)), np.flatnonzero(np.diff(good.astype(int))) + 1)
    runs = [i for i in runs if good[i[0]]]
    if not runs:
        return None
    phase = max(runs, key=len)
    phase = phase[vx[phase] > 0.15 * vx[phase].max()]
    if len(phase) < 5:
        return None
    slope = np.polyfit(t[phase], vx[phase], 1)[0]
    return float(-slope * 7.0 / (5.0 * G))


class InclineRoll(BenchTest):
    """A ball rolled off a slope onto the flat: roll distance and rolling friction."""
    name = "incline_roll"
    lab_reduction = "roll"
    Settings = Settings
    deterministic = True
    deck_variants = flakes.DECK_VARIANTS
    responses = {"roll_distance": M, "rolling_friction": ONE, "rolling_friction_eq12": ONE, "rolled": ONE,
                 "slope_slip": ONE, "stop_time": S}
    readings = ("roll_distance", "rolling_friction", "rolling_friction_eq12")
    failures = {"not_stopped": "the ball or flake still moved at the end",
                "ran_off": "the ball or flake ran off the floor"}
    validity = {"on_flat": ("the sample comes to rest on the flat floor, past the slope's foot; use a steeper "
                            "slope (its rolling or, for a flake, sliding friction held it on this one)")}

    def contact_roles(self, s):
        """One sample against the wall: only the particle-wall contact is measured."""
        return [("material", "wall")]

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and the slope mesh for one roll."""
        material, contact = inputs.material, inputs.contact()
        r = material.radius
        th = math.radians(s.slope_angle_deg)
        c, sn = math.cos(th), math.sin(th)
        dt = s.timestep_fraction * rayleigh_time(r, material.density, material.shear_modulus, material.poisson)
        floor = _floor_length(s, contact.rolling[1] if s.flake is None else contact.friction[1])
        up = s.slope_length + 4.0 * r                         # slope mesh length along the slope
        # (0, 1, 0) x (-cos, 0, sin) = (sin, 0, cos): the outward normal
        slope = meshes.parallelogram((0.0, -4.0 * r, 0.0), (0.0, 8.0 * r, 0.0), (-up * c, 0.0, up * sn))
        contact_point = np.array([-s.slope_length * c, s.slope_length * sn])
        start = contact_point + r * np.array([sn, c])
        y_half = 5.0 * r
        if s.flake is not None:
            dt = flakes.flake_timestep(s.flake, r, material.density, material.shear_modulus, material.poisson,
                                       s.timestep_fraction)
            # flat on the slope: the placement cube's reach along the normal (sin + cos) / 2 above touching
            lift = r + 0.5 * flakes.PLACEMENT_CUBE * (sn + c) + 5e-5
            start = contact_point + lift * np.array([sn, c])
            # a flake turned by the slope's foot may drift sideways: room for it (a body
            # leaving the box is lost) on a slope as wide as the box
            up, y_half = max(up, s.slope_length + s.flake.side), s.flake.side + FLAKE_DRIFT
            slope = meshes.parallelogram((0.0, -y_half, 0.0), (0.0, 2.0 * y_half, 0.0), (-up * c, 0.0, up * sn))
        box = [-up * c - 2.0 * r, floor + 0.05 + 2.0 * r, -y_half, y_half, -2.0 * r, up * sn + 3.0 * r]
        shape, files = {"flake": False, "sheets": False}, {}
        if s.flake is not None:
            shape, files = flakes.single_flake(s.flake, material, (start[0], 0.0, start[1]), s.slope_angle_deg, box)
        chunk_time = 0.02
        ctx = contact.context() | shape | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_x": box[0:2], "box_y": box[2:4], "box_z": box[4:6],
            "skin": r, "timestep": dt, "radius": r, "density": material.density,
            "start": [float(start[0]), float(start[1])],
            "print_every": max(1, round(1e-3 / dt)), "thermo_every": max(1, round(0.1 / dt)),
            "chunk_steps": max(1, round(chunk_time / dt)), "floor_end": floor - 2.0 * r,
            "min_time": 0.05, "max_time": s.max_time, "stop_speed": s.stop_speed,
        }
        return ctx, files | {"slope.stl": meshes.to_stl(slope, "slope")}

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Roll distance, deceleration on the flat and the slope's slip from the trajectory; a
        sample that stopped before the flat (`on_flat`) has no roll distance."""
        m = marks(run_dir)
        if "final" not in m or "ball" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        final, r = mark_values(m["final"]), mark_values(m["ball"])["radius"]
        if final["state"] == 2:
            raise RunFailed("ran_off", f"the sample reached the end of the floor at {final['time']:.2f} s")
        if final["state"] != 1:
            raise RunFailed("not_stopped", f"the sample still moved at {final['speed']:.3g} m/s at {final['time']:.2f} s")
        roll = float(final["x"])
        if roll <= 0.0:
            raise InvalidReading("on_flat", f"the sample stopped on the slope, {-roll * 1e3:.1f} mm (horizontally) "
                                 f"short of its foot, released {s.slope_length * 1e3:.0f} mm up it")
        traj = read_trajectory(run_dir, 6)
        t, x, z, vx, vz, wy = traj.T
        th = math.radians(s.slope_angle_deg)
        mu_flat = _flat_rolling_friction(t, x, z, vx, wy, r)
        # on the slope: touching it (centre within R of the plane, above the floor) and moving
        on_slope = (x * math.sin(th) + z * math.cos(th) < r) & (x < -r) & (z > 1.5 * r)
        v_t = vx * math.cos(th) - vz * math.sin(th)
        moving = on_slope & (v_t > 0.02)
        slip = float(np.median(np.abs(v_t[moving] - r * wy[moving]) / v_t[moving])) if moving.sum() >= 3 else 1.0
        out = {"roll_distance": roll,
               "rolling_friction_eq12": lab.rolling_friction(s.slope_length, s.slope_angle_deg, max(roll, 0.0)),
               "rolled": float(slip < 0.05), "slope_slip": slip, "stop_time": float(final["time"])}
        if mu_flat is not None:
            out["rolling_friction"] = mu_flat
        return out
