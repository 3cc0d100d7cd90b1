"""LIGGGHTS data files (`read_data`) of bonded spheres, for `atom_style hybrid sphere molecular`.

Written from numbers only, like the meshes, so a data file is part of a run's hash and no
user text reaches the simulator through it. Lengths in m, densities in kg/m3.
"""

from __future__ import annotations

import numpy as np


def bonded_spheres(box: tuple[float, float, float, float, float, float], atom_types: int, bond_types: int,
                   centres: np.ndarray, diameter_m: float, density_kg_m3: float, atom_type: int,
                   bonds: list[tuple[int, int, int]]) -> str:
    """A data file of molecules of spheres: `centres` (molecules, spheres, 3), every sphere
    of `diameter_m`, `density_kg_m3` and `atom_type`; `bonds` (kind, i, j) over a
    molecule's sphere indices, repeated in every molecule. Atoms are numbered from 1,
    molecule by molecule; `box` is xlo xhi ylo yhi zlo zhi."""
    n_mol, per, _ = centres.shape
    lines = ["dem-calib bonded spheres", "", f"{n_mol * per} atoms", f"{n_mol * len(bonds)} bonds",
             f"{atom_types} atom types", f"{bond_types} bond types", "",
             f"{box[0]:.9g} {box[1]:.9g} xlo xhi", f"{box[2]:.9g} {box[3]:.9g} ylo yhi",
             f"{box[4]:.9g} {box[5]:.9g} zlo zhi", "", "Atoms", ""]
    # hybrid sphere molecular: atom-ID atom-type x y z diameter density molecule-ID
    for m in range(n_mol):
        for i, (x, y, z) in enumerate(centres[m]):
            lines.append(f"{m * per + i + 1} {atom_type} {x:.9g} {y:.9g} {z:.9g} {diameter_m:.9g} "
                         f"{density_kg_m3:.9g} {m + 1}")
    lines += ["", "Bonds", ""]
    for m in range(n_mol):
        for k, (kind, i, j) in enumerate(bonds):
            lines.append(f"{m * len(bonds) + k + 1} {kind} {m * per + i + 1} {m * per + j + 1}")
    return "\n".join(lines) + "\n"
