"""Path of steepest ascent (or descent) of a first-order model, in coded units."""

from __future__ import annotations

import numpy as np


def ascent_path(coefficients: dict[str, float], base_step: float, n_steps: int,
                direction: int = +1, centre=None) -> np.ndarray:
    """Coded points along the steepest-ascent path of ``sum(b_i x_i)``.

    Each step moves factor i by ``direction * base_step * b_i / max|b|``: the factor with
    the largest |coefficient| moves ``base_step`` coded units per step, the others in
    proportion. ``direction=-1`` descends. Columns follow the order of ``coefficients``;
    row 0 is ``centre`` (default the design centre), rows 1..n_steps the steps.
    """
    if direction not in (+1, -1):
        raise ValueError("direction must be +1 or -1")
    if n_steps < 1 or base_step <= 0:
        raise ValueError("n_steps must be >= 1 and base_step > 0")
    slopes = np.array(list(coefficients.values()), dtype=float)
    largest = np.max(np.abs(slopes)) if slopes.size else 0.0
    if largest == 0:
        raise ValueError("all coefficients are zero: there is no ascent direction")
    start = np.zeros(slopes.size) if centre is None else np.asarray(centre, dtype=float)
    step = direction * base_step * slopes / largest
    return start + np.arange(n_steps + 1)[:, None] * step


def best_step(path, responses, target: float) -> int:
    """Index of the path point whose response is nearest ``target`` (NaN responses skipped)."""
    responses = np.asarray(responses, dtype=float)
    if len(responses) != len(path):
        raise ValueError("one response per path point is needed")
    return int(np.nanargmin(np.abs(responses - target)))
