"""Film flakes: a film fragment as a flat rigid clump of spheres (LIGGGHTS `fix multisphere`),
or as a flexible sheet of them (`flexible`).

A flake is a square `side` wide (edge to edge) of `spheres_per_side`^2 spheres of the
material's radius r on a grid in its own plane (z = 0 in the template frame, centred on the
origin). Real film is about 10 um thick, some 100 times thinner than the spheres, so the
clump's mass is the film's, density x side^2 x `thickness`, and its inertia that of a thin
square plate; the spheres only give it a contact surface. `mass_scale` makes the flakes
that many times heavier (DEM's density scaling): the timestep grows with its square root,
and a heap of frictional flakes feels the weight only through the overlap under load
(bench/film_heap.py measures what it changes). A calibration with it holds for flakes of
the same scale.

A `flexible` flake is a sheet: its spheres carry the film's mass in equal shares and are
held by harmonic springs (`bond_style harmonic`) to their grid neighbours and diagonals,
at the film's in-plane stiffness E t, so it keeps its area but bends and folds freely (no
bending stiffness: 10 um film has almost none). Its spheres do not spin (`fix nve`): a
film element slides, it does not roll on its beads. Its spheres just touch their grid
neighbours (side = 2 r x spheres per side): this build's granular contacts ignore
`special_bonds`, so overlapping neighbours would push the sheet apart, while touching
ones meet only when the sheet is squeezed, and a sheet folded onto itself meets itself.
Debian's LIGGGHTS has no bond insertion, so the sheets are placed by `sheet_placements`
and read from a data file. The single-flake tests (slip, roll, collision) build either kind
of flake, one at a time; the cylinder lift and the film-picking pass place many. Pure functions, SI units.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_serializer, model_validator
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from ..decks import data_file
from ..materials import rayleigh_time, sphere_mass


class Flake(BaseModel):
    """Flake geometry (m) and the real film's thickness (m), which sets its mass."""
    model_config = ConfigDict(extra="forbid", frozen=True)
    side: float = Field(default=0.004, gt=0, description="edge to edge, m")
    spheres_per_side: int = Field(default=3, ge=2, le=8)
    thickness: float = Field(default=1.0e-5, gt=0, description="of the real film, m (sets the mass)")
    mass_scale: float = Field(default=1.0, ge=1.0, le=1.0e4, description="flake mass over the real film's")
    bend_deg: float = Field(default=0.0, ge=0.0, le=180.0,
                            description="the flake curled about one in-plane axis into an arc of this angle")
    flexible: bool = Field(default=False, description="a sheet of spheres held by springs")

    @model_validator(mode="after")
    def _a_sheet_takes_its_shape_from_the_heap(self):
        if self.flexible and self.bend_deg:
            raise ValueError("bend_deg is for rigid flakes: a flexible flake bends by itself")
        return self

    @model_serializer(mode="wrap")
    def _plain_flakes_keep_their_keys(self, handler):
        out = handler(self)
        for name, default in (("mass_scale", 1.0), ("bend_deg", 0.0), ("flexible", False)):
            if out.get(name) == default:
                out.pop(name)
        return out


def pitch(flake: Flake, radius_m: float) -> float:
    """Centre-to-centre spacing of the spheres (m). Raises ValueError unless the spheres
    overlap or touch (a closed sheet: another flake's sphere cannot sink between them), and
    for a flexible flake unless they touch."""
    p = (flake.side - 2.0 * radius_m) / (flake.spheres_per_side - 1)
    if flake.flexible and abs(p - 2.0 * radius_m) > 1e-6 * radius_m:
        raise ValueError(f"a flexible flake's spheres must touch: side = 2 r x spheres_per_side = "
                         f"{2.0 * radius_m * flake.spheres_per_side:.6g} m for radius {radius_m} m, not {flake.side}")
    if not 0.0 < p <= 2.0 * radius_m * (1.0 + 1e-9):      # touching, to rounding
        raise ValueError(f"a flake {flake.side} m wide of {flake.spheres_per_side} spheres per side "
                         f"needs a sphere radius between {flake.side / (2 * flake.spheres_per_side):.4g} "
                         f"and {flake.side / 2:.4g} m (touching or overlapping spheres), not {radius_m}")
    return p


def sphere_offsets(flake: Flake, radius_m: float) -> list[tuple[float, float, float]]:
    """Sphere centres (x, y, z) in the template frame (m), centred on the origin (their
    mean). A bent flake keeps the spacing along its surface: its x rows lie on a circular
    arc of `bend_deg` about the y axis, concave toward +z."""
    p, n = pitch(flake, radius_m), flake.spheres_per_side
    grid = [(i - (n - 1) / 2.0) * p for i in range(n)]
    if flake.bend_deg == 0:
        return [(x, y, 0.0) for x in grid for y in grid]
    curvature = math.radians(flake.bend_deg) / ((n - 1) * p)     # 1/m: the arc through the centres
    arc = [(math.sin(x * curvature) / curvature, (1.0 - math.cos(x * curvature)) / curvature) for x in grid]
    z_mean = sum(z for _, z in arc) / n
    return [(x, y, z - z_mean) for x, z in arc for y in grid]


def mass(flake: Flake, density_kg_m3: float) -> float:
    """The flake's mass (kg): density x side^2 x thickness x mass_scale."""
    return density_kg_m3 * flake.side ** 2 * flake.thickness * flake.mass_scale


def inertia_tensor(flake: Flake, density_kg_m3: float, radius_m: float) -> tuple[float, ...]:
    """Ixx Ixy Ixz Iyy Iyz Izz (kg m2) about the centre of mass, in the template frame (the
    order `particletemplate/multisphere inertia_tensor` takes): a thin square plate, or
    for a bent flake the film's mass shared among the sphere centres."""
    m = mass(flake, density_kg_m3)
    if flake.bend_deg == 0:
        i_in_plane = m * flake.side ** 2 / 12.0
        return (i_in_plane, 0.0, 0.0, i_in_plane, 0.0, 2.0 * i_in_plane)
    c = sphere_offsets(flake, radius_m)
    w = m / len(c)
    sums = lambda f: w * sum(f(x, y, z) for x, y, z in c)
    return (sums(lambda x, y, z: y * y + z * z), -sums(lambda x, y, z: x * y), -sums(lambda x, y, z: x * z),
            sums(lambda x, y, z: x * x + z * z), -sums(lambda x, y, z: y * z), sums(lambda x, y, z: x * x + y * y))


def bounding_radius(flake: Flake, radius_m: float) -> float:
    """Radius of the sphere around the flake's centre that holds it (m)."""
    return max(math.sqrt(x * x + y * y + z * z) for x, y, z in sphere_offsets(flake, radius_m)) + radius_m


def box_volume(flake: Flake, radius_m: float) -> float:
    """Volume a flake takes in a packing (m3): its extent in x and y times its spheres'
    2 r plus a bent flake's sag."""
    c = sphere_offsets(flake, radius_m)
    extent = lambda k: max(p[k] for p in c) - min(p[k] for p in c) + 2.0 * radius_m
    return extent(0) * extent(1) * extent(2)


def flake_rayleigh_time(flake: Flake, radius_m: float, density_kg_m3: float, shear_modulus_pa: float,
                        poisson: float) -> float:
    """Rayleigh time (s) of the flake's spheres at the clump's density spread over their
    volume (the film's mass over n^2 sphere volumes): light flakes need short timesteps.
    LIGGGHTS' check/timestep/gran reports nearly the same fraction (it uses the union volume)."""
    n_spheres = flake.spheres_per_side ** 2
    density = mass(flake, density_kg_m3) / (n_spheres * 4.0 / 3.0 * math.pi * radius_m ** 3)
    return rayleigh_time(radius_m, density, shear_modulus_pa, poisson)


#: a rigid and a flexible flake of 1 mm spheres, the `deck_variants` of the tests that take flakes
DECK_VARIANTS = {"rigid flake": {"flake": {"side": 0.005, "spheres_per_side": 3, "thickness": 1.0e-5}},
                 "flexible flake": {"flake": {"side": 0.006, "spheres_per_side": 3, "thickness": 1.0e-5,
                                              "flexible": True}}}

#: a single flake is placed by `fix insert/pack` in a cube this wide around the wanted centre
#: (m): this build refuses smaller insertion regions ("Unable to calculate region volume",
#: measured below about 1e-9 m3); a fixed insertion seed keeps the place the same every run
PLACEMENT_CUBE = 0.0011
#: the fixed prime seeds of a single-flake deck (template, distribution, insertion)
PLACEMENT_SEEDS = (15485863, 15485867, 32452843)


def deck_context(flake: Flake, radius_m: float, density_kg_m3: float) -> dict:
    """Template values of one rigid flake for `particletemplate/multisphere`: its spheres
    (x y z r each), mass and thin-plate inertia tensor."""
    if flake.flexible:
        raise ValueError("a flexible flake is a sheet of springs (sheets_data), not a multisphere template")
    spheres = [c for centre in sphere_offsets(flake, radius_m) for c in (*centre, radius_m)]
    return {"flake": True, "flake_nspheres": flake.spheres_per_side ** 2, "flake_spheres": spheres,
            "flake_mass": mass(flake, density_kg_m3),
            "flake_inertia": list(inertia_tensor(flake, density_kg_m3, radius_m))}


def flake_timestep(flake: Flake, radius_m: float, density_kg_m3: float, shear_modulus_pa: float,
                   poisson: float, fraction: float) -> float:
    """`fraction` of the flake's spheres' Rayleigh time (s), and for a sheet at most
    `sheet_timestep`."""
    dt = fraction * flake_rayleigh_time(flake, radius_m, density_kg_m3, shear_modulus_pa, poisson)
    if flake.flexible:
        dt = min(dt, sheet_timestep(flake, radius_m, density_kg_m3, shear_modulus_pa, poisson))
    return dt


def single_flake(flake: Flake, material, centre, tilt_deg: float, box, velocity=(0.0, 0.0, 0.0)
                 ) -> tuple[dict, dict[str, str]]:
    """Deck values and files placing one flake of `material` (its radius, density and
    elastic constants): its centre at `centre` (x, y, z in m), its plane turned by
    `tilt_deg` about +y (the normal (sin, 0, cos) of a plate descending toward +x), moving
    at `velocity` (m/s). A rigid flake is inserted by `fix insert/pack` in a cube around
    the centre (it lands within PLACEMENT_CUBE / 2 of it, the same place every run); a
    sheet is read from `sheets.data` in `box` (xlo xhi ylo yhi zlo zhi, m), exactly there."""
    r, density = material.radius, material.density
    if flake.flexible:
        local = Rotation.from_euler("y", tilt_deg, degrees=True).apply(np.array(sphere_offsets(flake, r)))
        context = {"flake": True, "sheets": True, "flake_nspheres": flake.spheres_per_side ** 2,
                   "springs": spring_constants(flake, r, material.shear_modulus, material.poisson),
                   "flake_velocity": list(velocity)}
        return context, {"sheets.data": sheets_data(flake, r, density, (np.asarray(centre) + local)[None], box)}
    half = PLACEMENT_CUBE / 2.0
    a = math.radians(tilt_deg) / 2.0
    return deck_context(flake, r, density) | {
        "sheets": False,
        "flake_region": [centre[0] - half, centre[0] + half, centre[1] - half, centre[1] + half,
                         centre[2] - half, centre[2] + half],
        "flake_quat": [math.cos(a), 0.0, math.sin(a), 0.0], "flake_velocity": list(velocity),
        "flake_seeds": list(PLACEMENT_SEEDS)}, {}


def sphere_mass_equivalent(flake: Flake, density_kg_m3: float) -> float:
    """The flake's mass per sphere (kg): what one sphere's contact carries when the flake
    lands flat on all of them."""
    return mass(flake, density_kg_m3) / flake.spheres_per_side ** 2


# --- flexible flakes: sheets of spheres joined by springs -----------------------------------

def sheet_bonds(flake: Flake) -> list[tuple[int, int, int]]:
    """The springs of one sheet as (kind, i, j) over its sphere indices (row-major, the
    order of `sphere_offsets`): kind 1 joins grid neighbours, kind 2 diagonal ones (they
    give the sheet its shear stiffness)."""
    n = flake.spheres_per_side
    at = lambda a, b: a * n + b
    out = []
    for a in range(n):
        for b in range(n):
            if a + 1 < n:
                out.append((1, at(a, b), at(a + 1, b)))
            if b + 1 < n:
                out.append((1, at(a, b), at(a, b + 1)))
            if a + 1 < n and b + 1 < n:
                out += [(2, at(a, b), at(a + 1, b + 1)), (2, at(a + 1, b), at(a, b + 1))]
    return out


def spring_constants(flake: Flake, radius_m: float, shear_modulus_pa: float, poisson: float) -> list[tuple[float, float]]:
    """(K, r0) of `bond_style harmonic` (energy K (r - r0)^2, J/m2 and m) for the two kinds
    of spring: a grid spring carries the film's in-plane stiffness E t (N/m, E the Young's
    modulus from G and nu, t the real film's thickness), a diagonal one half of it."""
    p = pitch(flake, radius_m)
    stiffness = 2.0 * shear_modulus_pa * (1.0 + poisson) * flake.thickness
    return [(stiffness / 2.0, p), (stiffness / 4.0, p * math.sqrt(2.0))]


def sheet_timestep(flake: Flake, radius_m: float, density_kg_m3: float, shear_modulus_pa: float,
                   poisson: float) -> float:
    """A tenth of the period (s) of a sphere on the springs that hold it (four grid and
    four diagonal ones at most), so that the springs are integrated as finely as contacts."""
    m = mass(flake, density_kg_m3) / flake.spheres_per_side ** 2
    k = sum(4.0 * 2.0 * big_k for big_k, _ in spring_constants(flake, radius_m, shear_modulus_pa, poisson))
    return 0.1 * 2.0 * math.pi * math.sqrt(m / k)


def sheets_data(flake: Flake, radius_m: float, density_kg_m3: float, centres: np.ndarray, box,
                atom_types: int = 2, atom_type: int = 1) -> str:
    """The `read_data` file of sheets whose spheres sit at `centres` (sheets, n^2, 3; m) in
    `box` (xlo xhi ylo yhi zlo zhi, m), of `atom_type` among `atom_types`: each sphere
    carries the film's mass in equal shares, every sheet its springs (`sheet_bonds`)."""
    per_sphere = mass(flake, density_kg_m3) / flake.spheres_per_side ** 2
    return data_file.bonded_spheres(tuple(box), atom_types, 2, centres, 2.0 * radius_m,
                                    per_sphere / sphere_mass(radius_m, 1.0), atom_type, sheet_bonds(flake))


def sheet_placements(flake: Flake, radius_m: float, n_flakes: int, fill_radius_m: float, bottom_m: float,
                     top_m: float, seed: int, max_tries: int = 200) -> np.ndarray:
    """Sphere centres (n_flakes, n^2, 3) of sheets at random places and orientations in
    the vertical cylinder of `fill_radius_m` about the z axis between `bottom_m` and
    `top_m`: each sheet's sphere centres inside it and no sphere of it within 2 r of
    another sheet's. Random sequential addition from `seed` (the same sheets every run); a
    ValueError when a sheet finds no room in `max_tries` tries."""
    reach = bounding_radius(flake, radius_m) - radius_m
    if fill_radius_m <= reach or top_m - bottom_m <= 2.0 * reach:
        raise ValueError("the fill region is smaller than a sheet")

    def centre(rng):
        rho = (fill_radius_m - reach) * math.sqrt(rng.uniform())
        phi = rng.uniform(0.0, 2.0 * math.pi)
        return np.array([rho * math.cos(phi), rho * math.sin(phi), rng.uniform(bottom_m + reach, top_m - reach)])
    return _random_sheets(flake, radius_m, n_flakes, centre, seed, max_tries)


def sheet_placements_in_box(flake: Flake, radius_m: float, n_flakes: int, low_m, high_m, seed: int,
                            max_tries: int = 200) -> np.ndarray:
    """As `sheet_placements`, in the box from `low_m` to `high_m` (x, y, z; m), every
    sphere of a sheet whole inside it (a box against walls)."""
    low, high = np.asarray(low_m, dtype=float), np.asarray(high_m, dtype=float)
    reach = bounding_radius(flake, radius_m)
    if (high - low <= 2.0 * reach).any():
        raise ValueError("the fill region is smaller than a sheet")
    return _random_sheets(flake, radius_m, n_flakes, lambda rng: rng.uniform(low + reach, high - reach), seed,
                          max_tries)


def _random_sheets(flake: Flake, radius_m: float, n_flakes: int, centre, seed: int, max_tries: int) -> np.ndarray:
    """Random sequential addition of sheets: `centre(rng)` draws a sheet's centre, then a
    uniformly random rotation; a sheet is kept when none of its spheres lies within 2 r of
    a sphere of the sheets kept before it."""
    rng = np.random.default_rng(seed)
    local = np.array(sphere_offsets(flake, radius_m))
    placed, tree, recent = [], None, np.empty((0, 3))
    for k in range(n_flakes):
        for _ in range(max_tries):
            at = centre(rng)
            q = rng.normal(size=4)          # a uniformly random rotation: a random unit quaternion
            spheres = at + Rotation.from_quat(q[[1, 2, 3, 0]]).apply(local)
            near = tree is not None and any(tree.query_ball_point(spheres, 2.0 * radius_m))
            if not near and len(recent):
                near = bool((np.linalg.norm(spheres[:, None] - recent[None], axis=2) < 2.0 * radius_m).any())
            if not near:
                break
        else:
            raise ValueError(f"no room for sheet {k + 1} of {n_flakes} in the fill region")
        placed.append(spheres)
        recent = np.vstack([recent, spheres])
        if len(recent) >= 64 * len(local):
            tree, recent = cKDTree(np.vstack(placed)), np.empty((0, 3))
    return np.array(placed)
