"""Lab-side reductions: raw bench measurements to contact parameters (SI in, SI out).

These are the formulas of the reference study's Section 2.4 (Eqs. 11-16), implemented as
the physics says rather than as printed where the two differ:

- Slip (Eq. 11): a sample on a plate tilted slowly until it slides; mu_s = tan(angle).
- Roll (Eq. 12): a ball released a distance L up a slope of angle theta (height H = L sin
  theta) rolls out a distance S on the flat; mu_r = H / (L cos theta + S). This energy
  balance holds for a ball that rolls without slipping and loses nothing where the slope
  meets the floor; a simulated ball bounces there, so Eq. 12 overestimates mu_r (match
  the simulated S to the measured S instead).
- Collision (Eqs. 13-16): a particle dropped from H1 hits a plate inclined at alpha (45
  degrees in the study), flies for t2 and lands on the floor a distance S1 beyond the foot
  of the plate; the plate runs S2 along its slope from the impact point to the floor, so
  the flight drops S2 sin(alpha) and runs S2 cos(alpha) + S1 horizontally. The study's
  "collision recovery coefficient" is the speed ratio |v_rebound| / |v_impact|; the
  normal coefficient of restitution (what LIGGGHTS' `coefficientRestitution` means) is
  the ratio of the velocity components normal to the plate. They are different numbers;
  `collision` returns both.

Sign conventions of the collision: x horizontal, pointing down the plate's slope; z up.
The plate descends toward +x, its outward normal is n = (sin alpha, cos alpha) and its
down-slope tangent t = (cos alpha, -sin alpha); the particle falls along -z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

G = 9.81  # m/s2, as in the decks


def static_friction(slip_angle_deg: float) -> float:
    """Eq. 11: the static friction coefficient of a sample that slides at `slip_angle_deg`."""
    if not 0.0 <= slip_angle_deg < 90.0:
        raise ValueError(f"slip angle {slip_angle_deg} deg must be in [0, 90)")
    return math.tan(math.radians(slip_angle_deg))


def slope_height(slope_length_m: float, slope_angle_deg: float) -> float:
    """H = L sin(theta), m: the height of the release point above the floor."""
    return slope_length_m * math.sin(math.radians(slope_angle_deg))


def rolling_friction(slope_length_m: float, slope_angle_deg: float, roll_distance_m: float,
                     height_m: float | None = None) -> float:
    """Eq. 12: mu_r = H / (L cos theta + S) for a ball released L up the slope (m) that
    rolls S (m) on the flat. H defaults to L sin(theta); a given H is checked against it."""
    _check_roll_geometry(slope_length_m, slope_angle_deg, height_m)
    if roll_distance_m < 0:
        raise ValueError(f"roll distance {roll_distance_m} m must not be negative")
    h = slope_height(slope_length_m, slope_angle_deg) if height_m is None else height_m
    return h / (slope_length_m * math.cos(math.radians(slope_angle_deg)) + roll_distance_m)


def roll_distance(rolling_friction_coeff: float, slope_length_m: float, slope_angle_deg: float) -> float:
    """Eq. 12 solved for S, m: how far an ideal ball (no loss at the slope's foot, no slip)
    rolls on the flat. Infinite for mu_r = 0; zero when mu_r >= tan(theta) (it never starts)."""
    if rolling_friction_coeff < 0:
        raise ValueError("rolling friction must not be negative")
    theta = math.radians(slope_angle_deg)
    if rolling_friction_coeff == 0:
        return math.inf
    return max(0.0, slope_length_m * (math.sin(theta) / rolling_friction_coeff - math.cos(theta)))


def _check_roll_geometry(length: float, angle_deg: float, height: float | None) -> None:
    if length <= 0 or not 0 < angle_deg < 90:
        raise ValueError(f"slope length {length} m must be positive and angle {angle_deg} deg in (0, 90)")
    if height is not None:
        expected = slope_height(length, angle_deg)
        if abs(height - expected) > 0.02 * expected:
            raise ValueError(f"H = {height} m is not L sin(theta) = {expected:.4g} m: "
                             "H, L and theta describe different slopes")


def ballistic_landing(vx: float, vz: float, drop_m: float, g: float = G) -> tuple[float, float]:
    """(flight time s, horizontal run m) of a point launched at (vx, vz) m/s (z up) until
    it is `drop_m` below its start."""
    if drop_m < 0:
        raise ValueError("the drop must not be negative")
    t = (vz + math.sqrt(vz * vz + 2.0 * g * drop_m)) / g
    return t, vx * t


@dataclass(frozen=True)
class Collision:
    """A 45-degree-plate collision reduced from H1, S1, S2 and t2 (SI; see module doc).

    impact_speed: sqrt(2 g H1) (Eq. 14 with Eq. 13). rebound_vx, rebound_vz: the rebound
    velocity from Eqs. 15-16 (x down-slope horizontal, z up; the study's V_By is
    -rebound_vz). speed_ratio: |v_rebound| / |v_impact|, the study's coefficient.
    restitution: normal rebound speed / normal impact speed, LIGGGHTS' coefficient.
    tangential_ratio: the same for the down-slope components. warnings: what is
    physically inconsistent in the inputs (empty when they describe a possible flight).
    """
    impact_speed: float
    fall_time: float
    rebound_vx: float
    rebound_vz: float
    rebound_speed: float
    speed_ratio: float
    restitution: float
    tangential_ratio: float
    warnings: tuple[str, ...] = field(default=())


def collision(drop_height_m: float, landing_distance_m: float, plate_length_m: float,
              flight_time_s: float, plate_angle_deg: float = 45.0,
              fall_time_s: float | None = None, g: float = G) -> Collision:
    """Eqs. 13-16 with the correct geometry: restitution and speed ratio of a drop from
    H1 = `drop_height_m` onto a plate of `plate_angle_deg`, landing S1 =
    `landing_distance_m` beyond the plate's foot after t2 = `flight_time_s`; the plate
    runs S2 = `plate_length_m` along its slope from the impact point to the floor.

    Eq. 15 is V_Bx = (S2 cos(alpha) + S1) / t2 (the study writes L + S1, L the horizontal
    run of the plate); Eq. 16 is S2 sin(alpha) = V_By t2 + g t2^2 / 2 (V_By downward). A
    measured `fall_time_s` (the study's t1) is checked against sqrt(2 H1 / g).
    """
    if drop_height_m <= 0 or plate_length_m <= 0 or flight_time_s <= 0:
        raise ValueError("H1, S2 and t2 must be positive")
    if not 0 < plate_angle_deg < 90:
        raise ValueError(f"plate angle {plate_angle_deg} deg must be in (0, 90)")
    a = math.radians(plate_angle_deg)
    v_in = math.sqrt(2.0 * g * drop_height_m)
    t1 = v_in / g
    drop = plate_length_m * math.sin(a)
    run = plate_length_m * math.cos(a) + landing_distance_m
    vx = run / flight_time_s
    vz = -(drop - 0.5 * g * flight_time_s ** 2) / flight_time_s
    vn = vx * math.sin(a) + vz * math.cos(a)          # along the outward normal
    vt = vx * math.cos(a) - vz * math.sin(a)          # down the slope
    speed = math.hypot(vx, vz)
    e_n = vn / (v_in * math.cos(a))
    warnings = []
    if fall_time_s is not None and abs(fall_time_s - t1) > 0.05 * t1:
        warnings.append(f"measured fall time {fall_time_s:.3g} s is not sqrt(2 H1/g) = {t1:.3g} s")
    if vn <= 0:
        warnings.append("the rebound velocity points into the plate: S1 and t2 do not fit a rebound")
    elif e_n > 1:
        warnings.append(f"normal restitution {e_n:.3g} > 1: the rebound gains energy")
    if speed > v_in:
        warnings.append(f"speed ratio {speed / v_in:.3g} > 1: the rebound gains energy")
    if vt < 0 or vt > v_in * math.sin(a):
        warnings.append(f"down-slope rebound speed {vt:.3g} m/s is outside [0, {v_in * math.sin(a):.3g}]: "
                        "friction cannot do that")
    if vn > 0 and not clears_plate(vx, vn, plate_length_m, plate_angle_deg, g):
        warnings.append("the flight would hit the plate again before passing its foot")
    if landing_distance_m < 0:
        warnings.append("S1 < 0: the particle landed on the plate, not beyond it")
    return Collision(impact_speed=v_in, fall_time=t1, rebound_vx=vx, rebound_vz=vz, rebound_speed=speed,
                     speed_ratio=speed / v_in, restitution=e_n, tangential_ratio=vt / (v_in * math.sin(a)),
                     warnings=tuple(warnings))


def collision_landing(restitution: float, tangential_ratio: float, drop_height_m: float,
                      plate_length_m: float, plate_angle_deg: float = 45.0,
                      g: float = G) -> tuple[float, float, bool]:
    """Forward model of the collision: (S1 m, t2 s, clears) for a point particle whose
    normal and down-slope velocity components are scaled by `restitution` and
    `tangential_ratio`. S1 is measured from the plate's foot. `clears` is False when the
    flight comes back to the plate before passing its foot (a second impact, which this
    ballistic model ignores: S1 and t2 are then those of a plate that is not there)."""
    a = math.radians(plate_angle_deg)
    v_in = math.sqrt(2.0 * g * drop_height_m)
    vn, vt = restitution * v_in * math.cos(a), tangential_ratio * v_in * math.sin(a)
    vx = vn * math.sin(a) + vt * math.cos(a)
    vz = vn * math.cos(a) - vt * math.sin(a)
    t2, run = ballistic_landing(vx, vz, plate_length_m * math.sin(a), g)
    return run - plate_length_m * math.cos(a), t2, clears_plate(vx, vn, plate_length_m, plate_angle_deg, g)


def clears_plate(vx: float, vn: float, plate_length_m: float, plate_angle_deg: float = 45.0,
                 g: float = G) -> bool:
    """Whether a rebound with horizontal speed `vx` and normal speed `vn` (m/s) passes the
    plate's foot before its normal distance vn t - g cos(alpha) t^2 / 2 returns to zero."""
    a = math.radians(plate_angle_deg)
    if vn <= 0:
        return False
    t_foot = plate_length_m * math.cos(a) / vx if vx > 0 else math.inf
    return t_foot < 2.0 * vn / (g * math.cos(a))
