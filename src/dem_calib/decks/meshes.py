"""Triangle meshes for bench-test walls, written as ASCII STL (lengths in m).

Meshes are generated from numbers only, so their content is part of a run's hash and no
user text can reach the simulator through a file name or a path.
"""

from __future__ import annotations

import numpy as np

Triangles = np.ndarray  # shape (n, 3, 3): n triangles of three xyz vertices


def disk(radius: float, z: float, segments: int = 64) -> Triangles:
    """A horizontal disk of `radius` at height `z`, normals up (a plate)."""
    phi = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    rim = np.stack([radius * np.cos(phi), radius * np.sin(phi), np.full_like(phi, z)], axis=1)
    centre = np.array([0.0, 0.0, z])
    return np.array([[centre, rim[i], rim[i + 1]] for i in range(segments)])


def annulus(r_inner: float, r_outer: float, z: float, segments: int = 64, rings: int = 4) -> Triangles:
    """A horizontal ring (a disk with a central hole of `r_inner`) at height `z`, normals up
    (a silo floor with its orifice). The inner rim has the vertices of `disk(r_inner, z,
    segments)`, so a disk closing the hole meets it edge to edge; `rings` radial bands keep
    the triangles from growing long and thin."""
    if not 0.0 < r_inner < r_outer:
        raise ValueError(f"annulus radii must satisfy 0 < r_inner < r_outer, got {r_inner}, {r_outer}")
    phi = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    ring = lambda r: np.stack([r * np.cos(phi), r * np.sin(phi), np.full_like(phi, z)], axis=1)
    radii = np.linspace(r_inner, r_outer, rings + 1)
    tris = []
    for a, b in zip(radii[:-1], radii[1:]):
        lo, hi = ring(a), ring(b)
        for i in range(segments):
            tris.append([lo[i], hi[i], hi[i + 1]])
            tris.append([lo[i], hi[i + 1], lo[i + 1]])
    return np.array(tris)


def frustum(r_bottom: float, r_top: float, z_bottom: float, z_top: float,
            segments: int = 64) -> Triangles:
    """The open lateral surface of a cone frustum around the z axis (a funnel or tube)."""
    phi = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    ring = lambda r, z: np.stack([r * np.cos(phi), r * np.sin(phi), np.full_like(phi, z)], axis=1)
    lo, hi = ring(r_bottom, z_bottom), ring(r_top, z_top)
    tris = []
    for i in range(segments):
        tris.append([lo[i], lo[i + 1], hi[i + 1]])
        tris.append([lo[i], hi[i + 1], hi[i]])
    return np.array(tris)


def to_stl(triangles: Triangles, name: str = "mesh") -> str:
    """ASCII STL text for `triangles`, normals from the vertex order."""
    lines = [f"solid {name}"]
    for a, b, c in triangles:
        n = np.cross(b - a, c - a)
        norm = np.linalg.norm(n)
        n = n / norm if norm > 0 else n
        lines.append(f"  facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}")
        lines.append("    outer loop")
        for v in (a, b, c):
            lines.append(f"      vertex {v[0]:.9e} {v[1]:.9e} {v[2]:.9e}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"


def parallelogram(origin, u, v) -> Triangles:
    """The flat parallelogram origin + a u + b v (0 <= a, b <= 1) as two triangles, normal
    along u x v (an inclined plate or a strip)."""
    o, u, v = (np.asarray(p, dtype=float) for p in (origin, u, v))
    return np.array([[o, o + u, o + u + v], [o, o + u + v, o + v]])


def rectangle(x0: float, x1: float, y0: float, y1: float, z: float) -> Triangles:
    """The horizontal rectangle x0..x1, y0..y1 at height `z`, normal up."""
    return parallelogram((x0, y0, z), (x1 - x0, 0.0, 0.0), (0.0, y1 - y0, 0.0))


def square_ring(half_width: float, z_bottom: float, z_top: float, rim_width: float = 0.0,
                rim_z: float | None = None) -> Triangles:
    """The four vertical walls of a square box of inner `half_width` around the z axis
    from `z_bottom` to `z_top`, and, if `rim_width` > 0, a flat square frame `rim_width`
    wide outside them at `rim_z` (a shear box half's wall thickness at the shear plane)."""
    a, h = half_width, z_top - z_bottom
    tris = [parallelogram((-a, -a, z_bottom), (2 * a, 0.0, 0.0), (0.0, 0.0, h)),
            parallelogram((a, -a, z_bottom), (0.0, 2 * a, 0.0), (0.0, 0.0, h)),
            parallelogram((a, a, z_bottom), (-2 * a, 0.0, 0.0), (0.0, 0.0, h)),
            parallelogram((-a, a, z_bottom), (0.0, -2 * a, 0.0), (0.0, 0.0, h))]
    if rim_width > 0:
        b, z = a + rim_width, z_top if rim_z is None else rim_z
        tris += [rectangle(-b, b, a, b, z), rectangle(-b, b, -b, -a, z),
                 rectangle(-b, -a, -a, a, z), rectangle(a, b, -a, a, z)]
    return np.concatenate(tris)
