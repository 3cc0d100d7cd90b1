"""Intrinsic material properties and contact-pair values as LIGGGHTS needs them (SI)."""

from __future__ import annotations

import math

#: LIGGGHTS refuses Young's moduli outside [5e6, 1e9] Pa unless told soft/hard particles
SOFT_LIMIT_PA = 5e6
HARD_LIMIT_PA = 1e9
#: LIGGGHTS' Hertz model stops unless 0.05 < restitution <= 1
MIN_RESTITUTION = 0.05


def youngs_modulus(shear_modulus_pa: float, poisson: float) -> float:
    """Young's modulus E = 2 G (1 + nu), Pa."""
    return 2.0 * shear_modulus_pa * (1.0 + poisson)


def rayleigh_time(radius_m: float, density_kg_m3: float, shear_modulus_pa: float,
                  poisson: float) -> float:
    """Rayleigh time T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766), s: the timestep scale."""
    return math.pi * radius_m * math.sqrt(density_kg_m3 / shear_modulus_pa) / (0.1631 * poisson + 0.8766)


def sphere_mass(radius_m: float, density_kg_m3: float) -> float:
    """Mass of a sphere, kg."""
    return density_kg_m3 * 4.0 / 3.0 * math.pi * radius_m ** 3


def edem_to_liggghts_rolling(mu_r_edem: float, particle_particle: bool) -> float:
    """Convert an EDEM rolling-friction coefficient to LIGGGHTS' convention.

    LIGGGHTS limits the rolling torque by mu_r |Fn| R* with R* = R1 R2 / (R1 + R2), which is
    R/2 for two equal spheres; EDEM uses the particle radius R. A particle-particle value
    therefore doubles; particle-wall contacts (R* = R) need no factor.
    """
    return 2.0 * mu_r_edem if particle_particle else mu_r_edem


def liggghts_to_edem_rolling(mu_r_liggghts: float, particle_particle: bool) -> float:
    """The inverse of `edem_to_liggghts_rolling`."""
    return mu_r_liggghts / 2.0 if particle_particle else mu_r_liggghts


def rolling_in(pair: str, value: float, given: str, wanted: str) -> float:
    """A rolling friction of `pair` ('soil-soil', 'soil-steel') given in the convention
    `given` ('liggghts' or 'edem'), in the convention `wanted`: the one conversion every
    deck, table, card and chained campaign goes through."""
    a, _, b = pair.partition("-")
    if given == wanted:
        return float(value)
    convert = edem_to_liggghts_rolling if wanted == "liggghts" else liggghts_to_edem_rolling
    return convert(float(value), particle_particle=(a == b))


def prime_seed(index: int) -> int:
    """A distinct prime seed above 10,000 for every index (LIGGGHTS insists on primes).

    The first prime at or above 10,007 + 300 index: prime gaps stay below 300 under 1e8,
    so different indices never share a seed.
    """
    return next_prime(10_006 + 300 * index)


def seed_index(seed: int) -> int | None:
    """The index whose `prime_seed` is `seed`, or None (the inverse of `prime_seed`)."""
    index = (seed - 10_007) // 300
    return index if index >= 0 and prime_seed(index) == seed else None


def next_prime(n: int) -> int:
    """The first prime above n."""
    candidate = n + 1
    while not _is_prime(candidate):
        candidate += 1
    return candidate


def _is_prime(n: int) -> bool:
    return n > 1 and n % 2 == 1 and all(n % d for d in range(3, int(n ** 0.5) + 1, 2))
