"""Which measurement to add: candidate measurements simulated at points spread along the
family of parameter sets that fit the measurements so far, ranked by how far they move
along it against their seed noise, and by how much they would narrow each parameter's
95 % interval if the lab measured them.

The family is a sample (coded units) of the posterior on the surrogate. Its main extent
is its first principal direction; the points are quantiles along it. A candidate's
reading is taken as its straight-line trend along that direction (fitted to the points'
means: a few seeds at a few points are noisy, and a line through them does not chase the
noise), so every sample of the family gets a predicted reading; measuring the candidate
then reweights the family by the likelihood of that reading at the chosen point
(importance weights), and the weighted intervals are what the measurement would leave.
Off the main direction the candidate's sensitivity is not simulated: `width_after` is
what it would leave of the family's main extent, an optimistic bound where the family is
thick in another direction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

#: quantiles along the family's main direction at which candidates are simulated
POINT_QUANTILES = (0.05, 0.5, 0.95)


def main_direction(coded: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(centre, unit vector) of the first principal direction of coded samples (n, k)."""
    centre = coded.mean(axis=0)
    _, _, vt = np.linalg.svd(coded - centre, full_matrices=False)
    v = vt[0]
    return centre, v * np.sign(v[np.argmax(np.abs(v))])


def family_points(coded: np.ndarray, quantiles=POINT_QUANTILES) -> np.ndarray:
    """Members of the family at the given quantiles of its main direction (coded, one row
    per quantile): actual samples, so each point fits the measurements."""
    centre, v = main_direction(coded)
    t = (coded - centre) @ v
    return np.array([coded[np.argmin(np.abs(t - np.quantile(t, q)))] for q in quantiles])


@dataclass(frozen=True)
class Advice:
    """One candidate measurement ranked: `z_span` is the span of its trend over the points in
    units of its seed standard deviation; `width_after` the 95 % interval widths (actual
    units) the family would keep if it were measured at the chosen point, `pins` the
    parameters it would narrow to under `pin_fraction` of their width now."""
    test: str
    response: str
    conditions: dict
    means: list[float]
    seed_std: float
    z_span: float
    width_before: dict[str, float]
    width_after: dict[str, float]
    pins: list[str]

    def to_dict(self) -> dict:
        r = lambda v: float(f"{v:.4g}")
        return {"test": self.test, "response": self.response, "conditions": self.conditions,
                "means": [r(m) for m in self.means], "seed_std": r(self.seed_std), "z_span": r(self.z_span),
                "pins": self.pins, "width_before": {k: r(v) for k, v in self.width_before.items()},
                "width_after": {k: r(v) for k, v in self.width_after.items()}}


def _interval_widths(actual: pd.DataFrame, weights: np.ndarray | None = None) -> dict[str, float]:
    out = {}
    for name in actual.columns:
        x = actual[name].to_numpy()
        if weights is None:
            lo, hi = np.percentile(x, [2.5, 97.5])
        else:
            order = np.argsort(x)
            cdf = np.cumsum(weights[order]) / weights.sum()
            lo, hi = np.interp([0.025, 0.975], cdf, x[order])
        out[name] = float(hi - lo)
    return out


def advise(coded: np.ndarray, actual: pd.DataFrame, chosen: np.ndarray, candidate: dict,
           points: np.ndarray, pin_fraction: float = 0.5) -> Advice:
    """Rank one candidate. `coded` (n, k) and `actual` (n columns) are the family's
    samples; `chosen` the calibrated point (coded); `points` the coded points the candidate
    was simulated at; `candidate` holds `test`, `response`, `conditions` and `runs`, the
    simulated readings per point (a list of arrays, seed replicates)."""
    runs = [np.asarray(r, dtype=float) for r in candidate["runs"]]
    runs = [r[np.isfinite(r)] for r in runs]
    means = np.array([r.mean() if len(r) else np.nan for r in runs])
    dof = sum(max(len(r) - 1, 0) for r in runs)
    pooled = np.sqrt(sum(((r - r.mean()) ** 2).sum() for r in runs if len(r) > 1) / dof) if dof else np.nan
    ok = np.isfinite(means)
    # a deterministic reading has no seed noise: its span counts against a 1 % floor
    noise = max(float(pooled) if np.isfinite(pooled) else 0.0, 0.01 * float(np.nanmean(np.abs(means)) or 1.0))
    before = _interval_widths(actual)
    centre, v = main_direction(coded)
    t_points, t_samples = (points - centre) @ v, (coded - centre) @ v
    slope, intercept = np.polyfit(t_points[ok], means[ok], 1) if ok.sum() > 1 else (0.0, float(np.nanmean(means)))
    span = abs(slope) * float(np.ptp(t_points[ok])) if ok.sum() > 1 else 0.0
    predicted = intercept + slope * t_samples
    at_chosen = float(intercept + slope * ((chosen - centre) @ v))
    weights = np.exp(-0.5 * ((predicted - at_chosen) / noise) ** 2)
    after = _interval_widths(actual, weights) if weights.sum() > 0 else before
    pins = [n for n in before if before[n] > 0 and after[n] < pin_fraction * before[n]]
    return Advice(candidate["test"], candidate["response"], dict(candidate.get("conditions", {})),
                  [float(m) for m in means], noise, span / noise, before, after, pins)


def rank(advice: list[Advice]) -> list[Advice]:
    """Most informative first: the largest summed relative narrowing, then the span."""
    gain = lambda a: sum(1.0 - a.width_after[n] / a.width_before[n] for n in a.width_before if a.width_before[n] > 0)
    return sorted(advice, key=lambda a: (-round(gain(a), 3), -a.z_span))
