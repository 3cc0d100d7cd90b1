"""Mohr-Coulomb failure line of direct shear rows (ASTM D3080): tau = c + sigma tan(phi),
fitted by ordinary least squares (statsmodels; Pa in; c in Pa, phi in degrees).

Standard errors are the usual OLS ones (residual variance on n - 2 degrees of freedom);
phi's follows from the slope's by the delta method, se_phi = se_slope / (1 + slope^2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import statsmodels.api as sm

#: friction angles (deg) a soil can plausibly have; outside them a warning
PLAUSIBLE_PHI_DEG = (0.0, 60.0)


@dataclass(frozen=True)
class MohrCoulomb:
    """A fitted failure line. cohesion_pa, friction_angle_deg and their standard errors;
    slope = tan(phi); residual_sd_pa: sd of the rows about the line; r_squared: None when
    every shear stress is the same; warnings: what the fit says about the rows."""
    cohesion_pa: float
    cohesion_se_pa: float
    friction_angle_deg: float
    friction_angle_se_deg: float
    slope: float
    slope_se: float
    residual_sd_pa: float
    r_squared: float | None
    n: int
    warnings: tuple[str, ...] = field(default=())


def fit(normal_stress_pa: Sequence[float], shear_stress_pa: Sequence[float]) -> MohrCoulomb:
    """OLS of shear stress at failure (Pa) on normal stress (Pa), one pair per lab row; at
    least 3 rows at 2 or more distinct normal stresses (ValueError otherwise)."""
    x = np.asarray(normal_stress_pa, dtype=float)
    y = np.asarray(shear_stress_pa, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError(f"{x.size} normal stresses but {y.size} shear stresses: give one pair per row")
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise ValueError("stresses must be finite numbers")
    n = int(x.size)
    if n < 3:
        raise ValueError(f"{n} rows: a line with standard errors needs at least 3")
    if np.unique(x).size < 2:
        raise ValueError("every row has the same normal stress: a line needs at least 2 distinct ones")
    ols = sm.OLS(y, sm.add_constant(x)).fit()
    (c, slope), (c_se, slope_se) = (float(v) for v in ols.params), (float(v) for v in ols.bse)
    phi = math.degrees(math.atan(slope))
    phi_se = math.degrees(slope_se / (1.0 + slope ** 2))
    constant = float(np.ptp(y)) == 0.0
    return MohrCoulomb(cohesion_pa=c, cohesion_se_pa=c_se, friction_angle_deg=phi, friction_angle_se_deg=phi_se,
                       slope=slope, slope_se=slope_se, residual_sd_pa=math.sqrt(ols.scale),
                       r_squared=None if constant else float(ols.rsquared), n=n,
                       warnings=tuple(_warnings(c, c_se, phi)))


def _warnings(c: float, c_se: float, phi: float) -> list[str]:
    out = []
    if c < 0:
        out.append(f"cohesion {stress_text(c)} < 0 (standard error {stress_text(c_se)}): " + (
            "zero within two standard errors, the soil behaves as cohesionless (c = 0)" if c + 2 * c_se >= 0 else
            "below zero by more than two standard errors: the rows are not all at failure (give each "
            "row's peak shear stress), or the failure envelope is curved over these normal stresses"))
    lo, hi = PLAUSIBLE_PHI_DEG
    if not lo <= phi <= hi:
        out.append(f"friction angle {phi:.1f} deg is outside {lo:g}-{hi:g} deg: shear and normal stresses "
                   "in different units, or rows paired wrongly?")
    return out


def stress_text(v_pa: float) -> str:
    """A stress for a person: 3 significant figures, in kPa from 1 kPa."""
    return f"{v_pa / 1000:.3g} kPa" if abs(v_pa) >= 1000 else f"{v_pa:.3g} Pa"
