"""Latin hypercube: a space-filling start for a sequential design."""

from __future__ import annotations

import numpy as np
import pyDOE3


def latin_hypercube(k: int, n: int, seed: int = 0) -> np.ndarray:
    """n coded points in [-1, 1]^k, one per stratum of every factor, the maximin one of
    pyDOE3's candidates (the same seed gives the same design)."""
    if k < 1 or n < 1:
        raise ValueError("a Latin hypercube needs at least one factor and one point")
    unit = pyDOE3.lhs(k, samples=n, criterion="maximin", iterations=50, seed=seed)
    return np.asarray(2.0 * unit - 1.0, dtype=float)
