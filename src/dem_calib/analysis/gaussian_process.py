"""Gaussian-process surrogate of a simulated response in coded units, carrying the seed
noise as a fitted white-noise term (scikit-learn's GaussianProcessRegressor).

It answers what the solvers, the verification and the identification ask of a response
surface (`predict`, `gradient`, `prediction_interval`, `std_dev`, `warnings`), and
besides the mean it gives the surrogate's own variance (`latent_variance`: how unsure the
surrogate is of the expected response), kept apart from the seed noise (`noise_std`), so
a sequential design can tell where more runs teach something and where only replicates do.

Kernel: a linear trend (DotProduct) plus an anisotropic squared-exponential (one length
scale per factor), plus white noise; hyperparameters by maximum marginal likelihood with
seeded restarts, so a refit on the same runs gives the same surrogate (resume proposes the
same points).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pandas as pd
from scipy import stats

from .terms import factor_letters

#: bounds of the fitted hyperparameters (coded units; y standardised)
LENGTH_SCALE_BOUNDS = (0.5, 50.0)
NOISE_BOUNDS = (1e-3, 1.0)


@dataclass(frozen=True, eq=False)
class GaussianProcessSurface:
    """A fitted GP over the coded factors ``names`` (column order of ``coded``)."""

    names: list[str]
    coded: pd.DataFrame                # the runs' coded points, a column per factor
    y: np.ndarray
    gp: object = field(repr=False)     # fitted to (y - y_mean) / y_scale
    y_mean: float
    y_scale: float
    kernel: str
    noise_std: float                   # seed-to-seed sd of one run, as fitted (response units)
    length_scales: dict[str, float]
    warnings: list[str]

    @property
    def factors(self) -> dict[str, str]:
        """Design-Expert letters -> factor names, in column order."""
        return dict(zip(factor_letters(len(self.names)), self.names))

    @property
    def std_dev(self) -> float:
        """Seed-to-seed standard deviation the fit attributes to noise (response units)."""
        return self.noise_std

    @property
    def n_runs(self) -> int:
        return len(self.y)

    def _points(self, coded) -> np.ndarray:
        x = np.asarray(coded, dtype=float)
        return x[None, :] if x.ndim == 1 else x

    def predict(self, coded) -> np.ndarray:
        """Mean response at coded points (n x k, or one point)."""
        return self.y_mean + self.y_scale * self.gp.predict(self._points(coded))

    def mean_and_latent_variance(self, coded) -> tuple[np.ndarray, np.ndarray]:
        """(mean, variance of the expected response) at coded points: the surrogate's own
        uncertainty, without the seed noise of a new run. The GP's own formulas with its
        inverse kernel matrix kept (an MCMC calls this some 10,000 times)."""
        x = self._points(coded)
        k_star = self.gp.kernel_(x, self.gp.X_train_)           # the white noise does not cross points
        mean = k_star @ self.gp.alpha_.ravel()
        var = self.gp.kernel_.diag(x) - np.einsum("ij,jk,ik->i", k_star, self._k_inv, k_star)
        var = self.y_scale ** 2 * var - self.noise_std ** 2
        return self.y_mean + self.y_scale * mean, np.maximum(var, 0.0)

    @cached_property
    def _k_inv(self) -> np.ndarray:
        from scipy.linalg import cho_solve
        return cho_solve((self.gp.L_, True), np.eye(len(self.gp.L_)))

    def latent_covariance(self, coded) -> np.ndarray:
        """Covariance of the expected response between coded points (n x n)."""
        x = self._points(coded)
        _, cov = self.gp.predict(x, return_cov=True)
        return self.y_scale ** 2 * cov - self.noise_std ** 2 * np.eye(len(x))

    def latent_variance(self, coded) -> np.ndarray:
        return self.mean_and_latent_variance(coded)[1]

    def prediction_interval(self, coded, alpha: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
        """Interval that holds one new run (surrogate variance plus seed noise)."""
        mean, var = self.mean_and_latent_variance(coded)
        half = stats.norm.ppf(1 - alpha / 2) * np.sqrt(var + self.noise_std ** 2)
        return mean - half, mean + half

    def gradient(self, coded_point, step: float = 1e-4) -> np.ndarray:
        """d mean / d coded factor at one point (central differences)."""
        x = np.asarray(coded_point, dtype=float).ravel()
        shifts = np.eye(len(x)) * step
        return (self.predict(x + shifts) - self.predict(x - shifts)) / (2 * step)

    def to_dict(self) -> dict:
        return {"model": "gaussian_process", "kernel": self.kernel, "runs": self.n_runs,
                "noise_std": self.noise_std, "length_scales": self.length_scales,
                "warnings": list(self.warnings)}


#: the white noise of a deterministic reading's surrogate (every seed gives the same run)
DETERMINISTIC_NOISE_BOUNDS = (1e-10, 1e-4)


def _kernel(k: int, noise_bounds=NOISE_BOUNDS):
    """Linear trend + anisotropic squared exponential + white noise (y standardised)."""
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, DotProduct, WhiteKernel

    return (ConstantKernel(0.5, (1e-3, 1e2)) * DotProduct(1.0, (1e-2, 1e2))
            + ConstantKernel(0.5, (1e-3, 1e2)) * RBF(np.ones(k), LENGTH_SCALE_BOUNDS)
            + WhiteKernel(min(0.05, noise_bounds[1]), noise_bounds))


def fit_gaussian_process(coded, y, names, seed: int = 0, restarts: int = 5,
                         deterministic: bool = False) -> GaussianProcessSurface:
    """Fit the surrogate to runs at coded points (n x k, columns in `names` order); a
    `deterministic` reading's white noise is held near zero (it interpolates its runs)."""
    import warnings as warnings_module

    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor

    x, y = np.asarray(coded, dtype=float), np.asarray(y, dtype=float)
    names = list(names)
    if x.ndim != 2 or x.shape[1] != len(names) or len(y) != len(x):
        raise ValueError(f"need n x {len(names)} coded points and n responses")
    if len(y) < 2:
        raise ValueError("a Gaussian process needs at least 2 runs")
    k = len(names)
    bounds = DETERMINISTIC_NOISE_BOUNDS if deterministic else NOISE_BOUNDS
    kernel = _kernel(k, bounds)
    gp = GaussianProcessRegressor(kernel, normalize_y=False, n_restarts_optimizer=restarts,
                                  random_state=seed)
    y_mean, scale = float(np.mean(y)), float(np.std(y)) or 1.0
    with warnings_module.catch_warnings():       # a length scale at its bound: a factor without effect
        warnings_module.simplefilter("ignore", ConvergenceWarning)
        gp.fit(x, (y - y_mean) / scale)
    fitted = gp.kernel_
    noise = float(np.sqrt(fitted.k2.noise_level)) * scale
    lengths = dict(zip(names, np.atleast_1d(_lengths(fitted)).astype(float).tolist()))
    warnings = []
    if fitted.k2.noise_level <= NOISE_BOUNDS[0] * 1.01 and not deterministic:
        warnings.append("GP noise at its lower bound: the runs show almost no seed scatter; "
                        "replicates would tell")
    if fitted.k2.noise_level >= bounds[1] * 0.99 and not deterministic:
        warnings.append("GP noise at its upper bound: the response looks like noise over this "
                        "range (no factor effect above the seed scatter)")
    return GaussianProcessSurface(names, pd.DataFrame(x, columns=names), y, gp, y_mean, scale, str(fitted),
                                  noise, lengths, warnings)


def _lengths(kernel) -> np.ndarray:
    """The length scales of the fitted kernel's smooth part."""
    params = kernel.get_params()
    return next(v for k, v in params.items() if k.endswith("length_scale") and not k.endswith("bounds"))
