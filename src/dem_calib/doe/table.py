"""Run table of a design: standard order, randomised run order, actual and coded values."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from .coding import to_actual


def design_table(coded, names: Sequence[str], lows, highs, seed: int) -> pd.DataFrame:
    """One row per run in standard order, with ``run_order`` a seeded random permutation.

    Columns: std_order, run_order, then for each factor ``<name>`` (actual value) and
    ``<name>_coded``. The seed makes the randomisation reproducible.
    """
    coded = np.asarray(coded, dtype=float)
    names = list(names)
    if coded.ndim != 2 or coded.shape[1] != len(names):
        raise ValueError(f"coded has {coded.shape[-1]} columns but {len(names)} names were given")
    actual = to_actual(coded, lows, highs)
    n = coded.shape[0]
    table = pd.DataFrame({"std_order": np.arange(1, n + 1),
                          "run_order": np.random.default_rng(seed).permutation(n) + 1})
    for i, name in enumerate(names):
        table[name] = actual[:, i]
        table[f"{name}_coded"] = coded[:, i]
    return table


#: significant digits of the actual values a design writes: 0.2, not 0.19999999999999996
OUTPUT_DIGITS = 12


def significant(value: float, digits: int = OUTPUT_DIGITS) -> float:
    """``value`` rounded to ``digits`` significant digits (0 and non-finite values as they are)."""
    if not math.isfinite(value) or value == 0:
        return value
    return round(value, digits - 1 - math.floor(math.log10(abs(value))))


def output_table(table: pd.DataFrame, digits: int = OUTPUT_DIGITS) -> pd.DataFrame:
    """A copy of a design table for writing and printing: every float column at ``digits``
    significant digits, so the numbers read as the values they mean (the computation keeps
    full precision; a deck renders from the unrounded table)."""
    out = table.copy()
    for column in out.columns:
        if not pd.api.types.is_float_dtype(out[column]):
            continue
        if str(column).endswith("_coded"):         # coded: at 1e-12 absolute, no -0.0
            out[column] = [round(float(v), digits) + 0.0 for v in out[column]]
        else:
            out[column] = [significant(float(v), digits) + 0.0 for v in out[column]]
    return out
