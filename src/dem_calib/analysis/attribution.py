"""Misfit and attribution, pure maths on residuals and simulated sensitivities.

Residuals r = measured - simulated are scaled by the combined noise of the measured mean
and the simulated mean. Sensitivities are simulated differences per probe step (the same
seeds as the base runs, so that seed noise largely cancels). A candidate effect is scored
by how much of the scaled misfit a bounded Gauss-Newton step explains when the declared
parameters may move too, penalised by 2 per added parameter (AIC).
"""

from __future__ import annotations

import numpy as np
from scipy import stats
from scipy.optimize import lsq_linear

#: chi-square units charged for each parameter an effect adds (Akaike)
PENALTY_PER_PARAMETER = 2.0


def combined_sigma(measured_std, measured_n, sim_std, sim_n) -> np.ndarray:
    """Standard error of (measured mean - simulated mean): sqrt(s_m^2/n_m + s_s^2/n_s).
    A missing measurement std counts as zero (only the simulation's noise is known)."""
    sm = np.nan_to_num(np.asarray(measured_std, float)) ** 2 / np.asarray(measured_n, float)
    ss = np.nan_to_num(np.asarray(sim_std, float)) ** 2 / np.asarray(sim_n, float)
    sigma = np.sqrt(sm + ss)
    return np.where(sigma > 0, sigma, np.nan)


def misfit(z, fitted: int) -> dict:
    """Chi-square test of scaled residuals z: is the misfit larger than the noise?
    `fitted` constraints were used up by the calibration (df = len(z) - fitted, >= 1)."""
    z = np.asarray(z, float)
    df = max(1, len(z) - fitted)
    statistic = float(np.sum(z ** 2))
    return {"statistic": statistic, "df": int(df), "p": float(stats.chi2.sf(statistic, df))}


def stats_within(chi2_value: float, df: int, alpha: float) -> bool:
    """Whether a chi-square value is what noise alone gives (p >= alpha)."""
    return bool(stats.chi2.sf(chi2_value, max(df, 1)) >= alpha)


def _fit(a: np.ndarray, b: np.ndarray, lower, upper) -> tuple[np.ndarray, float]:
    """Bounded least squares min ||a x - b||^2; (x, chi-square left)."""
    if a.shape[1] == 0:
        return np.zeros(0), float(b @ b)
    res = lsq_linear(a, b, bounds=(lower, upper))
    left = b - a @ res.x
    return res.x, float(left @ left)


def score(r, sigma, declared: np.ndarray, declared_bounds, column=None, column_bounds=(0.0, 1.0),
          fixed_step: bool = False) -> dict:
    """Gauss-Newton step of the declared parameters (columns of `declared`, residual change
    per probe step) with or without the candidate `column`; bounds in probe steps.

    fixed_step: the candidate is a switch, taken whole (step 1) or not at all.
    Returns chi2 before any step, chi2 with declared only, chi2 with the candidate, the
    steps, the drop it explains, its p (chi-square, 1 df) and the penalised score.
    """
    r, sigma = np.asarray(r, float), np.asarray(sigma, float)
    b = r / sigma
    a_d = np.asarray(declared, float).reshape(len(r), -1) / sigma[:, None]
    lo_d, hi_d = (np.asarray(x, float) for x in zip(*declared_bounds)) if len(declared_bounds) else (np.zeros(0), np.zeros(0))
    x_d, chi2_declared = _fit(a_d, b, lo_d, hi_d)
    out = {"chi2_start": float(b @ b), "chi2_declared_only": chi2_declared,
           "declared_steps_without": x_d.tolist()}
    if column is None:
        return out
    c = np.asarray(column, float) / sigma
    if fixed_step:
        x_d2, chi2_with = _fit(a_d, b - c, lo_d, hi_d)
        step = 1.0
    else:
        x, chi2_with = _fit(np.column_stack([a_d, c]), b, np.append(lo_d, column_bounds[0]),
                            np.append(hi_d, column_bounds[1]))
        x_d2, step = x[:-1], float(x[-1])
    drop = chi2_declared - chi2_with
    out |= {"chi2_with": chi2_with, "explained": drop, "step": step, "declared_steps": x_d2.tolist(),
            "p": float(stats.chi2.sf(max(drop, 0.0), 1)), "score": drop - PENALTY_PER_PARAMETER}
    return out
