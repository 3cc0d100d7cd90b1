"""Conversion of numpy / pandas values to plain JSON types (NaN and inf -> None)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd


def plain(value):
    """Recursively turn numpy scalars/arrays, DataFrames, tuples and non-finite floats
    into dicts, lists, floats, ints, str, bool and None."""
    if isinstance(value, pd.DataFrame):
        return [plain(row) for row in value.to_dict(orient="records")]
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value
