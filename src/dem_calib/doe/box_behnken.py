"""Box-Behnken design: three levels per factor, no corner runs, fits a full quadratic."""

from __future__ import annotations

import numpy as np
import pyDOE3


def box_behnken(k: int, centre_points: int) -> np.ndarray:
    """Coded Box-Behnken design for ``k >= 3`` factors with ``centre_points`` centre runs.

    Design-Expert's default for three factors is 5 centre points (17 runs). Replicated
    centre runs only estimate pure error if the simulations differ (insertion seed).
    """
    if k < 3:
        raise ValueError("a Box-Behnken design needs at least 3 factors; use a face-centred "
                         "central composite design for 2")
    if centre_points < 0:
        raise ValueError("centre_points must be >= 0")
    return np.asarray(pyDOE3.bbdesign(k, center=centre_points), dtype=float)
