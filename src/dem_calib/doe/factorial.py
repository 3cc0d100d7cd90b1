"""Full factorial designs in coded units."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyDOE3


def full_factorial(k: int) -> np.ndarray:
    """Two-level full factorial (2**k runs, levels -1/+1)."""
    if k < 1:
        raise ValueError("k must be >= 1")
    return np.asarray(pyDOE3.ff2n(k), dtype=float)


def multilevel_factorial(levels: Sequence[int]) -> np.ndarray:
    """Full factorial with ``levels[i]`` equally spaced levels of factor i, coded to [-1, 1].

    The first factor changes fastest (pyDOE3.fullfact order).
    """
    levels = np.asarray(levels, dtype=int)
    if levels.ndim != 1 or np.any(levels < 2):
        raise ValueError("every factor needs at least 2 levels")
    index = np.asarray(pyDOE3.fullfact(list(levels)), dtype=float)
    return 2.0 * index / (levels - 1) - 1.0
