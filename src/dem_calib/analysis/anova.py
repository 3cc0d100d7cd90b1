"""ANOVA of a fitted polynomial: partial (Type III) term sums of squares, model, residual
split into lack of fit and pure error, corrected total."""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

COLUMNS = ["term", "sum_sq", "df", "mean_sq", "F", "p"]


def f_test(mean_sq: float, mean_sq_error: float, df: float, df_error: float) -> tuple[float, float]:
    """F and its upper-tail p; NaN when there is no error df or the error is zero
    (an F against zero error would claim a significance the data cannot show)."""
    if df <= 0 or df_error <= 0 or not mean_sq_error > 0:
        return np.nan, np.nan
    f = mean_sq / mean_sq_error
    return float(f), float(stats.f.sf(f, df, df_error))


def pure_error(coded: pd.DataFrame, y) -> tuple[float, int]:
    """Sum of squares and df of pure error: spread of y within groups of identical coded
    rows (replicates)."""
    y = pd.Series(np.asarray(y, dtype=float), index=coded.index)
    keys = [coded[c].round(9) for c in coded.columns]
    group_mean = y.groupby(keys).transform("mean")
    n_groups = y.groupby(keys).ngroups
    return float(((y - group_mean) ** 2).sum()), int(len(y) - n_groups)


def anova_table(fit, labels: list[str], coded: pd.DataFrame, y) -> pd.DataFrame:
    """ANOVA rows: one per term, then Model, Residual, Lack of fit, Pure error, Cor total.

    ``fit`` is a statsmodels OLS result whose exog columns are ['Intercept', *labels].
    A term's partial sum of squares is b^2 / [(X'X)^-1]_jj, the rise in residual SS when
    that term alone is dropped (Type III; equal to sequential SS for orthogonal terms).
    """
    mse = fit.ssr / fit.df_resid if fit.df_resid > 0 else np.nan
    cov = np.diag(np.asarray(fit.normalized_cov_params))
    params = np.asarray(fit.params)
    rows = []

    def add(term, ss, df, error_ms=np.nan, error_df=0):
        ms = ss / df if df > 0 else np.nan
        rows.append((term, ss, df, ms, *f_test(ms, error_ms, df, error_df)))

    for j, label in enumerate(labels, start=1):
        add(label, params[j] ** 2 / cov[j], 1, mse, fit.df_resid)
    add("Model", fit.ess, int(fit.df_model), mse, fit.df_resid)
    add("Residual", fit.ssr, int(fit.df_resid))
    ss_pe, df_pe = pure_error(coded, y)
    df_lof = int(fit.df_resid) - df_pe
    ss_lof = max(fit.ssr - ss_pe, 0.0)
    add("Lack of fit", ss_lof, df_lof, ss_pe / df_pe if df_pe else np.nan, df_pe)
    add("Pure error", ss_pe, df_pe)
    add("Cor total", fit.centered_tss, len(y) - 1)
    table = pd.DataFrame(rows, columns=COLUMNS)
    return table.astype({"df": int})
