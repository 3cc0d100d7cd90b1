"""Run table of a design: standard order, randomised run order, actual and coded values."""

from __future__ import annotations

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
