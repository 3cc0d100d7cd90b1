"""Which measurement to add: candidate measurements simulated at members of the family of
parameter sets that fit the measurements so far, ranked by how far they move across it
against their seed noise, and by how much they would narrow each parameter's 95 %
interval if the lab measured them.

The family is a sample (coded units) of the posterior on the surrogate. The candidates are
simulated at quantiles along its main (first principal) direction and at one member out
along each further direction in which the family is thick, so a family thick in two
directions is seen in both. A candidate's reading is its trend over those points, linear
across the family and curved along its main direction (weighted least squares on the
points' means: a few seeds at a few points are noisy, and a low-order trend through them
does not chase the noise); every sample of the family gets a predicted
reading, with the trend's own uncertainty (its seed noise through the fit, and its misfit
beyond the seeds where the points over-determine it). Measuring the candidate at the chosen
point (the mean of the lab's repeats) then reweights the family by the likelihood of that
reading, the trend's uncertainty added to the mean's noise (importance weights), and the
weighted intervals are what the measurement would leave. In a direction the points do not span (a family thin there) the
candidate is taken as flat: it narrows nothing there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

#: quantiles along the family's main direction at which candidates are simulated
POINT_QUANTILES = (0.05, 0.5, 0.95)
#: a further principal direction gets a point when its spread is this fraction of the main one's
THICK = 0.1
#: the quantile along such a direction at which its point lies
ACROSS = 0.9


def principal_axes(coded: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(centre, unit vectors (k, k) one per row, spread (sd) along each) of coded samples
    (n, k), the first the main direction, each signed so its largest component is positive."""
    centre = coded.mean(axis=0)
    _, s, vt = np.linalg.svd(coded - centre, full_matrices=False)
    signs = np.sign(vt[np.arange(len(vt)), np.argmax(np.abs(vt), axis=1)])
    return centre, vt * signs[:, None], s / np.sqrt(max(len(coded) - 1, 1))


def family_points(coded: np.ndarray, quantiles=POINT_QUANTILES) -> np.ndarray:
    """Members of the family (coded, one row each): the samples nearest the given quantiles
    of its main direction on that axis, then the one nearest the `ACROSS` quantile of each
    further direction whose spread is at least `THICK` of the main one's. Actual samples, so
    each point fits the measurements."""
    centre, axes, spread = principal_axes(coded)
    t = (coded - centre) @ axes.T
    nearest = lambda j, q: coded[np.argmin(((t - np.eye(len(axes))[j] * np.quantile(t[:, j], q)) ** 2).sum(axis=1))]
    rows = [nearest(0, q) for q in quantiles]
    rows += [nearest(j, ACROSS) for j in range(1, len(axes)) if spread[0] > 0 and spread[j] >= THICK * spread[0]]
    return np.array(rows)


@dataclass(frozen=True)
class Trend:
    """A reading's trend over the family: linear in the directions the points span, with a
    curvature along the family's main direction `axis` where the points pin one:
    reading = features(x) @ beta (coded x); `cov` the covariance of `beta`, `misfit_var`
    the variance of one reading about the trend beyond its seed noise."""
    origin: np.ndarray
    basis: np.ndarray           # (d, k) the directions the points span
    axis: np.ndarray | None     # the main direction, when the trend is curved along it
    beta: np.ndarray
    cov: np.ndarray
    misfit_var: float

    def features(self, x: np.ndarray) -> np.ndarray:
        d = np.atleast_2d(x) - self.origin
        cols = [np.ones(len(d)), *(d @ self.basis.T).T] + ([(d @ self.axis) ** 2] if self.axis is not None else [])
        return np.column_stack(cols)

    def at(self, x: np.ndarray) -> np.ndarray:
        return self.features(x) @ self.beta

    def difference_var(self, x: np.ndarray, chosen: np.ndarray) -> np.ndarray:
        """Variance of the trend's difference between samples `x` (n, k) and `chosen`."""
        g = self.features(x) - self.features(chosen)
        return np.einsum("ij,jk,ik->i", g, self.cov, g)


def fit_trend(points: np.ndarray, means: np.ndarray, counts: np.ndarray, seed_var: float,
              axis: np.ndarray | None = None) -> Trend:
    """The weighted least-squares trend through the points' mean readings (weights: their
    seed counts): linear in the directions the points span, flat in the others, and
    curved along `axis` (the family's main direction) when three points or more lie apart
    along it and the points leave a degree of freedom for it."""
    ok = np.isfinite(means) & (counts > 0)
    p, y, w = points[ok], means[ok], counts[ok].astype(float)
    origin = np.average(p, axis=0, weights=w)
    _, s, vt = np.linalg.svd(p - origin, full_matrices=False)
    basis = vt[s > 0.03 * s[0]] if len(s) and s[0] > 0 else vt[:0]
    along = (p - origin) @ axis if axis is not None else np.zeros(len(p))
    curved = axis is not None and len(np.unique(np.round(along, 6))) >= 3 and len(y) >= len(basis) + 2
    trend = Trend(origin, basis, axis if curved else None, np.zeros(0), np.zeros((0, 0)), 0.0)
    x = trend.features(p)
    sw = np.sqrt(w)
    beta, *_ = np.linalg.lstsq(x * sw[:, None], y * sw, rcond=None)
    dof = len(y) - x.shape[1]
    per_reading, misfit = seed_var, 0.0
    if dof > 0:
        scatter = float((w * (y - x @ beta) ** 2).sum() / dof)     # one reading's variance about the trend
        misfit = max(scatter - seed_var, 0.0)
        per_reading = max(scatter, seed_var)
    cov = per_reading * np.linalg.pinv(x.T @ (x * w[:, None]))
    return Trend(origin, basis, trend.axis, beta, cov, misfit)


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


def interval_widths(actual: pd.DataFrame, weights: np.ndarray | None = None) -> dict[str, float]:
    """Width of each column's (weighted) central 95 % interval."""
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
           points: np.ndarray, pin_fraction: float = 0.5, repeats: int = 1) -> Advice:
    """Rank one candidate. `coded` (n, k) and `actual` (n columns) are the family's
    samples; `chosen` the calibrated point (coded); `points` the coded points the candidate
    was simulated at; `candidate` holds `test`, `response`, `conditions` and `runs`, the
    simulated readings per point (a list of arrays, seed replicates); `repeats` the lab's
    repeats of the reading (its mean's noise is the seed noise over their root)."""
    runs = [np.asarray(r, dtype=float) for r in candidate["runs"]]
    runs = [r[np.isfinite(r)] for r in runs]
    means = np.array([r.mean() if len(r) else np.nan for r in runs])
    counts = np.array([len(r) for r in runs])
    dof = sum(max(len(r) - 1, 0) for r in runs)
    pooled = np.sqrt(sum(((r - r.mean()) ** 2).sum() for r in runs if len(r) > 1) / dof) if dof else np.nan
    ok = np.isfinite(means)
    # a deterministic reading has no seed noise: its span counts against a 1 % floor
    noise = max(float(pooled) if np.isfinite(pooled) else 0.0, 0.01 * float(np.nanmean(np.abs(means)) or 1.0))
    before = interval_widths(actual)
    if ok.sum() < 2:
        return Advice(candidate["test"], candidate["response"], dict(candidate.get("conditions", {})),
                      [float(m) for m in means], noise, 0.0, before, before, [])
    # the trend's uncertainty is the simulation's own scatter (none for a deterministic
    # reading), not the floor the lab's reading gets
    trend = fit_trend(points, means, counts, float(pooled) ** 2 if np.isfinite(pooled) else 0.0,
                      axis=principal_axes(coded)[1][0])
    span = float(np.ptp(trend.at(points[ok])))
    difference = trend.at(coded) - trend.at(chosen)
    var = noise ** 2 / repeats + trend.misfit_var + trend.difference_var(coded, chosen)
    weights = np.exp(-0.5 * difference ** 2 / var) / np.sqrt(var)
    after = interval_widths(actual, weights) if weights.sum() > 0 else before
    pins = [n for n in before if before[n] > 0 and after[n] < pin_fraction * before[n]]
    return Advice(candidate["test"], candidate["response"], dict(candidate.get("conditions", {})),
                  [float(m) for m in means], noise, span / noise, before, after, pins)


def rank(advice: list[Advice]) -> list[Advice]:
    """Most informative first: the largest summed relative narrowing, then the span."""
    gain = lambda a: sum(1.0 - a.width_after[n] / a.width_before[n] for n in a.width_before if a.width_before[n] > 0)
    return sorted(advice, key=lambda a: (-round(gain(a), 3), -a.z_span))


#: an advised narrowing counts as kept when the achieved width is within this factor of it
PROMISE_FACTOR = 1.5

_KEY = ("template", "material", "wall", "response")


def _same_case(a: dict, b: dict) -> bool:
    return all(a.get(k) == b.get(k) for k in _KEY) and dict(a.get("conditions") or {}) == dict(b.get("conditions") or {})


def check_promises(advised: list[dict], measured: list[dict], parameters: dict) -> list[dict]:
    """The advised candidates that are now measured, each with the 95 % interval widths it
    predicted (`width_after`) beside those the joint calibration achieved, their ratio and
    whether the prediction held within `PROMISE_FACTOR`. `advised`: candidates of an
    earlier advise.json (or rows of an earlier check: their prediction stays); `measured`:
    the campaign's measurements as {test, template, material, wall, response, conditions};
    `parameters`: calibration.json's, with `interval_95`."""
    rows, seen = [], []
    for cand in advised:
        hit = next((m for m in measured if _same_case(cand, m)), None)
        if hit is None or any(_same_case(cand, s) for s in seen):
            continue
        seen.append(cand)
        achieved = {n: float(p["interval_95"][1] - p["interval_95"][0]) for n, p in parameters.items()
                    if p.get("interval_95") and n in cand.get("width_after", {})}
        ratio = {n: w / cand["width_after"][n] if cand["width_after"][n] > 0 else float("inf")
                 for n, w in achieved.items()}
        rows.append({k: cand.get(k) for k in (*_KEY, "conditions", "rank", "width_before", "width_after")}
                    | {"test": hit["test"], "width_achieved": achieved, "ratio": ratio,
                       "as_predicted": {n: bool(1 / PROMISE_FACTOR <= r <= PROMISE_FACTOR) for n, r in ratio.items()}})
    return rows
