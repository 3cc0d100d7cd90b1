"""Incline slip: static friction of a sample against a wall material (Eq. 11).

A raft of `raft_size` x `raft_size` touching spheres (the test material's radius) rests on
a plate of the wall material, which tilts at `tilt_rate_deg_s` after `settle_time`. The
response `slip_angle` (deg) is the tilt at which the raft has slid `slip_distance` radii
down the plate (interpolated in the printed trajectory), and `static_friction` =
tan(slip_angle) (Eq. 11).

The tilt: the plate stays put and gravity turns (`fix gravity ... chute` with a
time-dependent angle), which is the lab's slowly tilting plate seen from the plate (the
frame's inertial forces, omega^2 r, are some 1e-5 m/s2). Rotating a mesh under the sample
instead (`fix move/mesh rotate`) is wrong for a non-rotating sample: the plate turns under
it, drags the contact point by R times the angle and loads the tangential spring by
kinematics; that made the slip late by a rate-dependent amount (tan = 0.505, 0.516,
0.542 at 1, 5 and 20 deg/s for mu = 0.5).

The sample: loose spheres do not slide, they roll off at a tilt of about atan of the
rolling-friction coefficient (whenever that is below the static friction). The lab's
sample, a lump of soil, cannot roll. So by default (`sample: locked`) the raft's spheres
are integrated without rotation (`fix nve` instead of `nve/sphere`): infinitely stiff in
rotation, they slide when the plate's tangential force reaches mu_s times its normal force,
as a rigid clump would; a raft rather than one sphere because it is what a lump's base
looks like (the angle does not depend on its size). `sample: free` integrates rotation
too and shows the roll-off.

A film piece (`flake`, `benchtests.flake`): the sample is one flat rigid clump of the
material's spheres (`fix multisphere`) with the film's mass, or a flexible sheet of them,
laid flat on the plate; it slides as the locked raft does (`sample` is then unused).
Light flakes need the short timestep of their Rayleigh time at the film's mass (see
`flake.flake_timestep`).

The slip is detected after `slip_distance` (0.01 radii by default; the tangential spring
creeps a few hundredths of that before): a raft accelerating from rest with
g cos(phi) (tan(phi) - mu) needs about 0.04 s for it at 5 deg/s, about 0.2 deg late.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..materials import rayleigh_time
from . import flake as flakes
from .base import DEG, ONE, BenchTest, DeckInputs, TestSettings
from .common import InvalidReading, RunFailed, mark_values, marks
from .trajectory import read_trajectory


#: degrees of tilt the sample must rest through before it slides: a sample still moving
#: when the tilt starts crosses the slip distance at once (real slips: 20-30 degrees)
REST_DEG = 0.5


class Settings(TestSettings):
    """The sample and the tilt (degrees, s). Defaults: a 2 x 2 locked raft, 5 deg/s."""
    template: Literal["incline_slip"]
    tilt_rate_deg_s: float = Field(default=5.0, gt=0, le=45.0)
    max_angle_deg: float = Field(default=80.0, gt=1, lt=89)
    raft_size: int = Field(default=2, ge=1, le=5, description="spheres along each side of the raft")
    sample: Literal["locked", "free"] = "locked"
    slip_distance: float = Field(default=0.01, gt=0, le=2.0, description="slide counted as slip, in radii")
    settle_time: float = Field(default=0.02, gt=0)
    timestep_fraction: float = Field(default=0.2, gt=0, le=0.45, description="of the Rayleigh time")
    flake: flakes.Flake | None = Field(default=None, description="a film flake instead of the raft")
    KEYLESS_DEFAULTS: ClassVar[dict] = {"flake": None}


class InclineSlip(BenchTest):
    """A raft on a tilting plate: the slip angle and static friction."""
    name = "incline_slip"
    advise_library = "itself"
    lab_reduction = "slip"
    lab_inputs = {"angle_deg": "slip_angle"}
    Settings = Settings
    deterministic = True
    blind_to = ("restitution",)         # the sample slides from rest: no impact to damp
    deck_variants = flakes.DECK_VARIANTS
    responses = {"slip_angle": DEG, "static_friction": ONE}
    readings = ("slip_angle", "static_friction")
    failures = {"no_slip": "the raft did not slip before max_angle_deg"}
    validity = {"at_rest": (f"the sample rests on the plate through the first {REST_DEG:g} degree of tilt, "
                            "then slides down it; lengthen settle_time (it still moved when the tilt began)")}

    def contact_roles(self, s):
        """One sample against the wall: only the particle-wall contact is measured."""
        return [("material", "wall")]

    def build(self, s: Settings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """Deck context for one tilt (the plate is a primitive wall: no mesh)."""
        material, contact = inputs.material, inputs.contact()
        r = material.radius
        dt = s.timestep_fraction * rayleigh_time(r, material.density, material.shear_modulus, material.poisson)
        n = s.raft_size
        pitch = 2.0 * r * 1.001
        offsets = [(i - (n - 1) / 2.0) * pitch for i in range(n)]
        positions = [[x, y] for x in offsets for y in offsets]
        rate = math.radians(s.tilt_rate_deg_s)
        settle_steps = max(1, round(s.settle_time / dt))
        print_dt = math.radians(0.01) / rate               # a sample every 0.01 degrees
        box_half = (n + 12) * r
        shape, files = {"flake": False, "sheets": False}, {}
        if s.flake is not None:
            dt = flakes.flake_timestep(s.flake, r, material.density, material.shear_modulus, material.poisson,
                                       s.timestep_fraction)
            # the centre starts at most 0.1 mm above resting on the plate (the placement cube)
            z0 = r + 0.5 * flakes.PLACEMENT_CUBE + 5e-5
            box_half = max(box_half, s.flake.side + 12.0 * r)
            shape, files = flakes.single_flake(s.flake, material, (0.0, 0.0, z0), 0.0, [-box_half, box_half] * 3)
            settle_steps = max(1, round(max(s.settle_time, 0.05) / dt))
        ctx = contact.context() | shape | {
            "rolling_model": s.rolling_model, "tangential_reduce": s.tangential_reduce, "locked": s.sample == "locked",
            "box_half": box_half, "start_x": 0.0, "skin": r, "timestep": dt, "radius": r, "density": material.density,
            "positions": positions, "settle_steps": settle_steps, "tilt_start": settle_steps * dt,
            "tilt_rate": rate,
            "max_angle": math.radians(s.max_angle_deg), "stop_distance": 2.0 * r,
            "print_every": max(1, round(print_dt / dt)), "thermo_every": max(1, round(1.0 / dt)),
            "chunk_steps": max(1, round(math.radians(0.5) / rate / dt)),
        }
        return ctx, files

    def parse(self, run_dir: Path, s: Settings) -> dict[str, float]:
        """The tilt at which the raft has slid `slip_distance` radii, and its tangent; a slide
        that did not start from rest (`at_rest`) is not a slip."""
        m = marks(run_dir)
        if "final" not in m or "raft" not in m:
            raise RunFailed("missing_output", "the deck did not reach its final print")
        final, r = mark_values(m["final"]), mark_values(m["raft"])["radius"]
        if final["state"] != 1:
            raise RunFailed("no_slip", f"the sample had not slid at {math.degrees(final['phi']):.1f} deg")
        _, phi, disp = read_trajectory(run_dir, 3).T
        disp = disp - disp[0]
        threshold = s.slip_distance * r
        above = np.flatnonzero(np.abs(disp) > threshold)
        if len(above) == 0 or above[0] == 0:
            raise RunFailed("no_slip", "no slip in the printed trajectory")
        i = above[0]
        if disp[i] < 0:
            raise InvalidReading("at_rest", f"the sample moved {-disp[i] / r:.3g} radii up the plate at "
                                 f"{math.degrees(phi[i]):.2f} degrees of tilt")
        if math.degrees(phi[i] - phi[0]) < REST_DEG:
            raise InvalidReading("at_rest", f"the sample had slid {s.slip_distance:g} radii "
                                 f"{math.degrees(phi[i] - phi[0]):.2f} degree into the tilt, under the {REST_DEG:g} "
                                 "degree at rest needed")
        f = (threshold - disp[i - 1]) / (disp[i] - disp[i - 1])
        angle = math.degrees(phi[i - 1] + f * (phi[i] - phi[i - 1]))
        return {"slip_angle": angle, "static_friction": math.tan(math.radians(angle))}
