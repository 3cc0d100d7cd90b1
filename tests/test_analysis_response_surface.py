"""Response-surface fit and ANOVA against independent computations: nested least-squares
models by numpy, statsmodels' formula anova_lm (Type III), lack of fit and pure error by
hand, PRESS by explicit leave-one-out refits."""

import json

import numpy as np
import pandas as pd
import pytest
import statsmodels.formula.api as smf
from scipy import stats
from statsmodels.stats.anova import anova_lm

from dem_calib.analysis import fit_response_surface, reduce
from dem_calib.doe import box_behnken, central_composite, full_factorial

NAMES = ["restitution", "static", "rolling"]
TRUE = {"A": 1.5, "B": -2.0, "C": 0.8, "AB": 0.6, "AC": -0.3, "BC": 0.2,
        "A^2": -1.2, "B^2": 0.7, "C^2": -0.4}


def _columns(x):
    """Quadratic model columns written out independently of dem_calib.analysis.terms."""
    a, b, c = x.T
    return {"A": a, "B": b, "C": c, "AB": a * b, "AC": a * c, "BC": b * c,
            "A^2": a * a, "B^2": b * b, "C^2": c * c}


def _data(seed=1, noise=0.3):
    x = box_behnken(3, 5)
    cols = _columns(x)
    y = 40 + sum(TRUE[t] * cols[t] for t in TRUE)
    y = y + np.random.default_rng(seed).normal(0, noise, len(y))
    return pd.DataFrame(x, columns=NAMES), y


def _sse(columns, y):
    X = np.column_stack([np.ones(len(y))] + columns)
    beta = np.linalg.lstsq(X, y, rcond=None)[0]
    return float(np.sum((y - X @ beta) ** 2)), beta


@pytest.fixture(scope="module")
def fitted():
    coded, y = _data()
    return coded, y, fit_response_surface(coded, y)


def test_labels_and_coefficients(fitted):
    coded, y, s = fitted
    assert s.factors == {"A": "restitution", "B": "static", "C": "rolling"}
    assert list(s.coefficients) == ["Intercept", *TRUE]
    _, beta = _sse(list(_columns(coded.to_numpy()).values()), y)
    assert np.allclose(list(s.coefficients.values()), beta, atol=1e-9)
    ci = s.conf_int
    assert np.all(ci["lower"] < pd.Series(s.coefficients)) and np.all(pd.Series(s.coefficients) < ci["upper"])


def test_anova_partial_sums_of_squares_equal_nested_least_squares(fitted):
    coded, y, s = fitted
    cols = _columns(coded.to_numpy())
    sse_full, _ = _sse(list(cols.values()), y)
    rows = s.anova.set_index("term")
    for term in TRUE:
        sse_drop, _ = _sse([v for t, v in cols.items() if t != term], y)
        assert rows.loc[term, "sum_sq"] == pytest.approx(sse_drop - sse_full, abs=1e-6)
        assert rows.loc[term, "df"] == 1
    sst = float(np.sum((y - y.mean()) ** 2))
    assert rows.loc["Model", "sum_sq"] == pytest.approx(sst - sse_full, abs=1e-6)
    assert rows.loc["Residual", "sum_sq"] == pytest.approx(sse_full, abs=1e-6)
    assert rows.loc["Cor total", "sum_sq"] == pytest.approx(sst, abs=1e-6)
    assert list(rows.loc[["Model", "Residual", "Cor total"], "df"]) == [9, 7, 16]
    mse = sse_full / 7
    f_a = rows.loc["A", "sum_sq"] / mse
    assert rows.loc["A", "F"] == pytest.approx(f_a, abs=1e-6)
    assert rows.loc["A", "p"] == pytest.approx(stats.f.sf(f_a, 1, 7), abs=1e-9)
    f_model = (sst - sse_full) / 9 / mse
    assert rows.loc["Model", "F"] == pytest.approx(f_model, abs=1e-6)
    assert rows.loc["Model", "p"] == pytest.approx(stats.f.sf(f_model, 9, 7), abs=1e-9)


def test_anova_matches_statsmodels_formula_type_iii(fitted):
    coded, y, s = fitted
    frame = coded.rename(columns=dict(zip(NAMES, "ABC"))).assign(y=y)
    model = smf.ols("y ~ A + B + C + A:B + A:C + B:C + I(A**2) + I(B**2) + I(C**2)", frame).fit()
    table = anova_lm(model, typ=3)
    ours = s.anova.set_index("term")
    for theirs, term in [("A", "A"), ("B:C", "BC"), ("I(A ** 2)", "A^2"), ("I(C ** 2)", "C^2")]:
        assert ours.loc[term, "sum_sq"] == pytest.approx(table.loc[theirs, "sum_sq"], abs=1e-6)
        assert ours.loc[term, "F"] == pytest.approx(table.loc[theirs, "F"], abs=1e-6)
    assert ours.loc["Residual", "sum_sq"] == pytest.approx(table.loc["Residual", "sum_sq"], abs=1e-6)


def test_lack_of_fit_and_pure_error_by_hand(fitted):
    coded, y, s = fitted
    centre = y[np.all(coded.to_numpy() == 0, axis=1)]  # the only replicated point in a BB
    ss_pe = float(np.sum((centre - centre.mean()) ** 2))
    rows = s.anova.set_index("term")
    assert rows.loc["Pure error", "sum_sq"] == pytest.approx(ss_pe, abs=1e-6)
    assert rows.loc["Pure error", "df"] == 4
    ss_lof = rows.loc["Residual", "sum_sq"] - ss_pe
    assert rows.loc["Lack of fit", "sum_sq"] == pytest.approx(ss_lof, abs=1e-6)
    assert rows.loc["Lack of fit", "df"] == 3
    f = (ss_lof / 3) / (ss_pe / 4)
    assert rows.loc["Lack of fit", "F"] == pytest.approx(f, abs=1e-6)
    assert rows.loc["Lack of fit", "p"] == pytest.approx(stats.f.sf(f, 3, 4), abs=1e-9)
    assert list(s.anova["term"][-5:]) == ["Model", "Residual", "Lack of fit", "Pure error", "Cor total"]


def test_fit_statistics(fitted):
    coded, y, s = fitted
    rows = s.anova.set_index("term")
    sst, sse = rows.loc["Cor total", "sum_sq"], rows.loc["Residual", "sum_sq"]
    n, p = 17, 10
    assert s.r2 == pytest.approx(1 - sse / sst)
    assert s.adj_r2 == pytest.approx(1 - (sse / (n - p)) / (sst / (n - 1)))
    assert s.std_dev == pytest.approx(np.sqrt(sse / (n - p)))
    assert s.mean == pytest.approx(y.mean())
    assert s.cv_percent == pytest.approx(100 * s.std_dev / y.mean())
    cols = list(_columns(coded.to_numpy()).values())
    X = np.column_stack([np.ones(n)] + cols)
    press = 0.0
    for i in range(n):  # leave-one-out refits, not the hat-matrix shortcut
        keep = np.arange(n) != i
        beta = np.linalg.lstsq(X[keep], y[keep], rcond=None)[0]
        press += (y[i] - X[i] @ beta) ** 2
    assert s.press == pytest.approx(press, rel=1e-9)
    assert s.pred_r2 == pytest.approx(1 - press / sst, rel=1e-9)
    fitted_y = X @ np.linalg.lstsq(X, y, rcond=None)[0]
    adeq = np.ptp(fitted_y) / np.sqrt(p * s.std_dev ** 2 / n)  # Design-Expert definition
    assert s.adeq_precision == pytest.approx(adeq)


def test_predict_interval_and_gradient(fitted):
    coded, y, s = fitted
    x = np.array([[0.3, -0.5, 0.9], [0.0, 0.0, 0.0]])
    X = np.column_stack([np.ones(17)] + list(_columns(coded.to_numpy()).values()))
    x0 = np.column_stack([np.ones(2)] + list(_columns(x).values()))
    beta = np.linalg.lstsq(X, y, rcond=None)[0]
    assert np.allclose(s.predict(x), x0 @ beta)
    lo, hi = s.prediction_interval(x, alpha=0.05)
    half = stats.t.isf(0.025, 7) * s.std_dev * np.sqrt(1 + np.einsum(
        "ij,jk,ik->i", x0, np.linalg.inv(X.T @ X), x0))
    assert np.allclose(lo, x0 @ beta - half) and np.allclose(hi, x0 @ beta + half)
    h = 1e-6
    numeric = [(s.predict(x[0] + h * e) - s.predict(x[0] - h * e))[0] / (2 * h) for e in np.eye(3)]
    assert np.allclose(s.gradient(x[0]), numeric, atol=1e-6)
    assert np.allclose(s.predict(pd.DataFrame(x, columns=NAMES)), s.predict(x))


def test_to_dict_is_plain_json(fitted):
    _, _, s = fitted
    d = json.loads(json.dumps(s.to_dict(), allow_nan=False))
    assert d["factors"]["A"] == "restitution"
    assert d["terms"] == list(TRUE)
    assert [r["term"] for r in d["anova"]][-1] == "Cor total"
    assert len(d["design"]["y"]) == 17


def test_auto_picks_quadratic_for_curved_data_with_fit_summary(fitted):
    coded, y, _ = fitted
    s = fit_response_surface(coded, y, model="auto")
    assert s.model == "quadratic"
    summary = s.fit_summary.set_index("model")
    assert list(summary.index) == ["linear", "2fi", "quadratic"]
    assert summary.loc["quadratic", "suggested"] and summary["suggested"].sum() == 1
    # Sequential SS are differences of residual SS of nested models.
    fits = {m: fit_response_surface(coded, y, model=m) for m in ["linear", "2fi", "quadratic"]}
    ssr = {m: f.anova.set_index("term").loc["Residual", "sum_sq"] for m, f in fits.items()}
    assert summary.loc["2fi", "seq_sum_sq"] == pytest.approx(ssr["linear"] - ssr["2fi"])
    f = (ssr["2fi"] - ssr["quadratic"]) / 3 / (ssr["quadratic"] / 7)
    assert summary.loc["quadratic", "seq_F"] == pytest.approx(f)
    assert summary.loc["linear", "adj_r2"] == pytest.approx(fits["linear"].adj_r2)


def test_auto_picks_linear_for_plane_and_flags_aliased_quadratic():
    x = np.vstack([full_factorial(3), np.zeros((4, 3))])
    y = 5 + 2 * x[:, 0] - x[:, 1] + np.random.default_rng(2).normal(0, 0.1, len(x))
    s = fit_response_surface(pd.DataFrame(x, columns=NAMES), y, model="auto")
    assert s.model == "linear"
    summary = s.fit_summary.set_index("model")
    assert bool(summary.loc["quadratic", "aliased"]) and not bool(summary.loc["2fi", "aliased"])
    with pytest.raises(ValueError, match="aliased"):
        fit_response_surface(pd.DataFrame(x, columns=NAMES), y, model="quadratic")


def test_identical_replicates_warn_zero_pure_error():
    coded, y = _data()
    y = y.copy()
    y[np.all(coded.to_numpy() == 0, axis=1)] = 44.71
    s = fit_response_surface(coded, y)
    rows = s.anova.set_index("term")
    assert rows.loc["Pure error", "sum_sq"] == 0 and rows.loc["Pure error", "df"] == 4
    assert np.isnan(rows.loc["Lack of fit", "F"])
    assert any("Pure error is zero" in w and "different insertion seeds" in w for w in s.warnings)


def test_saturated_design_warns_and_leaves_tests_undefined():
    x = full_factorial(2)
    s = fit_response_surface(pd.DataFrame(x, columns=["a", "b"]), [1.0, 2.0, 4.0, 3.5], model="2fi")
    assert s.anova.set_index("term").loc["Residual", "df"] == 0
    assert s.pred_r2 is None and s.adeq_precision is None
    text = " ".join(s.warnings)
    assert "saturated" in text and "Runs 1, 2, 3, 4 have leverage 1" in text
    assert "Predicted R2 is undefined" in text and "No run is replicated" in text
    assert np.isnan(s.anova.set_index("term").loc["A", "F"])
    json.dumps(s.to_dict(), allow_nan=False)


def test_significant_lack_of_fit_and_negative_predicted_r2_warn():
    x = central_composite(2, 5, "face_centred")
    rng = np.random.default_rng(4)
    curved = 3 * x[:, 0] ** 2 + rng.normal(0, 0.05, len(x))
    s = fit_response_surface(pd.DataFrame(x, columns=["a", "b"]), curved, model="linear")
    assert any("Lack of fit is significant" in w for w in s.warnings)
    noise = np.random.default_rng(0).normal(0, 1, len(x))  # no structure at all
    s = fit_response_surface(pd.DataFrame(x, columns=["a", "b"]), noise)
    assert s.pred_r2 < 0 and any("Predicted R2 is negative" in w for w in s.warnings)


def test_reduce_drops_insignificant_terms_but_keeps_hierarchy():
    x = box_behnken(3, 5)
    rng = np.random.default_rng(5)
    y = 10 + 2 * x[:, 1] + 3 * x[:, 0] ** 2 + rng.normal(0, 0.1, len(x))  # A^2 without A
    s = reduce(fit_response_surface(pd.DataFrame(x, columns=NAMES), y), alpha=0.1)
    assert s.model == "reduced quadratic" and s.alpha == 0.05
    assert set(s.coefficients) == {"Intercept", "A", "B", "A^2"}
