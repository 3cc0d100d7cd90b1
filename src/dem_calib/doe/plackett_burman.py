"""Plackett-Burman screening: main effects of many factors in few two-level runs.

The design keeps all N-1 orthogonal columns. Factors take the first k columns; the
unassigned (dummy) columns carry no factor, so their apparent effects are pure noise and
give the error estimate for the t tests of the real effects.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import pyDOE3
import statsmodels.api as sm


def plackett_burman(k: int) -> np.ndarray:
    """Coded PB design for ``k`` factors: N runs x (N-1) columns, N the smallest multiple
    of 4 above k and at least 12 (the 12-run design serves up to 11 factors).

    Columns k.. are dummies; keep them so that :func:`screening_effects` has error df.
    """
    if k < 1:
        raise ValueError("k must be >= 1")
    runs = max(12, 4 * (k // 4 + 1))
    design = np.asarray(pyDOE3.pbdesign(runs - 1), dtype=float)
    if design.shape[0] != runs:
        raise ValueError(f"pyDOE3 has no {runs}-run Plackett-Burman design for {k} factors")
    return design


def screening_effects(coded, y, names: Sequence[str]) -> pd.DataFrame:
    """Main effects of the named factors (first ``len(names)`` columns of ``coded``).

    effect = mean(y | +1) - mean(y | -1) = 2 x the OLS coefficient. The t and p values use
    the residual of the main-effects model, which in a full PB design is exactly the sum
    of squares of the dummy columns (error df = runs - 1 - factors). Rows are in Pareto
    order (largest |t| first); ``attrs["df_error"]`` holds the error df.
    """
    coded = np.asarray(coded, dtype=float)
    names = list(names)
    if coded.shape[1] < len(names):
        raise ValueError("more names than design columns")
    exog = sm.add_constant(pd.DataFrame(coded[:, : len(names)], columns=names), has_constant="add")
    fit = sm.OLS(np.asarray(y, dtype=float), exog).fit()
    if fit.df_resid < 1:
        raise ValueError("no dummy columns left: the effects cannot be tested")
    table = pd.DataFrame({
        "factor": names,
        "effect": 2.0 * fit.params[names].to_numpy(),
        "t": fit.tvalues[names].to_numpy(),
        "p": fit.pvalues[names].to_numpy(),
    })
    table = table.reindex(table["t"].abs().sort_values(ascending=False).index).reset_index(drop=True)
    table.attrs["df_error"] = int(fit.df_resid)
    return table
