"""Synthetic heaps of known angle and LIGGGHTS-format dumps of them, and the check of an
invalid reading (for unit tests)."""

import numpy as np
import pytest

from dem_calib.benchtests.base import remedy
from dem_calib.benchtests.common import InvalidReading

RADIUS = 1e-3
BASE_Z = 0.01
CAP = 4e-3  # radius of the rounded top of a synthetic heap


def make_heap(angle_deg, r_foot=0.05, angle2_deg=None, base_radius=None, seed=0):
    """Grains (radius 1 mm) on a jittered lattice under a cone with a rounded top.

    angle2_deg sets a different slope on the x > 0 side. A finite plate (base_radius) drops
    the grains beyond its edge to below the plate; a few loose grains sit on the surface.
    Returns x, y, z (m).
    """
    rng = np.random.default_rng(seed)
    d = 2 * RADIUS
    tan = np.tan(np.radians(angle_deg))
    height = r_foot * tan
    g = np.arange(-r_foot, r_foot + d, d)
    layers = np.arange(0, height, d)
    X, Y, Z = np.meshgrid(g, g, layers, indexing="ij")
    # each lattice column gets a random height phase, so the surface is not a staircase
    Z = Z + rng.uniform(0, d, (g.size, g.size, 1)) + BASE_Z + RADIUS
    X, Y, Z = (a.ravel() + rng.uniform(-0.15, 0.15, a.size) * d for a in (X, Y, Z))
    tan_local = tan if angle2_deg is None else np.where(X > 0, np.tan(np.radians(angle2_deg)), tan)
    r, cap = np.hypot(X, Y), CAP  # parabolic rounded top for r < CAP, a cone outside
    surface = BASE_Z + height - tan_local * np.where(r < cap, r**2 / (2 * cap) + cap / 2, r)
    inside = Z + RADIUS <= surface
    X, Y, Z, surface = X[inside], Y[inside], Z[inside], surface[inside]
    loose = rng.choice(X.size, 5, replace=False)  # grains resting on top of the surface
    X, Y, Z = np.r_[X, X[loose]], np.r_[Y, Y[loose]], np.r_[Z, surface[loose] + RADIUS]
    if base_radius is not None:
        Z = np.where(np.hypot(X, Y) > base_radius, BASE_Z - 0.03, Z)  # fell off the plate
    return X, Y, Z


def dump_text(timestep, x, y, z, ids):
    lines = [
        "ITEM: TIMESTEP", str(timestep),
        "ITEM: NUMBER OF ATOMS", str(len(x)),
        "ITEM: BOX BOUNDS pp pp ff", "-0.06 0.06", "-0.06 0.06", "-0.05 0.1",
        "ITEM: ATOMS id type x y z vx vy vz radius",
    ]
    lines += [f"{i} 1 {a:.6e} {b:.6e} {c:.6e} 0 0 0 {RADIUS}" for i, a, b, c in zip(ids, x, y, z)]
    return "\n".join(lines) + "\n"


def assert_invalid_reading(test, run_dir, settings, condition, *words):
    """`test.read` of the run fails as `invalid_reading` on `condition`: its reason names
    the condition, carries `words` (the numbers) and ends with what to change."""
    with pytest.raises(InvalidReading) as err:
        test.read(run_dir, settings)
    e = err.value
    assert e.kind == "invalid_reading" and e.condition == condition, e
    assert e.reason.startswith(f"{condition}: ") and e.reason.endswith("; " + remedy(test.validity[condition])), e
    for w in words:
        assert w in e.reason, (w, e.reason)
    return e
