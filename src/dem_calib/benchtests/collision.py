"""45-degree plate collision: restitution of a particle against a wall material (Eqs. 13-16).

One particle falls vertically onto a plate inclined at `plate_angle_deg`. The deck starts
it `start_gap` above the plate with the speed of a free fall from `drop_height` (the lab's
H1), so the box stays a few radii wide, and prints its state every step. From that
trajectory (`trajectory.txt`):

- `restitution`: normal rebound speed / normal impact speed, the quantity LIGGGHTS'
  `coefficientRestitution` stands for;
- `speed_ratio`: rebound speed / impact speed, what the reference study reports as its
  "collision recovery coefficient" (not the same number: friction and spin change the
  tangential component);
- `tangential_ratio`: the same for the down-slope component;
- `landing_distance` (S1, m) and `flight_time` (t2, s): the ballistic flight of the centre
  from its rebound state to a floor `plate_length` (S2, along the plate) below the impact
  point, S1 measured from the plate's foot, as the lab measures it (`responses.lab`);
  `clears_plate` is 0 when that flight would meet the plate again before its foot;
- `contact_time` (s): how long the particle touched the plate.

A film piece (`flake`, `benchtests.flake`): one flat rigid clump of the material's
spheres (`fix multisphere`) with the film's mass, or a flexible sheet of them, falling
parallel to the plate so that it lands flat; the trajectory is its centre of mass, and the
contact is timed with the mass each sphere carries (the flake's over its sphere count).
A sheet's spheres are damped with their own mass, so its `restitution` is the deck's; a
rigid clump's is far below it (each sphere's contact is damped with the clump's mass).

The timestep is the smaller of `timestep_fraction` Rayleigh times and 1/`steps_per_contact`
of the Hertz contact time at the impact speed: restitution needs the contact resolved.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..decks import meshes
from ..materials import rayleigh_time, sphere_mass
from ..responses import lab
from . import flake as flakes
from .base import M, ONE, S, BenchTest, DeckInputs, TestSettings
from .common import InvalidReading, RunFailed, mark_values, marks
from .trajectory import read_trajectory


G = 9.81
MIN_CONTACT_STEPS = 10      # printed steps in contact: the rebound read from a resolved contact
IMPACT_TOLERANCE = 0.02     # of the free-fall speed from drop_height: the impact the lab makes


class Settings(TestSettings):
    """Lab geometry (m, degrees) and run control. Defaults: the study's Section 2.4.1."""
    template: Literal["collision"]
    drop_height: float = Field(default=0.200, gt=0, description="H1: fall height to the impact point, m")
    plate_length: float = Field(default=0.170, gt=0, description="S2: along the plate from impact point to floor, m")
    plate_angle_deg: float = Field(default=45.0, gt=5, lt=85)
    start_gap: float = Field(default=2.0, gt=0.1, le=20, description="start height above the plate, in radii")
    timestep_fraction: float = Field(default=0.3, gt=0, le=0.45, description="of the Rayleigh time, at most")
    steps_per_contact: int = Field(default=60, ge=10, le=2000, description="timesteps per Hertz contact, at least")
    flake: flakes.Flake | None = Field(default=None, description="a film flake instead of a sphere")
    KEYLESS_DEFAULTS: ClassVar[dict] = {"flake": None}


def hertz_contact_time(radius: float, density: float, youngs: tuple[float, float],
                       poisson: tuple[float, float], normal_speed: float) -> float:
    """Duration of an elastic Hertz impact of a sphere on a rigid-mass wall, s:
    2.868 (m^2 / (R E*^2 v))^(1/5) with 1/E* = sum (1 - nu^2) / E."""
    e_star = 1.0 / sum((1.0 - nu * nu) / e for e, nu in zip(youngs, poisson))
    m = sphere_mass(radius, density)
    return 2.868 * (m * m / (radius * e_star * e_star * normal_speed)) ** 0.2


def _frame(s: Settings):
    a = math.radians(s.plate_angle_deg)
    normal = np.array([math.sin(a), math.cos(a)])     # (x, z), outward
    tangent = np.array([math.cos(a), -math.sin(a)])   # down the slope
    return a, normal, tangent


def _crossing(t0, t1, f0, f1) -> float:
    return float(t0 + (t1 - t0) * (0.0 - f0) / (f1 - f0)) if f1 != f0 else float(t0)


class Collision(BenchTest):
    """A particle dropped onto a 45-degree plate: restitution and the lab's landing readings."""
    name = "collision"
    advise_library = "itself"
    lab_reduction = "collision"
    lab_inputs = {"landing_distance_m": "landing_distance", "flight_time_s": "flight_time"}
    Settings = Settings
    deterministic = True
    deck_variants = flakes.DECK_VARIANTS
    responses = {"restitution": ONE, "speed_ratio": ONE, "tangential_ratio": ONE, "landing_distance": M,
                 "flight_time": S, "clears_plate": ONE, "contact_time": S}
    readings = ("restitution", "speed_ratio", "tangential_ratio", "landing_distance", "flight_time")
    failures = {"no_impact": "the particle never touched the plate, or started touching it",
                "no_rebound": "the particle did not leave the plate",
                "multiple_contacts": "the particle left and touched the plate again"}
    validity = {
        "contact_resolved": (f"the contact spans at least {MIN_CONTACT_STEPS} printed timesteps; raise "
                             "steps_per_contact"),
        "impact_speed": (f"the particle meets the plate at the free-fall speed from drop_height (within "
                         f"{IMPACT_TOLERANCE:.0%}); set drop_height above the start gap (start_gap radii): a "
                         "shorter drop starts at rest from higher up"),
    }

    def contact_roles(self, s):
        """One sample against the wall: only the particle-wall contact is measured."""
        return [("material", "wall")]

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context and the plate mesh for one collision."""
        material, contact = inputs.material, inputs.contact()
        r = material.radius
        a, normal, tangent = _frame(s)
        v_impact = math.sqrt(2.0 * G * s.drop_height)
        gap = s.start_gap * r
        density, half, y_half, shape = material.density, 12.0 * r, 4.0 * r, {"flake": False, "sheets": False}
        if s.flake is not None:
            # the placement cube moves the centre by up to its half-diagonal in x-z
            gap += math.sqrt(2.0) * 0.5 * flakes.PLACEMENT_CUBE
            density = flakes.sphere_mass_equivalent(s.flake, material.density) / sphere_mass(r, 1.0)
            half = 12.0 * r + s.flake.side
            y_half = 0.5 * s.flake.side + 2.0 * r + flakes.PLACEMENT_CUBE
        # centre on the vertical through the origin; it touches the plate at z = r / cos(a)
        z_touch = r / math.cos(a)
        fall = gap / math.cos(a)                            # vertical distance to first touch
        start_speed = math.sqrt(v_impact ** 2 - 2.0 * G * fall) if v_impact ** 2 > 2.0 * G * fall else 0.0
        t_c = hertz_contact_time(r, density, contact.youngs, contact.poisson, v_impact * math.cos(a))
        dt = min(s.timestep_fraction * rayleigh_time(r, density, material.shear_modulus, material.poisson),
                 t_c / s.steps_per_contact)
        if s.flake is not None:
            dt = min(dt, flakes.flake_timestep(s.flake, r, material.density, material.shear_modulus,
                                               material.poisson, s.timestep_fraction))
        t_approach = fall / max(start_speed, 1e-3)
        run_time = t_approach + 4.0 * t_c + 40.0 * dt
        if s.flake is not None:
            run_time = t_approach * 1.5 + 8.0 * t_c + 40.0 * dt
        corner = -half * np.array([tangent[0], 0.0, tangent[1]]) + np.array([0.0, -y_half, 0.0])
        # u (down the slope) x v (+y) is the outward normal
        plate = meshes.parallelogram(corner, 2.0 * half * np.array([tangent[0], 0.0, tangent[1]]),
                                     np.array([0.0, 2.0 * y_half, 0.0]))
        reach = half * max(math.cos(a), math.sin(a)) + 2.0 * r
        box = [-reach, reach, -y_half - r, y_half + r, -reach, max(reach, z_touch + fall + 4.0 * r)]
        files = {}
        if s.flake is not None:
            shape, files = flakes.single_flake(s.flake, material, (0.0, 0.0, z_touch + fall), s.plate_angle_deg, box,
                                               (0.0, 0.0, -start_speed))
        ctx = contact.context() | shape | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce,
            "box_x": box[0:2], "box_y": box[2:4], "box_z": box[4:6],
            "skin": r, "timestep": dt, "radius": r, "density": material.density,
            "start": [0.0, z_touch + fall], "start_speed": start_speed,
            "print_every": 1, "thermo_every": 10_000, "n_steps": int(math.ceil(run_time / dt)),
        }
        return ctx, files | {"plate.stl": meshes.to_stl(plate, "plate")}

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """Impact and rebound velocities from the trajectory; the lab readings from the rebound.
        One clean impact at the drop's speed, resolved in time (`validity`), or none."""
        m = marks(run_dir)
        if "final" not in m or "particle" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        traj = read_trajectory(run_dir, 7)
        t, x, z, vx, vz = traj[:, 0], traj[:, 1], traj[:, 2], traj[:, 3], traj[:, 5]
        a, normal, tangent = _frame(s)
        r = mark_values(m["particle"])["radius"]
        overlap = r - (x * normal[0] + z * normal[1])
        touching = np.flatnonzero(overlap > 0)
        if len(touching) == 0:
            raise RunFailed("no_impact", "the particle never touched the plate")
        i0, i1 = touching[0], touching[-1]
        if i0 == 0:
            raise RunFailed("no_impact", "the particle started in contact")
        if i1 == len(t) - 1:
            raise RunFailed("no_rebound", "the particle was still touching the plate at the end")
        if np.any(overlap[i0:i1 + 1] <= 0):
            raise RunFailed("multiple_contacts", "the particle left and touched the plate again")
        g = np.array([0.0, -G])
        # contact start and end by linear interpolation of the overlap's zero crossings
        t_in = _crossing(t[i0 - 1], t[i0], overlap[i0 - 1], overlap[i0])
        t_out = _crossing(t[i1], t[i1 + 1], overlap[i1], overlap[i1 + 1])
        v_in = np.array([vx[i0 - 1], vz[i0 - 1]]) + g * (t_in - t[i0 - 1])
        v_out = np.array([vx[i1 + 1], vz[i1 + 1]]) + g * (t_out - t[i1 + 1])   # back to separation
        c_out = np.array([x[i1 + 1], z[i1 + 1]]) - v_out * (t[i1 + 1] - t_out) \
            - 0.5 * g * (t[i1 + 1] - t_out) ** 2
        if i1 - i0 + 1 < MIN_CONTACT_STEPS:
            raise InvalidReading("contact_resolved", f"the contact spans {i1 - i0 + 1} printed timesteps, at least "
                                 f"{MIN_CONTACT_STEPS} needed")
        v_fall = math.sqrt(2.0 * G * s.drop_height)
        if abs(np.hypot(*v_in) / v_fall - 1.0) > IMPACT_TOLERANCE:
            raise InvalidReading("impact_speed", f"impact at {np.hypot(*v_in):.4g} m/s, "
                                 f"{np.hypot(*v_in) / v_fall - 1.0:+.1%} from the {v_fall:.4g} m/s of a "
                                 f"{s.drop_height:g} m fall")
        vn_in, vn_out = -v_in @ normal, v_out @ normal
        vt_in, vt_out = v_in @ tangent, v_out @ tangent
        if vn_out <= 0:
            raise RunFailed("no_rebound", f"normal rebound speed {vn_out:.3g} m/s")
        # the lab's floor lies S2 sin(a) below the impact point, the plate's foot S2 cos(a)
        # down the slope from it; the centre lands one radius above the floor
        impact_point = np.array([x[i0], z[i0]]) - (r - overlap[i0]) * normal
        foot = impact_point + s.plate_length * tangent
        t2, run = lab.ballistic_landing(v_out[0], v_out[1], c_out[1] - (foot[1] + r))
        clears = lab.clears_plate(v_out[0], vn_out, s.plate_length, s.plate_angle_deg)
        return {"restitution": float(vn_out / vn_in),
                "speed_ratio": float(np.hypot(*v_out) / np.hypot(*v_in)),
                "tangential_ratio": float(vt_out / vt_in),
                "landing_distance": float(c_out[0] + run - foot[0]),
                "flight_time": float(t2), "clears_plate": float(clears),
                "contact_time": float(t_out - t_in)}
