"""Corrective steps toward the measurements, shared by the verification and the loop's
recalibration: a point checked by simulation, and while it misses, a Gauss-Newton step on
the simulator (the surfaces giving the slopes) inside the coded box, checked in turn."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.optimize import lsq_linear


@dataclass(frozen=True)
class Check:
    """A point's check by simulation."""
    misfit: float             # what the walk minimises (inf when a reading is missing)
    error: np.ndarray         # (simulated - measured) / scale per reading; nan where not simulated
    done: bool                # no further step: the point meets the measurements, or cannot be judged


def gauss_newton_step(x: np.ndarray, slopes: np.ndarray, error: np.ndarray,
                      free: np.ndarray | None = None) -> np.ndarray:
    """The coded point, inside [-1, 1] in every factor, whose linearised readings best
    remove the scaled errors. `slopes` holds d(reading / scale)/d(coded factor), a row per
    reading of `error`; factors not `free` stay. The minimum-norm step where it stays in
    the box (several factors for fewer readings move least), else the bounded least
    squares."""
    x = np.asarray(x, float)
    free = np.ones(len(x), bool) if free is None else np.asarray(free, bool)
    a = np.asarray(slopes, float)[:, free]
    dx = np.zeros(len(x))
    step = np.linalg.lstsq(a, -np.asarray(error, float), rcond=None)[0]
    if np.any(np.abs(x[free] + step) > 1.0 + 1e-12):
        step = lsq_linear(a, -np.asarray(error, float), bounds=(-1 - x[free], 1 - x[free])).x
    dx[free] = step
    return np.clip(x + dx, -1.0, 1.0)


def correct(first: np.ndarray, check: Callable[[np.ndarray, int], Check],
            slopes: Callable[[np.ndarray], np.ndarray], attempts: int, free: np.ndarray | None = None,
            log: Callable[[str], None] = lambda _: None) -> tuple[list[np.ndarray], list[Check], int]:
    """Check `first`; while the check is not done and attempts remain, step from the best
    point checked so far (`gauss_newton_step` on `slopes(x)`, rows without a slope or a
    simulated reading left out). Seed noise can make a step worse: then the next point is
    halfway back toward the best one. -> (points checked, their checks, index of the one
    with the smallest misfit)."""
    points, checks, best = [], [], None
    x = np.asarray(first, float)
    for attempt in range(attempts):
        c = check(x, attempt)
        points.append(x)
        checks.append(c)
        if c.done or attempt == attempts - 1:
            break
        if best is not None and not c.misfit < checks[best].misfit:
            x = points[best] + 0.5 * (x - points[best])
            log(f"the step made the misfit worse; halfway back, to coded {np.round(x, 3).tolist()}")
            continue
        best = attempt
        a = np.asarray(slopes(x), float)
        rows = np.isfinite(c.error) & np.all(np.isfinite(a), axis=1)
        if not rows.any() or not np.any(a[rows]):
            break
        new = gauss_newton_step(x, a[rows], c.error[rows], free)
        if np.allclose(new, x, atol=1e-3):
            log("no corrective step moves the point (the readings conflict on the surfaces)")
            break
        log(f"corrective step {attempt + 1} to coded {np.round(new, 3).tolist()}")
        x = new
    chosen = min(range(len(checks)), key=lambda i: checks[i].misfit if np.isfinite(checks[i].misfit) else np.inf)
    return points, checks, chosen
