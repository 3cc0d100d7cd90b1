"""Polynomial response surface in coded units: OLS fit (statsmodels), ANOVA, fit
statistics as Design-Expert reports them, and the warnings a DEM user needs to see."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import statsmodels.api as sm

from ._json import plain
from .anova import anova_table, f_test
from .terms import (MODELS, Term, factor_letters, is_parent, model_matrix, model_terms,
                    polynomial_gradient, term_label)

LEVERAGE_ONE = 1.0 - 1e-8


@dataclass(frozen=True, eq=False)
class ResponseSurface:
    """A fitted polynomial y = b0 + sum b_t term_t(x) in coded units, with its ANOVA.

    ``factors`` maps letters to factor names in column order; ``coefficients`` and
    ``conf_int`` are keyed by Design-Expert labels ('Intercept', 'A', 'AB', 'A^2');
    ``params`` holds the same coefficients as an array (intercept first, then ``terms``).
    ``pred_r2`` and ``adeq_precision`` are None where undefined. ``alpha`` is the level
    of ``conf_int`` (1 - alpha) and of the lack-of-fit warning.
    """

    factors: dict[str, str]
    model: str
    terms: tuple[Term, ...]
    coefficients: dict[str, float]
    params: np.ndarray
    conf_int: pd.DataFrame
    anova: pd.DataFrame
    r2: float
    adj_r2: float
    pred_r2: float | None
    press: float | None
    adeq_precision: float | None
    std_dev: float
    mean: float
    cv_percent: float
    warnings: list[str]
    coded: pd.DataFrame
    y: np.ndarray
    leverage: np.ndarray
    alpha: float
    fit_summary: pd.DataFrame | None = None
    ols: object = field(default=None, repr=False)

    @property
    def names(self) -> list[str]:
        return list(self.factors.values())

    @property
    def fitted(self) -> np.ndarray:
        return np.asarray(self.ols.fittedvalues)

    @property
    def residuals(self) -> np.ndarray:
        return self.y - self.fitted

    def _points(self, coded) -> np.ndarray:
        if isinstance(coded, pd.DataFrame):
            coded = coded[self.names].to_numpy()
        x = np.atleast_2d(np.asarray(coded, dtype=float))
        if x.shape[1] != len(self.factors):
            raise ValueError(f"expected {len(self.factors)} coded columns, got {x.shape[1]}")
        return x

    def predict(self, coded) -> np.ndarray:
        """Predicted response at coded points (n x k, or one point)."""
        return model_matrix(self._points(coded), self.terms) @ self.params

    def prediction_interval(self, coded, alpha: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
        """Two-sided 1-alpha prediction interval for one new run at each coded point
        (NaN when the fit has no residual df)."""
        exog = model_matrix(self._points(coded), self.terms)
        if self.ols.df_resid <= 0:
            nan = np.full(exog.shape[0], np.nan)
            return nan, nan.copy()
        frame = self.ols.get_prediction(exog).summary_frame(alpha=alpha)
        return frame["obs_ci_lower"].to_numpy(), frame["obs_ci_upper"].to_numpy()

    def gradient(self, coded_point) -> np.ndarray:
        """Gradient of the prediction with respect to the coded factors at one point."""
        point = self._points(coded_point)[0]
        return polynomial_gradient(point, self.terms, self.params[1:])

    def to_dict(self) -> dict:
        """Plain-JSON description (no statsmodels objects)."""
        return plain({
            "factors": self.factors, "model": self.model,
            "terms": [term_label(t, list(self.factors)) for t in self.terms],
            "coefficients": self.coefficients,
            "conf_int": {k: [r["lower"], r["upper"]] for k, r in self.conf_int.iterrows()},
            "anova": self.anova,
            "r2": self.r2, "adj_r2": self.adj_r2, "pred_r2": self.pred_r2, "press": self.press,
            "adeq_precision": self.adeq_precision, "std_dev": self.std_dev,
            "mean": self.mean, "cv_percent": self.cv_percent, "alpha": self.alpha,
            "warnings": self.warnings,
            "design": {"coded": self.coded.to_numpy(), "y": self.y},
            "fit_summary": self.fit_summary,
        })


def fit_response_surface(coded, y, model: str = "quadratic", names=None,
                         alpha: float = 0.05) -> ResponseSurface:
    """Fit a 'linear', '2fi' or 'quadratic' model, or choose one with ``model="auto"``.

    ``coded`` is a DataFrame of coded factor columns (or an array with ``names``);
    factors get letters A, B, C ... in column order. ``"auto"`` builds Design-Expert's
    fit summary (sequential F tests linear -> 2FI -> quadratic, lack of fit, adjusted
    and predicted R2) and returns the highest-order non-aliased model whose added terms
    are significant at ``alpha``; the table is in ``fit_summary``. ``alpha`` is also the
    level of the coefficient intervals and of the lack-of-fit warning.
    """
    coded, y = _design(coded, y, names)
    if model == "auto":
        return _auto(coded, y, alpha)
    return _fit(coded, y, model_terms(coded.shape[1], model), model, alpha)


def reduce(surface: ResponseSurface, alpha: float = 0.1) -> ResponseSurface:
    """Backward elimination: drop, one at a time, the least significant term with
    p > ``alpha`` that no remaining term needs (hierarchy: A stays while AB or A^2 stays)."""
    terms = list(surface.terms)
    while True:
        p = surface.anova.set_index("term")["p"]
        letters = list(surface.factors)
        removable = [t for t in terms if not any(is_parent(t, u) for u in terms)]
        candidates = {t: p[term_label(t, letters)] for t in removable}
        candidates = {t: v for t, v in candidates.items() if np.isfinite(v) and v > alpha}
        if not candidates:
            return surface
        terms.remove(max(candidates, key=candidates.get))
        model = surface.model if surface.model.startswith("reduced") else f"reduced {surface.model}"
        surface = _fit(surface.coded, surface.y, tuple(terms), model, surface.alpha)


def _design(coded, y, names) -> tuple[pd.DataFrame, np.ndarray]:
    if isinstance(coded, pd.DataFrame):
        frame = coded[list(names)] if names is not None else coded
    else:
        array = np.atleast_2d(np.asarray(coded, dtype=float))
        names = list(names) if names is not None else factor_letters(array.shape[1])
        frame = pd.DataFrame(array, columns=names)
    frame = frame.astype(float).reset_index(drop=True)
    y = np.asarray(y, dtype=float).ravel()
    if len(y) != len(frame):
        raise ValueError(f"{len(frame)} runs but {len(y)} responses")
    if not np.all(np.isfinite(y)):
        raise ValueError("responses must be finite (drop failed runs before fitting)")
    return frame, y


def _aliased(coded: pd.DataFrame, terms) -> bool:
    x = model_matrix(coded.to_numpy(), terms)
    return np.linalg.matrix_rank(x) < x.shape[1]


def _fit(coded: pd.DataFrame, y: np.ndarray, terms, model: str, alpha: float) -> ResponseSurface:
    letters = factor_letters(coded.shape[1])
    labels = [term_label(t, letters) for t in terms]
    if _aliased(coded, terms):
        raise ValueError(f"the {model} model is aliased in this design (its terms are not "
                         "all estimable); use a lower order or a larger design")
    exog = pd.DataFrame(model_matrix(coded.to_numpy(), terms), columns=["Intercept", *labels])
    ols = sm.OLS(y, exog).fit()
    anova = anova_table(ols, labels, coded, y)
    leverage = np.asarray(ols.get_influence().hat_matrix_diag)
    sst = float(ols.centered_tss)
    n, p = len(y), len(terms) + 1
    mse = ols.ssr / ols.df_resid if ols.df_resid > 0 else np.nan
    press = None
    if np.all(leverage < LEVERAGE_ONE):
        press = float(np.sum((ols.resid / (1.0 - leverage)) ** 2))
    pred_r2 = 1.0 - press / sst if press is not None and sst > 0 else None
    adeq = None
    if mse > 0:
        adeq = float(np.ptp(ols.fittedvalues) / np.sqrt(p * mse / n))
    with np.errstate(invalid="ignore", divide="ignore"):
        ci = ols.conf_int(alpha)
    ci.columns = ["lower", "upper"]
    std_dev = float(np.sqrt(mse))
    surface = ResponseSurface(
        factors=dict(zip(letters, coded.columns)), model=model, terms=tuple(terms),
        coefficients=dict(zip(exog.columns, map(float, ols.params))),
        params=np.asarray(ols.params, dtype=float), conf_int=ci,
        anova=anova, r2=float(ols.rsquared),
        adj_r2=float(ols.rsquared_adj) if ols.df_resid > 0 else np.nan, pred_r2=pred_r2,
        press=press, adeq_precision=adeq, std_dev=std_dev, mean=float(np.mean(y)),
        cv_percent=float(100.0 * std_dev / np.mean(y)), warnings=[], coded=coded, y=y,
        leverage=leverage, alpha=alpha, ols=ols)
    surface.warnings.extend(_warnings(surface))
    return surface


def mark_deterministic(surface: ResponseSurface, test: str) -> ResponseSurface:
    """The surface of a deterministic test (every seed gives the same run): its warnings
    say so instead of asking for seed replicates."""
    surface.warnings[:] = [w for w in surface.warnings if not w.startswith(("No run is replicated",
                                                                           "Pure error is zero"))]
    surface.warnings.append(f"{test} is deterministic (every seed gives the same run): there is no pure "
                            "error, so lack of fit cannot be tested.")
    return surface


def _warnings(s: ResponseSurface) -> list[str]:
    rows = s.anova.set_index("term")
    pe, lof, resid = rows.loc["Pure error"], rows.loc["Lack of fit"], rows.loc["Residual"]
    out = []
    if pe["df"] == 0:
        out.append("No run is replicated, so there is no pure error and lack of fit "
                   "cannot be tested; replicate design points with different seeds.")
    elif pe["sum_sq"] <= 1e-12 * max(rows.loc["Cor total", "sum_sq"], 1e-300):
        out.append(f"Pure error is zero: the replicated runs ({int(pe['df'])} df) gave "
                   "identical responses, so lack of fit cannot be tested; DEM replicates "
                   "must use different insertion seeds.")
    if resid["df"] == 0:
        out.append("The design is saturated: the model has as many coefficients as there "
                   "are runs, so there are no residual df and no test is possible.")
    high = [i + 1 for i, h in enumerate(s.leverage) if h >= LEVERAGE_ONE]
    if high:
        out.append(f"Runs {', '.join(map(str, high))} have leverage 1: the model passes "
                   "exactly through them, so their residuals carry no information.")
    if s.pred_r2 is None:
        out.append("Predicted R2 is undefined (a run with leverage 1 makes PRESS infinite).")
    elif s.pred_r2 < 0:
        out.append(f"Predicted R2 is negative ({s.pred_r2:.3f}): the overall mean predicts "
                   "new runs better than this model.")
    elif np.isfinite(s.adj_r2) and s.adj_r2 - s.pred_r2 > 0.2:
        out.append(f"Predicted R2 ({s.pred_r2:.3f}) is more than 0.2 below adjusted R2 "
                   f"({s.adj_r2:.3f}): the model may be over-fitted or some runs suspect.")
    if np.isfinite(lof["p"]) and lof["p"] < s.alpha:
        out.append(f"Lack of fit is significant (p = {lof['p']:.3g}): the {s.model} model "
                   "misses structure that the replicates show is real.")
    return out


def _auto(coded: pd.DataFrame, y: np.ndarray, alpha: float) -> ResponseSurface:
    k = coded.shape[1]
    previous_ssr, previous_df = float(np.sum((y - y.mean()) ** 2)), len(y) - 1
    fits, rows, previous_terms = {}, [], ()
    for model in MODELS:
        terms = model_terms(k, model)
        if len(terms) == len(previous_terms):
            continue  # e.g. 2FI adds nothing with one factor
        previous_terms = terms
        row = {"model": model, "aliased": _aliased(coded, terms)}
        if not row["aliased"]:
            s = fits[model] = _fit(coded, y, terms, model, alpha)
            ss, df = previous_ssr - s.ols.ssr, previous_df - int(s.ols.df_resid)
            mse = s.ols.ssr / s.ols.df_resid if s.ols.df_resid > 0 else np.nan
            f, p = f_test(ss / df, mse, df, s.ols.df_resid)
            lof = s.anova.set_index("term").loc["Lack of fit"]
            row.update(seq_sum_sq=ss, seq_df=df, seq_F=f, seq_p=p, lof_F=lof["F"],
                       lof_p=lof["p"], std_dev=s.std_dev, r2=s.r2, adj_r2=s.adj_r2,
                       pred_r2=s.pred_r2, press=s.press)
            previous_ssr, previous_df = s.ols.ssr, int(s.ols.df_resid)
        rows.append(row)
    summary = pd.DataFrame(rows)
    significant = [r["model"] for r in rows if not r["aliased"] and r.get("seq_p", 1.0) < alpha]
    if not fits:
        raise ValueError("even the linear model is aliased in this design")
    chosen = significant[-1] if significant else next(iter(fits))
    summary["suggested"] = summary["model"] == chosen
    surface = dataclasses.replace(fits[chosen], fit_summary=summary)
    if not significant:
        surface.warnings.append("No model order adds significant terms at "
                                f"alpha = {alpha}; the linear model is reported.")
    return surface
