"""Linear map between coded units (-1 = low, +1 = high) and actual parameter values.

Designs and response surfaces live in coded units so that coefficients are comparable
across factors; decks need actual values. Both functions broadcast per column: ``low`` and
``high`` are scalars or one value per factor (last axis of the array).
"""

from __future__ import annotations

import numpy as np


def _centre_half(low, high) -> tuple[np.ndarray, np.ndarray]:
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    if np.any(high <= low):
        raise ValueError(f"every high must exceed its low (low={low}, high={high})")
    return (high + low) / 2.0, (high - low) / 2.0


def to_actual(coded, low, high) -> np.ndarray:
    """Coded values -> actual values (coded -1 -> low, +1 -> high)."""
    centre, half = _centre_half(low, high)
    return centre + np.asarray(coded, dtype=float) * half


def to_coded(actual, low, high) -> np.ndarray:
    """Actual values -> coded values (inverse of :func:`to_actual`)."""
    centre, half = _centre_half(low, high)
    return (np.asarray(actual, dtype=float) - centre) / half
