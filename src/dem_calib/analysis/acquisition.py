"""The maths of a sequential design: where the surrogates say the measurements are met,
how sure they are, and where the next runs teach most.

Everything is on Gaussian-process surrogates (`gaussian_process`) over the coded box
[-1, 1]^k, evaluated on a fixed quasi-random set of candidate points (Sobol, seeded), so
the same runs always give the same proposals.

* plausibility: the log likelihood of every measurement at x, the noise being the
  measurement's standard error plus the surrogate's own variance there (as in
  `identification.family`): where the surrogate is unsure, a point stays plausible.
* intervals: 95 % intervals per factor of the candidates weighted by plausibility (a
  cheap stand-in for the family, good enough to see whether it still shrinks).
* verification probability: the chance that the mean of r new runs at x lies within the
  tolerance of every measurement (surrogate variance plus seed noise / r); at most
  `noise_limit`, its value where the surrogates have no doubt.
* proposals: a batch chosen one point at a time, each the run that most reduces the
  surrogates' variance integrated over the candidates weighted by plausibility (summed
  over measurements in units of their scales: the uncertainty of the joint solution);
  the covariance is then updated as if that run had finished (a GP's variance does not
  depend on the value a run returns), so a batch spreads out. Runs go where the family
  is and the surrogates do not yet know it; a run where the noise swamps what it would
  teach gains little.
"""

from __future__ import annotations

import numpy as np
from scipy import stats
from scipy.stats import qmc

#: candidate points of the coded box (2^CANDIDATE_BITS)
CANDIDATE_BITS = 12


def candidates(k: int, seed: int = 0) -> np.ndarray:
    """A scrambled Sobol set of 4096 coded points in [-1, 1]^k."""
    return 2.0 * qmc.Sobol(k, scramble=True, seed=seed).random_base2(CANDIDATE_BITS) - 1.0


def log_plausibility(surrogates: dict, measured: dict, x: np.ndarray) -> np.ndarray:
    """Sum over measurements of log N(value; mean(x), se^2 + latent variance(x)).
    `measured`: {label: (value, standard error)}."""
    total = np.zeros(len(x))
    for label, s in surrogates.items():
        value, se = measured[label]
        mean, var = s.mean_and_latent_variance(x)
        var = np.maximum(var + se ** 2, 1e-300)
        total -= 0.5 * ((mean - value) ** 2 / var + np.log(2 * np.pi * var))
    return total


def weights(log_p: np.ndarray) -> np.ndarray:
    w = np.exp(log_p - np.max(log_p))
    return w / w.sum()


def intervals(x: np.ndarray, w: np.ndarray, lows, highs) -> tuple[np.ndarray, np.ndarray]:
    """Weighted 2.5 and 97.5 percentiles per factor, in actual units."""
    lows, highs = np.asarray(lows, float), np.asarray(highs, float)
    lo, hi = [], []
    for j in range(x.shape[1]):
        order = np.argsort(x[:, j])
        cdf = np.cumsum(w[order])
        lo.append(x[order, j][np.searchsorted(cdf, 0.025)])
        hi.append(x[order, j][min(np.searchsorted(cdf, 0.975), len(cdf) - 1)])
    mid, half = (highs + lows) / 2, (highs - lows) / 2
    return mid + np.array(lo) * half, mid + np.array(hi) * half


def verification_probability(surrogates: dict, tolerances: dict, measured: dict, x: np.ndarray,
                             replicates: int) -> np.ndarray:
    """P(|mean of `replicates` new runs - value| <= tolerance for every measurement) at x,
    the measurements taken as independent."""
    p = np.ones(len(x))
    for label, s in surrogates.items():
        value, tol = measured[label][0], tolerances[label]
        mean, var = s.mean_and_latent_variance(x)
        sd = np.sqrt(var + s.noise_std ** 2 / replicates)
        p *= stats.norm.cdf((value + tol - mean) / sd) - stats.norm.cdf((value - tol - mean) / sd)
    return p


def noise_limit(surrogates: dict, tolerances: dict, replicates: int) -> float:
    """The verification probability at a point the surrogates knew exactly to hit every
    measurement: what the seed noise alone allows `replicates` runs."""
    return float(np.prod([2 * stats.norm.cdf(tolerances[label] * np.sqrt(replicates) / s.noise_std) - 1
                          for label, s in surrogates.items()]))


def propose(surrogates: dict, scales: dict, x: np.ndarray, w: np.ndarray, n: int,
            pool: int = 1024) -> list[tuple[int, float]]:
    """n indices into the first `pool` candidates for the next batch, with the reduction
    each brings, see module docstring."""
    x, w = x[:pool], w[:pool] / w[:pool].sum()
    covs = {label: s.latent_covariance(x) for label, s in surrogates.items()}
    noise = {label: s.noise_std ** 2 for label, s in surrogates.items()}
    chosen = []
    for _ in range(n):
        gain = sum((w @ cov ** 2) / (np.diag(cov) + noise[label]) / scales[label] ** 2
                   for label, cov in covs.items())
        gain[[i for i, _ in chosen]] = -np.inf
        best = int(np.argmax(gain))
        chosen.append((best, float(gain[best])))
        for label, cov in covs.items():       # as if a run at x[best] had finished: its value does not matter
            col = cov[:, best].copy()
            covs[label] = cov - np.outer(col, col) / (col[best] + noise[label])
    return chosen
