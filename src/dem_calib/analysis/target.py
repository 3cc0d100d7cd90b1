"""Inverse use of response surfaces: which coded factor settings give the measured value.

With k factors and one response the points that hit a target form a (k-1)-dimensional
set, so "the" calibrated point is a choice. :func:`solve_target` reports the whole set
(sampled), its extent per factor, the factors the target cannot identify, and the point
picked by a stated rule; if the target is outside what the box can give it says so and
which way the ranges should move. :func:`solve_targets` combines several responses.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product

import numpy as np
from scipy import optimize

from ._json import plain
from .response_surface import ResponseSurface

RULES = {
    "nearest_centre": "Of all points in the coded box whose prediction equals the target, "
                      "the one nearest the design centre (smallest Euclidean norm in coded units).",
}


@dataclass(frozen=True, eq=False)
class TargetSolution:
    """Result of :func:`solve_target`; all points in coded units, factors in column order.

    ``point`` is the chosen solution, or the best reachable point when ``reachable`` is
    False (then ``direction`` gives, per factor, +1/-1 to shift its range up/down and 0
    where moving it does not help). ``samples`` are points of the solution set, ``extent``
    its min/max per factor, ``unidentified`` the factors whose extent covers more than
    ``span_fraction`` of [-1, 1]. ``interval`` is the prediction interval at ``point``.
    """

    names: list[str]
    target: float
    reachable: bool
    rule: str
    rule_description: str
    point: np.ndarray
    predicted: float
    interval: tuple[float, float]
    alpha: float
    gradient: np.ndarray
    box_range: tuple[float, float]
    samples: np.ndarray
    extent: dict[str, tuple[float, float]]
    unidentified: list[str]
    direction: dict[str, int] | None
    #: {target label: why the solution does not reach it}, as MultiTargetSolution's
    misses: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return plain({f: getattr(self, f) for f in self.__dataclass_fields__})

    def summary(self) -> dict:
        """The solution set for calibration.json."""
        return {"extent_coded": self.extent, "unidentified": self.unidentified,
                "gradient_coded": [float(g) for g in self.gradient], "samples": len(self.samples),
                "direction_if_unreachable": self.direction, "surface_range": list(self.box_range)}


@dataclass(frozen=True, eq=False)
class MultiTargetSolution:
    """Result of :func:`solve_targets`: the coded point minimising the weighted sum of
    squared standardised errors (prediction - target) / scale, with per-response
    predictions, standardised errors and prediction intervals. ``reachable``: every
    standardised error within 1; ``misses``: {response: why it is not} for each that is
    not (:func:`why_missed`); ``unidentified``: factors that move along a direction no
    response sees (a near-null singular vector of the scaled Jacobian at the point)."""

    names: list[str]
    point: np.ndarray
    targets: dict[str, float]
    weights: dict[str, float]
    predicted: dict[str, float]
    standardized_errors: dict[str, float]
    intervals: dict[str, tuple[float, float]]
    objective: float
    rule: str
    rule_description: str
    reachable: bool = True
    unidentified: list[str] = field(default_factory=list)
    singular_values: list[float] = field(default_factory=list)
    misses: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return plain({f: getattr(self, f) for f in self.__dataclass_fields__})

    def summary(self) -> dict:
        """The joint solution for calibration.json."""
        return plain({"targets": self.targets, "predicted": self.predicted,
                      "standardized_errors": self.standardized_errors, "intervals": self.intervals,
                      "objective": self.objective, "unidentified": self.unidentified,
                      "misses": self.misses, "jacobian_singular_values": self.singular_values})


def solve_target(surface: ResponseSurface, target: float, rule: str = "nearest_centre",
                 n_samples: int = 100, seed: int = 0, alpha: float = 0.05,
                 span_fraction: float = 0.5, label: str = "target") -> TargetSolution:
    """Solve ``surface.predict(x) == target`` for x in [-1, 1]^k (see module docstring);
    `label` names the target in ``misses``."""
    if rule not in RULES:
        raise ValueError(f"rule must be one of {sorted(RULES)}, not {rule!r}")
    k = len(surface.names)
    rng = np.random.default_rng(seed)
    starts = _starts(k, rng, 20)
    low_value, low_point = _extreme(surface, +1, starts)
    high_value, high_point = _extreme(surface, -1, starts)
    tol = 1e-6 * max(1.0, abs(target), high_value - low_value)
    reachable = low_value - tol <= target <= high_value + tol
    samples = np.empty((0, k))
    extent, unidentified, direction = {}, [], None
    if reachable:
        level = {"type": "eq", "fun": lambda x: surface.predict(x)[0] - target,
                 "jac": surface.gradient}
        samples = _on_level(rng.uniform(-1, 1, (n_samples, k)), level, tol)
        if len(samples) == 0:  # only an extreme touches the target
            samples = np.array([low_point if target - low_value < high_value - target else high_point])
        by_norm = samples[np.argsort(np.linalg.norm(samples, axis=1))[:5]]
        point = _best(lambda x: x @ x, lambda x: 2 * x, by_norm, level, tol, samples)
        for i, name in enumerate(surface.names):
            e = np.eye(k)[i]  # minimise, then maximise, x_i over the solution set
            low = _best(lambda x, e=e: x @ e, lambda x, e=e: e,
                        samples[[samples[:, i].argmin()]], level, tol, samples)[i]
            high = _best(lambda x, e=e: -x @ e, lambda x, e=e: -e,
                         samples[[samples[:, i].argmax()]], level, tol, samples)[i]
            extent[name] = (float(low), float(high))
            if high - low > 2 * span_fraction:
                unidentified.append(name)
    else:
        below = target < low_value
        point = low_point if below else high_point
        side = -1.0 if below else +1.0
        grad = surface.gradient(point)
        at_bound = np.abs(point) > 1 - 1e-6
        moves = np.where(at_bound & (np.sign(grad) * side * np.sign(point) > 0), np.sign(point), 0)
        direction = dict(zip(surface.names, map(int, moves)))
    lo, hi = surface.prediction_interval(point, alpha=alpha)
    return TargetSolution(
        names=surface.names, target=float(target), reachable=bool(reachable), rule=rule,
        rule_description=RULES[rule], point=point, predicted=float(surface.predict(point)[0]),
        interval=(float(lo[0]), float(hi[0])), alpha=alpha, gradient=surface.gradient(point),
        box_range=(low_value, high_value), samples=samples, extent=extent,
        unidentified=unidentified, direction=direction,
        misses={} if reachable else {label: f"outside what the ranges give (its surface spans "
                                            f"{low_value:.4g} to {high_value:.4g})"})


def solve_targets(surfaces: dict[str, ResponseSurface], targets: dict[str, float],
                  weights: dict[str, float] | None = None, n_starts: int = 50, seed: int = 0,
                  alpha: float = 0.05, scales: dict[str, float] | None = None,
                  null_fraction: float = 0.05) -> MultiTargetSolution:
    """Several responses at once: minimise sum_r w_r ((y_r(x) - t_r) / s_r)^2 over the
    coded box, s_r `scales[r]` (default the residual std dev of surface r); among
    (near-)equal minima take the point nearest the centre. All surfaces must share the
    same factors. Singular values under `null_fraction` of the largest count as null."""
    names = {tuple(s.names) for s in surfaces.values()}
    if len(names) != 1 or set(targets) != set(surfaces):
        raise ValueError("surfaces must share their factors and each needs one target")
    weights = {r: 1.0 for r in surfaces} if weights is None else dict(weights)
    scale = {r: s.std_dev for r, s in surfaces.items()} if scales is None else dict(scales)
    if not all(np.isfinite(v) and v > 0 for v in scale.values()):
        raise ValueError("every surface needs a positive residual std dev to standardise errors")

    def objective(x):
        z = [(surfaces[r].predict(x)[0] - targets[r]) / scale[r] for r in surfaces]
        return float(sum(weights[r] * zr ** 2 for r, zr in zip(surfaces, z)))

    def jac(x):
        return sum(2 * weights[r] * (surfaces[r].predict(x)[0] - targets[r]) / scale[r] ** 2
                   * surfaces[r].gradient(x) for r in surfaces)

    k = len(next(iter(names)))
    starts = _starts(k, np.random.default_rng(seed), n_starts)
    fits = [optimize.minimize(objective, x0, jac=jac, method="L-BFGS-B", bounds=[(-1, 1)] * k)
            for x0 in starts]
    best = min(fits, key=lambda f: f.fun)
    floor = {"type": "ineq", "fun": lambda x: best.fun + 1e-8 * (1 + best.fun) - objective(x),
             "jac": lambda x: -jac(x)}
    near = optimize.minimize(lambda x: x @ x, best.x, jac=lambda x: 2 * x, method="SLSQP",
                             bounds=[(-1, 1)] * k, constraints=[floor])
    point = near.x if near.success and floor["fun"](near.x) >= -1e-9 else best.x
    predicted = {r: float(s.predict(point)[0]) for r, s in surfaces.items()}
    intervals = {}
    for r, s in surfaces.items():
        lo, hi = s.prediction_interval(point, alpha=alpha)
        intervals[r] = (float(lo[0]), float(hi[0]))
    z = {r: (predicted[r] - targets[r]) / scale[r] for r in surfaces}
    jacobian = np.array([surfaces[r].gradient(point) / scale[r] for r in surfaces])
    u, sv, vt = np.linalg.svd(jacobian)
    null = [vt[i] for i in range(len(vt)) if i >= len(sv) or sv[i] < null_fraction * sv.max()]
    factors = list(next(iter(names)))
    unidentified = [f for i, f in enumerate(factors) if any(abs(v[i]) > 0.5 for v in null)]
    misses = {r: why_missed(surfaces[r], targets[r], scale[r], starts) for r in surfaces if abs(z[r]) > 1.0}
    return MultiTargetSolution(
        names=factors, point=point, targets=dict(targets), weights=weights,
        predicted=predicted, standardized_errors=z,
        intervals=intervals, objective=objective(point), rule="nearest_centre",
        rule_description="Minimum weighted sum of squared standardised errors; among equal "
                         "minima, the point nearest the design centre.",
        reachable=bool(all(abs(v) <= 1.0 for v in z.values())), unidentified=unidentified,
        singular_values=[float(v) for v in sv], misses=misses)


def why_missed(surface, target: float, scale: float, starts=None) -> str:
    """Why a joint solution misses `target` by more than `scale`, in a sentence: outside
    what the surface gives anywhere in the box, or reachable alone and so pulled away by
    the other targets (the surfaces disagree); and, for a polynomial, where it does not fit
    its own runs (lack of fit, or a residual sd above the reading's scale)."""
    starts = _starts(len(surface.names), np.random.default_rng(0), 20) if starts is None else starts
    low, high = _extreme(surface, +1, starts)[0], _extreme(surface, -1, starts)[0]
    if low <= target <= high:
        why = "reachable alone, so the other targets pull the point away (the surfaces disagree)"
    else:
        why = f"outside what the ranges give (its surface spans {low:.4g} to {high:.4g})"
    if isinstance(surface, ResponseSurface):
        lof = surface.anova.set_index("term").loc["Lack of fit", "p"]
        if np.isfinite(lof) and lof < surface.alpha:
            why += f"; its {surface.model} surface shows lack of fit (p = {lof:.2g})"
        elif surface.std_dev > scale:
            why += (f"; its {surface.model} surface misses its own runs by {surface.std_dev:.3g} (residual sd), "
                    f"more than the reading's scale {scale:.3g}")
    return why


def _starts(k: int, rng, n: int) -> np.ndarray:
    """Centre, the corners (when few) and random points of the coded box."""
    corners = np.array(list(product((-1.0, 1.0), repeat=k))) if k <= 6 else np.empty((0, k))
    return np.vstack([np.zeros((1, k)), corners, rng.uniform(-1, 1, (n, k))])


def _extreme(surface, sign: int, starts) -> tuple[float, np.ndarray]:
    """Minimum (sign=+1) or maximum (sign=-1) prediction over the box, multi-start."""
    fits = [optimize.minimize(lambda x: sign * surface.predict(x)[0], x0,
                              jac=lambda x: sign * surface.gradient(x), method="L-BFGS-B",
                              bounds=[(-1, 1)] * len(x0)) for x0 in starts]
    best = min(fits, key=lambda f: f.fun)
    return float(sign * best.fun), np.clip(best.x, -1, 1)


def _feasible(x, level, tol) -> bool:
    return bool(np.all(np.abs(x) <= 1 + 1e-9) and abs(level["fun"](x)) <= tol)


def _on_level(starts, level, tol) -> np.ndarray:
    """Project each start onto the target level set (nearest point, inside the box)."""
    points = []
    for x0 in starts:
        fit = optimize.minimize(lambda x: (x - x0) @ (x - x0), x0, jac=lambda x: 2 * (x - x0),
                                method="SLSQP", bounds=[(-1, 1)] * len(x0), constraints=[level])
        if _feasible(fit.x, level, tol):
            points.append(np.clip(fit.x, -1, 1))
    return np.array(points).reshape(-1, len(starts[0]))


def _best(fun, jac, starts, level, tol, fallback) -> np.ndarray:
    """Minimise ``fun`` on the level set inside the box from several starts; the best
    feasible result, or the best of ``fallback`` points if no run converges."""
    candidates = list(fallback)
    for x0 in starts:
        fit = optimize.minimize(fun, x0, jac=jac, method="SLSQP",
                                bounds=[(-1, 1)] * len(x0), constraints=[level])
        if _feasible(fit.x, level, tol):
            candidates.append(np.clip(fit.x, -1, 1))
    return min(candidates, key=fun)
