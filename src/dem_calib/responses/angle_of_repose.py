"""Angle of repose and shape readings of a settled heap (funnel or cylinder-lift test).

Pure functions on particle arrays, SI units in (m), degrees out. Method (`heap_angle`):

1. Keep grains whose centre is not below the plate surface `base_z` (grains that fell off
   the plate lie lower) and, on a finite plate, within `base_radius` of the axis.
2. Heap axis: the median (x, y) of the bottom layer (unless `axis` is given).
3. Cylindrical coordinates about the axis; `n_sectors` azimuthal sectors, each cut into
   radial bins of `bin_diameters` grain diameters (narrower on a small heap, so that the
   fit range holds at least 5 bins).
4. Free surface: a height map of the highest grain top (z + radius) in every square column
   of `column_diameters` grain diameters; the surface point of a bin is the median radius
   and height of its columns, so one grain sitting on top does not lift it, and its depth
   below the true surface does not change with the bin's population (which grows with r).
5. In each sector a Theil-Sen line through the surface points between `fit_range`
   fractions of R98 (the radius holding 98 % of the grains): this excludes the rounded cap
   at the axis and the toe. Sector angle = atan(-slope); the heap's angle is their mean and
   the spread their standard deviation.

A heap truncated by a finite plate has its toe at the plate edge: the slope fit is
unaffected, but R98 (and so runout and atan(H/R98)) is then set by the plate; `truncated`
flags this.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.stats import theilslopes


class TooFewGrains(ValueError):
    """Fewer grains on the plate than a heap reading needs: `count` of `needed`."""

    def __init__(self, message: str, count: int, needed: int):
        self.count, self.needed = count, needed
        super().__init__(message)


@dataclass(frozen=True)
class SectorProfile:
    """Free-surface points of one azimuthal sector and the line fitted to them.

    theta_deg: sector bounds (degrees from +x about the axis). r, height: surface points,
    radius from the axis and height above the plate (m), for every bin. slope (-),
    intercept (m): the fitted line height = intercept + slope * r within the fit range.
    """

    theta_deg: tuple[float, float]
    r: tuple[float, ...]
    height: tuple[float, ...]
    slope: float
    intercept: float
    angle_deg: float


@dataclass(frozen=True)
class HeapAngle:
    """Readings of one heap.

    angle_deg: mean slope angle over sectors; angle_std_deg: standard deviation between
    sectors; height: top of the heap above the plate (m; the median of the three highest
    column tops, so one grain sitting on the apex does not count); r98: radius holding 98 %
    of the grains (m); height_angle_deg: atan(height / r98); n_particles: grains used;
    axis: heap axis (x, y) (m); fit_range: (r_lo, r_hi) of the slope fit (m); truncated:
    r98 lies within one radial bin of the finite plate's edge, so r98 is the plate's.
    """

    angle_deg: float
    angle_std_deg: float
    sector_angles_deg: tuple[float, ...]
    height: float
    r98: float
    height_angle_deg: float
    n_particles: int
    axis: tuple[float, float]
    fit_range: tuple[float, float]
    truncated: bool
    sectors: tuple[SectorProfile, ...]


def heap_angle(
    x,
    y,
    z,
    radius,
    base_z: float,
    base_radius: float | None = None,
    n_sectors: int = 8,
    *,
    fit_range: tuple[float, float] = (0.2, 0.85),
    bin_diameters: float = 2.0,
    column_diameters: float = 1.5,
    min_particles: int = 200,
    axis: tuple[float, float] | None = None,
) -> HeapAngle:
    """Measure the angle of repose, height and R98 of a heap (see the module docstring).

    x, y, z: grain centres (m); radius: per grain or one value (m); base_z: height of the
    plate surface (m); base_radius: plate radius (m) about the axis for a finite plate (pass
    `axis` as the plate centre if the heap may sit off-centre). Raises ValueError
    on bad input, TooFewGrains (a ValueError) for a heap too small to measure (fewer than
    `min_particles` grains on the plate). A sector with fewer than 3 surface points in its
    fit range gives no slope; with fewer than half the sectors fitted the angle is NaN,
    while the height, R98, height angle and grain count, which need no slope, remain.
    """
    x, y, z = (np.asarray(a, dtype=float).ravel() for a in (x, y, z))
    rad = np.asarray(radius, dtype=float)
    rad = np.full(x.shape, float(rad)) if rad.ndim == 0 else rad.ravel()
    if not (x.shape == y.shape == z.shape == rad.shape):
        raise ValueError("x, y, z and radius must have the same length")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise ValueError("particle coordinates must be finite")
    if np.any(rad <= 0):
        raise ValueError("particle radii must be positive")
    if int(n_sectors) != n_sectors or n_sectors < 1:
        raise ValueError(f"n_sectors must be a positive integer, got {n_sectors}")
    lo_frac, hi_frac = fit_range
    if not 0 <= lo_frac < hi_frac <= 1:
        raise ValueError(f"fit_range must satisfy 0 <= lo < hi <= 1, got {fit_range}")

    keep = z >= base_z
    if keep.sum() < min_particles:
        raise TooFewGrains(
            f"too few particles for a heap: {int(keep.sum())} above the plate at z={base_z} m "
            f"(need at least {min_particles})", int(keep.sum()), min_particles
        )
    x, y, z, rad = x[keep], y[keep], z[keep], rad[keep]
    diameter = 2.0 * float(np.median(rad))
    if axis is None:
        bottom = z - rad <= base_z + 0.5 * diameter
        if not bottom.any():
            raise ValueError(f"no grain rests on the plate at z={base_z} m: check base_z")
        axis = (float(np.median(x[bottom])), float(np.median(y[bottom])))
    r = np.hypot(x - axis[0], y - axis[1])
    if base_radius is not None:
        on_plate = r <= base_radius + rad
        r, z, rad = r[on_plate], z[on_plate], rad[on_plate]
        x, y = x[on_plate], y[on_plate]
        if r.size < min_particles:
            raise TooFewGrains(
                f"too few particles for a heap: {r.size} on the plate of radius {base_radius} m "
                f"(need at least {min_particles})", int(r.size), min_particles
            )
    r98 = float(np.quantile(r, 0.98))
    r_lo, r_hi = lo_frac * r98, hi_frac * r98
    width = min(bin_diameters * diameter, (r_hi - r_lo) / 5)  # >= 5 bins in the fit range
    tops = _column_tops(x - axis[0], y - axis[1], z + rad - base_z, column_diameters * diameter,
                        width, n_sectors)
    surface = tops.groupby(["sector", "bin"])[["r", "top"]].median().reset_index()

    sectors = []
    for j in range(n_sectors):
        pts = surface[surface["sector"] == j]
        in_fit = (pts["r"] >= r_lo) & (pts["r"] <= r_hi)
        if in_fit.sum() < 3:
            continue
        slope, intercept, _, _ = theilslopes(pts["top"][in_fit], pts["r"][in_fit])
        sectors.append(SectorProfile(
            theta_deg=(j * 360.0 / n_sectors, (j + 1) * 360.0 / n_sectors),
            r=tuple(pts["r"].tolist()),
            height=tuple(pts["top"].tolist()),
            slope=float(slope),
            intercept=float(intercept),
            angle_deg=float(np.degrees(np.arctan(-slope))),
        ))

    angles = np.array([s.angle_deg for s in sectors])
    sloped = len(sectors) >= (n_sectors + 1) // 2
    height = float(tops["top"].nlargest(3).median())  # robust to one grain sitting on top
    return HeapAngle(
        angle_deg=float(angles.mean()) if sloped else float("nan"),
        angle_std_deg=(float(angles.std(ddof=1)) if len(angles) > 1 else 0.0) if sloped else float("nan"),
        sector_angles_deg=tuple(angles.tolist()),
        height=height,
        r98=r98,
        height_angle_deg=float(np.degrees(np.arctan2(height, r98))),
        n_particles=int(r.size),
        axis=(float(axis[0]), float(axis[1])),
        fit_range=(r_lo, r_hi),
        truncated=base_radius is not None and r98 >= base_radius - width,
        sectors=tuple(sectors),
    )


def runout(r98: float, tube_radius: float) -> float:
    """Runout of a cylinder-lift heap: R98 over the tube radius (dimensionless)."""
    if tube_radius <= 0:
        raise ValueError(f"tube_radius must be positive, got {tube_radius}")
    return r98 / tube_radius


def _column_tops(dx, dy, top, column, width, n_sectors) -> pd.DataFrame:
    """Height map: the highest grain of every square column (side `column`, m), with its
    r, top (height above the plate), sector and radial bin (of `width`, m).

    Fixed-area columns, not a top-k per bin: a bin's population grows with r along the
    sector's arc, and the k-th highest of more grains sits nearer the surface, which
    would flatten the fitted slope.
    """
    grains = pd.DataFrame({
        "col_i": np.floor(dx / column).astype(int),
        "col_j": np.floor(dy / column).astype(int),
        "r": np.hypot(dx, dy),
        "theta": np.mod(np.arctan2(dy, dx), 2 * np.pi),
        "top": top,
    })
    tops = grains.loc[grains.groupby(["col_i", "col_j"])["top"].idxmax()]
    return tops.assign(
        sector=np.minimum((tops["theta"] // (2 * np.pi / n_sectors)).astype(int), n_sectors - 1),
        bin=(tops["r"] // width).astype(int),
    )
