"""Identification: the family of parameter sets consistent with every measurement.

With fewer (or weaker) measurements than calibrated parameters a calibration's answer is
a set, not a point. :func:`family` samples the posterior of the coded parameters on the
response-surface surrogate with an affine-invariant ensemble MCMC (emcee), so curved
valleys (e.g. a heap angle that depends on mu + mu_r^2) are sampled as they are, not
linearised. It reports a 95 % interval per parameter (actual units) and calls a
parameter identified only when that interval is narrow against its range.

Model (all responses in their own units, parameters in coded units x in [-1, 1]^k):

* prior: uniform on the coded box [-1, 1]^k (the design's region; nothing is
  extrapolated), zero outside;
* likelihood: independent Gaussians, one per measurement m,
  ``y_m ~ N(f_m(x), v_m(x))`` with ``v_m(x) = se_m^2 + x'Cov_m x + d_m^2 [+ sigma_seed_m^2 / r]``
  (see :func:`likelihood_variance`), including its ``-0.5 log(2 pi v)`` normalisation
  because v depends on x; Cov_m at the seed noise as measured where the fit's residual
  is smaller (:func:`pooled_seed_std`), d_m the surrogate's own error
  (:func:`model_error_std`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ._json import plain
from .response_surface import ResponseSurface
from .terms import model_matrix

#: default: identified when the 95 % interval is narrower than this fraction of the range
IDENTIFIED_FRACTION = 0.5
PRIOR = "uniform on the coded box [-1, 1]^k (each parameter uniform over its range)"
UNITS = {"cohesion": "J/m3"}   # the other calibrated properties are dimensionless


def measurement_se(measurement) -> float:
    """Standard error of a measured mean from ``(value, std)`` or ``(value, std, n)``:
    ``std`` when no n is given (it is then taken to be the standard error already),
    ``std / sqrt(n)`` with n; 0 when std is None (the measurement is taken as exact)."""
    _, std, n = _unpack(measurement)
    if std is None:
        return 0.0
    return float(std) / np.sqrt(n) if n else float(std)


def pure_error_std(surface: ResponseSurface) -> float | None:
    """Seed-to-seed standard deviation from the surface's pure error (replicated design
    points), or None when no point is replicated."""
    row = surface.anova.set_index("term").loc["Pure error"]
    return float(np.sqrt(row["sum_sq"] / row["df"])) if row["df"] > 0 else None


def likelihood_variance(surface: ResponseSurface, coded, se: float = 0.0,
                        replicates: int | None = None,
                        seed_std: float | None = None) -> np.ndarray:
    """Variance (response units^2) of measured minus predicted at coded points (n x k).

    Sum of

    * ``se^2``: the measurement's standard error (lab scatter of the mean);
    * ``x' Cov x``: the surrogate's prediction variance, i.e. the variance of the fitted
      mean at x from the OLS coefficient covariance (statsmodels ``se_mean^2``). The
      residual variance behind Cov includes seed scatter and any lack of fit, so the
      uncertainty of the surrogate's estimate of the *expected* simulated response is
      fully here;
    * ``sigma_seed^2 / r`` only when ``replicates`` r is given: use it when the claim is
      that the mean of r new seed replicates at x (the verification runs) will match the
      measurement, rather than the expected simulated response. ``sigma_seed`` is
      ``seed_std`` if given (e.g. :func:`pure_error_std`), else the surface's residual
      std dev. By default (None) it is left out: a calibration matches the expected
      simulated response to the measured mean, and adding it would double count seed
      scatter already in the surrogate variance and widen the family.

    The surrogate's errors at different x are correlated (shared coefficients); this
    pointwise variance ignores that, which is the usual approximation.
    """
    x = surface._points(coded)
    exog = model_matrix(x, surface.terms)
    cov = np.asarray(surface.ols.cov_params(), dtype=float)
    var = se ** 2 + np.einsum("ij,jk,ik->i", exog, cov, exog)
    if replicates is not None:
        sigma = surface.std_dev if seed_std is None else seed_std
        var = var + sigma ** 2 / replicates
    return var


def pooled_seed_std(groups, surface=None) -> float | None:
    """The seed noise as measured (response units): the std of seed replicates pooled over
    `groups` (arrays of runs at one point each, e.g. the verification's replicates) and the
    pure error of `surface` (its replicated design points); None when nothing is
    replicated."""
    groups = [np.asarray(g, dtype=float) for g in groups if len(g) > 1]
    ss = sum(float(np.sum((g - g.mean()) ** 2)) for g in groups)
    df = sum(len(g) - 1 for g in groups)
    if isinstance(surface, ResponseSurface):
        row = surface.anova.set_index("term").loc["Pure error"]
        if row["df"] > 0:
            ss, df = ss + float(row["sum_sq"]), df + int(row["df"])
    return float(np.sqrt(ss / df)) if df > 0 else None


def model_error_std(surface: ResponseSurface, points=(), seed_std: float | None = None) -> float:
    """The surrogate's own error (response units), beyond what noise explains: the larger
    of its leave-one-out error over the design (PRESS / n against s^2 mean(1 / (1 - h)),
    what noise alone gives) and its misses at simulated points (`points`: (coded point,
    simulated values) each, e.g. the verification's; the squared miss of their mean
    against s^2 / n and the prediction's variance; a point as coded values in the
    surface's factor order or a one-row frame with its factor names), s^2 the larger of the residual and
    the seed variance. A quadratic on a response that is not one, or on so few runs that
    its residual understates the noise, gets the error it shows; 0 where it shows none."""
    s2 = max(surface.std_dev ** 2 if np.isfinite(surface.std_dev) else 0.0, (seed_std or 0.0) ** 2)
    out = []
    if surface.press is not None and surface.ols.df_resid > 0:
        out.append(surface.press / len(surface.y) - s2 * float(np.mean(1.0 / (1.0 - surface.leverage))))
    for coded, values in points:
        values = np.asarray(values, dtype=float)
        if len(values) == 0:
            continue
        coded = coded if isinstance(coded, pd.DataFrame) else np.atleast_2d(np.asarray(coded, dtype=float))
        miss = float(values.mean() - surface.predict(coded)[0])
        scale = s2 / surface.std_dev ** 2 if surface.std_dev > 0 else 1.0
        out.append(miss ** 2 - s2 / len(values) - scale * float(likelihood_variance(surface, coded)[0]))
    return float(np.sqrt(max([0.0, *out])))


def surrogate_noise(surface: ResponseSurface, points=()) -> tuple[float | None, float]:
    """(seed noise or None, the surrogate's own error) of a polynomial surface, both in
    response units, as its replicated design points and simulated `points` ((coded point,
    simulated values) each) show them: :func:`pooled_seed_std`, :func:`model_error_std`."""
    seed = pooled_seed_std([values for _, values in points], surface)
    return seed, model_error_std(surface, points, seed)


@dataclass(frozen=True, eq=False)
class Family:
    """Posterior sample of the calibrated parameters (:func:`family`).

    ``samples``: one row per draw, a column per parameter in actual units, ``<name>_coded``
    in coded units and ``log_prob``. ``interval_95`` (2.5 and 97.5 percentiles) and
    ``median`` are in actual units; ``identified[name]`` is whether the interval is
    narrower than ``identified_fraction`` of the parameter's range (``width_fraction``) and
    not cut by one of its bounds (``cut_by_bound[name]``: 'low', 'high' or None).
    ``diagnostics``: walkers, steps, burn-in, thinning, seed, mean acceptance fraction and
    integrated autocorrelation time per parameter (steps; ``autocorr_reliable`` when the
    kept chain is longer than 50 times it).
    """

    names: list[str]
    lows: np.ndarray
    highs: np.ndarray
    samples: pd.DataFrame
    interval_95: dict[str, tuple[float, float]]
    median: dict[str, float]
    width_fraction: dict[str, float]
    identified: dict[str, bool]
    identified_fraction: float
    measurements: dict[str, dict]
    diagnostics: dict = field(default_factory=dict)
    prior: str = PRIOR
    cut_by_bound: dict[str, str | None] = field(default_factory=dict)

    @property
    def acceptance_fraction(self) -> float:
        return self.diagnostics["acceptance_fraction"]

    @property
    def autocorr_time(self) -> dict[str, float] | None:
        return self.diagnostics.get("autocorr_time")

    @property
    def unidentified(self) -> list[str]:
        return [n for n in self.names if not self.identified[n]]

    def coded(self) -> np.ndarray:
        """The draws in coded units (n x k)."""
        return self.samples[[f"{n}_coded" for n in self.names]].to_numpy()

    def to_dict(self) -> dict:
        """JSON-ready summary for calibration.json (the draws go to family.csv)."""
        return plain({
            "parameters": {n: {"interval_95": list(self.interval_95[n]), "median": self.median[n],
                               "width_fraction": self.width_fraction[n],
                               "identified": self.identified[n], "cut_by_bound": self.cut_by_bound.get(n),
                               "range": [self.lows[i], self.highs[i]]}
                           for i, n in enumerate(self.names)},
            "identified_fraction": self.identified_fraction, "unidentified": self.unidentified,
            "prior": self.prior, "measurements": self.measurements,
            "n_samples": len(self.samples), "diagnostics": self.diagnostics})


def family(surfaces: dict[str, ResponseSurface], measurements: dict[str, tuple],
           names, lows, highs, *, replicates: int | None = None,
           seed_std: dict[str, float] | None = None,
           noise_std: dict[str, float] | None = None, model_std: dict[str, float] | None = None,
           identified_fraction: float = IDENTIFIED_FRACTION, n_walkers: int | None = None,
           n_steps: int = 2000, burn: int = 500, thin: int | None = None,
           max_steps: int = 10000, seed: int = 0) -> Family:
    """Sample the parameters consistent with every measurement on the surrogate.

    ``surfaces``: {label: ResponseSurface, or a surrogate with
    ``mean_and_latent_variance`` such as a Gaussian process} fitted in coded units over the factors
    ``names`` (any column order); ``measurements``: {label: (value, std) or (value, std, n)}
    in the response's units, ``std`` the standard error of the mean (or the std of n
    repeats when n is given; None for none); only measured labels are used. ``lows``,
    ``highs``: the factors' ranges in actual units (coded -1 / +1). ``replicates``,
    ``seed_std``: see :func:`likelihood_variance` (default: no separate seed term).
    ``noise_std``: {label: the seed noise as measured (:func:`pooled_seed_std`)}; a
    polynomial surface's prediction variance is taken at it where its residual, on few
    degrees of freedom, is smaller. ``model_std``: {label: the surrogate's own error
    (:func:`model_error_std`)}, added to the likelihood variance everywhere, so the
    family is not narrower than the surrogate is right.

    Prior and likelihood are in the module docstring. Sampler: emcee's ensemble sampler
    with differential-evolution moves (80 % DE, 20 % DE snooker, good at long and curved
    valleys), ``n_walkers`` (default max(32, 8k)) started by sampling-importance-resampling
    20,000 uniform points of the box (so they begin spread over the whole family, every
    branch of it), ``burn`` steps discarded, thinned by ``thin`` (default half the largest
    autocorrelation time). The chain is extended by ``n_steps`` at a time, up to
    ``max_steps``, until the kept part is 50 autocorrelation times long (emcee's rule of
    thumb; ``diagnostics["autocorr_reliable"]`` says whether it got there). ``seed``
    fixes every random draw (numpy Generator for the start, an emcee State carrying a
    seeded RandomState for the chain; the global numpy state is not touched): the same
    call gives the same samples.
    """
    import emcee

    names = list(names)
    lows, highs = np.asarray(lows, dtype=float), np.asarray(highs, dtype=float)
    k = len(names)
    if lows.shape != (k,) or highs.shape != (k,) or np.any(highs <= lows):
        raise ValueError("lows and highs need one value per name, each high above its low")
    if not measurements:
        raise ValueError("no measurement to identify the parameters with")
    missing = sorted(set(measurements) - set(surfaces))
    if missing:
        raise ValueError(f"no response surface for measurement(s) {missing}")
    seed_std, noise_std, model_std = dict(seed_std or {}), dict(noise_std or {}), dict(model_std or {})
    terms, used, no_variance = [], {}, []
    for label in measurements:
        s = surfaces[label]
        if sorted(s.names) != sorted(names):
            raise ValueError(f"surface {label!r} is over {s.names}, not {names}")
        value, std, n = _unpack(measurements[label])
        se = measurement_se(measurements[label])
        perm = [names.index(f) for f in s.names]
        used[label] = {"value": float(value), "std": std, "n": n, "standard_error": se}
        if not isinstance(s, ResponseSurface):        # a surrogate with its own variance (a GP)
            extra = se ** 2 + (0.0 if replicates is None else seed_std.get(label, s.std_dev) ** 2 / replicates)
            terms.append((perm, s, None, None, float(value), extra))
            continue
        cov = np.asarray(s.ols.cov_params(), dtype=float)
        if s.ols.df_resid <= 0 or not np.all(np.isfinite(cov)):
            if se == 0:
                raise ValueError(f"surface {label!r} has no residual df (no prediction "
                                 "variance) and the measurement has no std: the likelihood "
                                 "is undefined")
            cov = np.zeros_like(cov)
            no_variance.append(label)
        elif noise_std.get(label, 0.0) > s.std_dev > 0:
            cov = cov * (noise_std[label] / s.std_dev) ** 2
        extra = se ** 2 + model_std.get(label, 0.0) ** 2
        if replicates is not None:
            sigma = seed_std.get(label, s.std_dev)
            extra += sigma ** 2 / replicates
        terms.append((perm, s.terms, s.params, cov, float(value), extra))

    def log_prob(x):
        x = np.atleast_2d(x)
        out = np.full(len(x), -np.inf)
        inside = np.all(np.abs(x) <= 1.0, axis=1)
        if not inside.any():
            return out
        xi, total = x[inside], 0.0
        for perm, t, params, cov, value, extra in terms:
            if params is None:
                mean, var = t.mean_and_latent_variance(xi[:, perm])
                var = extra + var
            else:
                exog = _exog(xi[:, perm], t)
                mean, var = exog @ params, extra + np.sum((exog @ cov) * exog, axis=1)
            var = np.maximum(var, 1e-300)
            total = total - 0.5 * ((mean - value) ** 2 / var + np.log(2 * np.pi * var))
        out[inside] = total
        return out

    n_walkers = max(32, 8 * k) if n_walkers is None else int(n_walkers)
    if n_walkers < 2 * k or n_walkers % 2:
        raise ValueError("n_walkers must be even and at least twice the number of parameters")
    if not 0 <= burn < n_steps:
        raise ValueError("burn must be in [0, n_steps)")
    rng = np.random.default_rng(seed)
    start = _initial_walkers(log_prob, k, n_walkers, rng)
    state = emcee.State(start, random_state=np.random.RandomState(
        int(rng.integers(2 ** 32 - 1))).get_state())
    sampler = emcee.EnsembleSampler(
        n_walkers, k, log_prob, vectorize=True,
        moves=[(emcee.moves.DEMove(), 0.8), (emcee.moves.DESnookerMove(), 0.2)])
    sampler.run_mcmc(state, n_steps, progress=False)
    tau = _autocorr_time(sampler.get_chain(discard=burn))
    while not _long_enough(sampler.iteration - burn, tau) and sampler.iteration < max_steps:
        sampler.run_mcmc(None, min(n_steps, max_steps - sampler.iteration), progress=False)
        tau = _autocorr_time(sampler.get_chain(discard=burn))
    if thin is None:
        thin = max(1, int(np.nanmax(tau) / 2)) if np.all(np.isfinite(tau)) else 1
    coded = sampler.get_chain(discard=burn, thin=thin, flat=True)
    lp = sampler.get_log_prob(discard=burn, thin=thin, flat=True)
    actual = (highs + lows) / 2 + coded * (highs - lows) / 2
    samples = pd.DataFrame(actual, columns=names)
    for i, n in enumerate(names):
        samples[f"{n}_coded"] = coded[:, i]
    samples["log_prob"] = lp
    lo, med, hi = np.percentile(actual, [2.5, 50, 97.5], axis=0)
    width = (hi - lo) / (highs - lows)
    cut = {n: cut_by_bound(a, b, low, high) for n, a, b, low, high in zip(names, lo, hi, lows, highs)}
    diagnostics = {
        "sampler": "emcee EnsembleSampler, moves 0.8 DEMove + 0.2 DESnookerMove",
        "n_walkers": n_walkers, "n_steps": sampler.iteration, "burn": burn, "thin": thin, "seed": seed,
        "acceptance_fraction": float(np.mean(sampler.acceptance_fraction)),
        "autocorr_time": dict(zip(names, map(float, tau))),
        "autocorr_reliable": _long_enough(sampler.iteration - burn, tau),
        "no_prediction_variance": no_variance,  # saturated fits: measurement error only
        "noise": "measurement standard error^2 + surrogate prediction variance (x'Cov x, or a GP's)"
                 + (" at the seed noise as measured where the residual is smaller" if noise_std else "")
                 + (" + the surrogate's own error^2" if model_std else "")
                 + ("" if replicates is None else f" + seed variance / {replicates}"),
        "noise_std": {k: float(v) for k, v in noise_std.items()},
        "model_std": {k: float(v) for k, v in model_std.items()},
    }
    return Family(
        names=names, lows=lows, highs=highs, samples=samples,
        interval_95={n: (float(a), float(b)) for n, a, b in zip(names, lo, hi)},
        median=dict(zip(names, map(float, med))), width_fraction=dict(zip(names, map(float, width))),
        identified={n: bool(w < identified_fraction and cut[n] is None) for n, w in zip(names, width)},
        identified_fraction=identified_fraction, measurements=used, diagnostics=diagnostics, cut_by_bound=cut)


#: an interval's end this close to its range's bound (fraction of the range) is cut by it
CUT_FRACTION = 0.01


def cut_by_bound(lo: float, hi: float, low: float, high: float) -> str | None:
    """'low' or 'high' when the 95 % interval [lo, hi] ends at that bound of the range
    [low, high]: 2.5 % of the family is piled in its outer 1 %, so the likelihood still
    rises (or stays) there and the range, not the measurements, ends the interval; a
    parameter the measurements leave free keeps its percentiles 2.5 % in from the bounds."""
    margin = CUT_FRACTION * (high - low)
    return "low" if lo - low < margin else ("high" if high - hi < margin else None)


def pair_plot(fam: Family, chosen=None, truth=None, declared=None):
    """Corner plot of the family (actual units, one panel per parameter pair, the 95 %
    interval dashed on each histogram) with the ``chosen`` point (red) and an optional
    ``truth`` (blue) marked; each is {name: actual value} or a sequence in ``names``
    order. ``declared``: {name: value} of parameters no measurement informs, titled as
    held at that value. The box of the design is the axis range. Returns the Figure."""
    import corner
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    k = len(fam.names)
    data = fam.samples[fam.names].to_numpy()
    labels = [_axis_label(n) for n in fam.names]
    size = max(4.0, 2.6 * k)
    fig = Figure(figsize=(size, size))  # not pyplot-managed: nothing to close
    corner.corner(data, fig=fig, labels=labels, range=list(zip(fam.lows, fam.highs)),
                  quantiles=[0.025, 0.975], bins=30, smooth=1.0, max_n_ticks=4,
                  label_kwargs={"fontsize": 10}, hist_kwargs={"color": "0.3"}, color="0.3")
    axes = np.array(fig.axes).reshape(k, k)
    for i, n in enumerate(fam.names):
        lo, hi = fam.interval_95[n]
        if n in (declared or {}):
            axes[i, i].set_title(f"not informed: declared\n{declared[n]:.3g} held", fontsize=9)
            continue
        state = "identified" if fam.identified[n] else "NOT identified"
        axes[i, i].set_title(f"{state}\n95%: [{lo:.3g}, {hi:.3g}]", fontsize=9)
    handles = [Line2D([], [], color="0.3", label=f"family ({len(data)} draws)")]
    for point, colour, label in ((chosen, "tab:red", "chosen"), (truth, "tab:blue", "truth")):
        if point is None:
            continue
        values = _as_vector(point, fam.names)
        if k == 1:                       # corner's overplots need a grid of panels
            axes[0, 0].axvline(values[0], color=colour, lw=1.5)
        else:
            corner.overplot_lines(fig, values, color=colour, lw=1.5)
            corner.overplot_points(fig, values[None, :], marker="s", color=colour, ms=7)
        handles.append(Line2D([], [], color=colour, marker="s", label=label))
    fig.legend(handles=handles, loc="upper right", fontsize=10, frameon=False)
    return fig


def _axis_label(name: str) -> str:
    unit = UNITS.get(name.rpartition(".")[2])
    return f"{name} [{unit}]" if unit else name


def _as_vector(point, names) -> np.ndarray:
    if isinstance(point, dict):
        return np.array([float(point[n]) for n in names])
    values = np.asarray(point, dtype=float).ravel()
    if values.shape != (len(names),):
        raise ValueError(f"a point needs {len(names)} values, got {values.shape}")
    return values


def _unpack(measurement) -> tuple[float, float | None, int | None]:
    if isinstance(measurement, (int, float, np.floating)):
        return float(measurement), None, None
    values = tuple(measurement)
    if len(values) == 2:
        return float(values[0]), values[1], None
    if len(values) == 3:
        return float(values[0]), values[1], values[2]
    raise ValueError(f"a measurement is (value, std) or (value, std, n), not {measurement!r}")


def _exog(x: np.ndarray, terms) -> np.ndarray:
    """:func:`model_matrix` without its generic product (the sampler's inner loop)."""
    out = np.empty((x.shape[0], len(terms) + 1))
    out[:, 0] = 1.0
    for j, t in enumerate(terms, start=1):
        out[:, j] = x[:, t[0]] if len(t) == 1 else (
            x[:, t[0]] * x[:, t[1]] if len(t) == 2 else np.prod(x[:, list(t)], axis=1))
    return out


def _initial_walkers(log_prob, k: int, n_walkers: int, rng) -> np.ndarray:
    """Sampling-importance-resampling of uniform box points, jittered so that no two
    walkers coincide (emcee needs linearly independent walkers)."""
    points = rng.uniform(-1, 1, (20000, k))
    lp = log_prob(points)
    w = np.exp(lp - np.max(lp))
    w /= w.sum()
    chosen = points[rng.choice(len(points), n_walkers, replace=True, p=w)]
    mean = w @ points
    spread = np.sqrt(np.maximum(w @ (points - mean) ** 2, 1e-8))
    jittered = np.clip(chosen + rng.normal(0, 0.05, chosen.shape) * spread, -1 + 1e-9, 1 - 1e-9)
    ok = np.isfinite(log_prob(jittered))
    return np.where(ok[:, None], jittered, chosen)


def _long_enough(kept: int, tau: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(tau)) and kept >= 50 * np.max(tau))


def _autocorr_time(chain: np.ndarray) -> np.ndarray:
    """Integrated autocorrelation time per parameter (steps) of a (steps, walkers, k)
    chain: emcee's estimator (walker-averaged autocorrelation, Sokal's automatic window
    c = 5), without its log warning for short chains (``autocorr_reliable`` says it)."""
    from emcee.autocorr import auto_window, function_1d

    tau = np.empty(chain.shape[2])
    for d in range(chain.shape[2]):
        f = np.mean([function_1d(chain[:, w, d]) for w in range(chain.shape[1])], axis=0)
        taus = 2.0 * np.cumsum(f) - 1.0
        tau[d] = taus[auto_window(taus, 5)]
    return tau
