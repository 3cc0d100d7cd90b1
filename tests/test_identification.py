"""Identification on synthetic surrogates: the family of parameters consistent with the
measurements (emcee on fitted response surfaces), its intervals and identified flags."""

import json
import time

import numpy as np
import pandas as pd
import pytest

from dem_calib.analysis import fit_response_surface
from dem_calib.analysis.identification import (family, likelihood_variance, measurement_se, model_error_std,
                                               pair_plot, pooled_seed_std, pure_error_std)
from dem_calib.analysis.terms import model_matrix
from dem_calib.doe import multilevel_factorial

NAMES = ["soil-soil.static_friction", "soil-soil.rolling_friction"]
LOWS, HIGHS = np.array([0.2, 0.05]), np.array([0.8, 0.35])


def _design(seeds: int = 1) -> np.ndarray:
    """3^2 face-centred design plus 3 centre runs (the 2-factor stand-in for a
    Box-Behnken), every point run with ``seeds`` seeds."""
    x = np.vstack([multilevel_factorial([3, 3]), np.zeros((3, 2))])
    return np.vstack([x] * seeds)


def _fit(fun, x, noise, rng):
    """Quadratic surface fitted to ``fun`` plus seed noise at the design points."""
    y = fun(x) + rng.normal(0, noise, len(x))
    return fit_response_surface(pd.DataFrame(x, columns=NAMES), y)


def _actual(coded):
    return (HIGHS + LOWS) / 2 + np.asarray(coded) * (HIGHS - LOWS) / 2


def _inside(fam, truth_coded):
    t = _actual(truth_coded)
    return {n: fam.interval_95[n][0] <= v <= fam.interval_95[n][1] for n, v in zip(NAMES, t)}


def _widths(fam):
    return np.array([fam.interval_95[n][1] - fam.interval_95[n][0] for n in NAMES])


F1 = lambda x: 35 + 6 * x[:, 0] + 3 * x[:, 1] + x[:, 0] * x[:, 1] - 1.5 * x[:, 0] ** 2 + 0.8 * x[:, 1] ** 2  # noqa: E731
F2 = lambda x: 12 + 2 * x[:, 0] - 5 * x[:, 1] + 0.5 * x[:, 0] ** 2  # noqa: E731
VALLEY = lambda x: 20 + 15 * x[:, 0] + 12 * x[:, 1]  # noqa: E731
BREAKER = lambda x: 30 + 10 * (x[:, 0] - x[:, 1])  # noqa: E731
CURVED = lambda x: 25 + 10 * (x[:, 0] + x[:, 1] ** 2)  # noqa: E731


def test_variance_is_measurement_plus_surrogate_plus_optional_seed_term():
    rng = np.random.default_rng(3)
    x = _design(seeds=2)
    s = _fit(F1, x, 0.5, rng)
    pts = rng.uniform(-1, 1, (5, 2))
    se_mean = s.ols.get_prediction(model_matrix(pts, s.terms)).se_mean
    assert np.allclose(likelihood_variance(s, pts), se_mean ** 2)
    assert np.allclose(likelihood_variance(s, pts, se=0.3), 0.09 + se_mean ** 2)
    assert np.allclose(likelihood_variance(s, pts, se=0.3, replicates=4),
                       0.09 + se_mean ** 2 + s.std_dev ** 2 / 4)
    assert np.allclose(likelihood_variance(s, pts, replicates=2, seed_std=0.7),
                       se_mean ** 2 + 0.49 / 2)
    # pure error: the scatter of the runs at each distinct design point (24 runs, 9 points)
    groups = pd.DataFrame(x).assign(y=s.y).groupby([0, 1])["y"]
    ss = float((groups.transform(lambda v: v - v.mean()) ** 2).sum())
    assert pure_error_std(s) == pytest.approx(np.sqrt(ss / (len(x) - groups.ngroups)))
    assert measurement_se((1.0, 0.4)) == 0.4
    assert measurement_se((1.0, 0.4, 16)) == pytest.approx(0.1)
    assert measurement_se((1.0, None)) == 0.0


def test_two_responses_identify_both_parameters():
    rng = np.random.default_rng(11)
    x = _design()
    surfaces = {"angle": _fit(F1, x, 0.4, rng), "mass": _fit(F2, x, 0.4, rng)}
    truth = np.array([[0.35, -0.4]])
    meas = {"angle": (F1(truth)[0] + 0.1, 0.3), "mass": (F2(truth)[0] - 0.2, 0.3)}
    fam = family(surfaces, meas, NAMES, LOWS, HIGHS, seed=1)
    assert all(_inside(fam, truth[0]).values())
    assert fam.identified == {n: True for n in NAMES} and fam.unidentified == []
    assert max(fam.width_fraction.values()) < 0.15
    assert 0.15 < fam.acceptance_fraction < 0.8
    assert fam.diagnostics["autocorr_reliable"]
    for i, n in enumerate(NAMES):  # actual and coded columns agree
        assert np.allclose(fam.samples[n], _actual(fam.samples[[f"{m}_coded" for m in NAMES]])[:, i])
        assert LOWS[i] <= fam.interval_95[n][0] <= fam.median[n] <= fam.interval_95[n][1] <= HIGHS[i]
    summary = json.loads(json.dumps(fam.to_dict(), allow_nan=False))
    assert summary["parameters"][NAMES[0]]["identified"] is True
    assert summary["measurements"]["angle"]["standard_error"] == 0.3


def test_valley_is_a_family_and_a_second_response_breaks_it():
    rng = np.random.default_rng(5)
    x = _design()
    valley = _fit(VALLEY, x, 0.5, rng)
    breaker = _fit(BREAKER, x, 0.5, rng)
    truth = np.array([[0.2, -0.1]])
    meas = {"heap": (VALLEY(truth)[0], 0.5), "drum": (BREAKER(truth)[0], 0.5)}

    one = family({"heap": valley}, {"heap": meas["heap"]}, NAMES, LOWS, HIGHS, seed=2)
    coded = one.coded()
    z = (valley.predict(coded) - meas["heap"][0]) / np.sqrt(likelihood_variance(valley, coded, 0.5))
    assert np.mean(np.abs(z) < 3) > 0.99          # every draw fits the measurement ...
    assert np.ptp(coded[:, 1]) > 1.8              # ... all along the valley
    assert np.corrcoef(coded.T)[0, 1] < -0.95     # which runs mu ~ -0.8 mu_r
    assert not all(one.identified.values())
    assert not one.identified[NAMES[1]]
    assert all(_inside(one, truth[0]).values())

    both = family({"heap": valley, "drum": breaker}, meas, NAMES, LOWS, HIGHS, seed=2)
    assert all(both.identified.values()) and all(_inside(both, truth[0]).values())
    ratio = _widths(one) / _widths(both)
    print(f"\nvalley widths (fraction of range) one response {one.width_fraction}, "
          f"two {both.width_fraction}; narrower by {dict(zip(NAMES, ratio.round(1)))}")
    assert np.all(ratio >= 3)


def test_curved_valley_matches_the_exact_posterior_on_a_grid():
    """One response in mu + mu_r^2: the family is a parabola with two branches
    (mu_r > 0 and < 0); its marginals must match a brute-force grid posterior."""
    rng = np.random.default_rng(8)
    x = _design()
    s = _fit(CURVED, x, 0.3, rng)
    truth = np.array([[-0.3, 0.6]])
    value, se = CURVED(truth)[0], 0.3
    fam = family({"heap": s}, {"heap": (value, se)}, NAMES, LOWS, HIGHS, seed=4,
                 max_steps=2000)
    coded = fam.coded()
    assert 0.35 < np.mean(coded[:, 1] > 0) < 0.65   # both branches
    g = np.linspace(-1, 1, 401)
    grid = np.array(np.meshgrid(g, g, indexing="ij")).reshape(2, -1).T
    var = likelihood_variance(s, grid, se)
    post = np.exp(-0.5 * ((s.predict(grid) - value) ** 2 / var + np.log(var))).reshape(401, 401)
    for axis, i in ((1, 0), (0, 1)):
        cdf = np.cumsum(post.sum(axis=axis))
        cdf /= cdf[-1]
        exact = np.interp([0.025, 0.5, 0.975], cdf, g)
        mcmc = np.percentile(coded[:, i], [2.5, 50, 97.5])
        assert np.allclose(mcmc, exact, atol=0.06), (i, mcmc, exact)
    assert not fam.identified[NAMES[1]]


def test_coverage_of_the_95_percent_intervals():
    """20 truths drawn uniformly in the box (the prior), each with its own noisy design,
    fitted surfaces and noisy measurement. With truths drawn from the prior and the noise
    model right, the expected coverage is 95 %; 40 parameter-truth pairs give a binomial
    sd of 3.4 %, so >= 85 % (34 of 40) fails with probability ~1 % for a correct method
    (the seeds are fixed, so the test itself is deterministic)."""
    rng = np.random.default_rng(2024)
    x = _design()
    inside, joint, times = [], [], []
    for trial in range(20):
        truth = rng.uniform(-1, 1, (1, 2))
        surfaces = {"angle": _fit(F1, x, 0.5, rng), "mass": _fit(F2, x, 0.5, rng)}
        meas = {"angle": (F1(truth)[0] + rng.normal(0, 0.5), 0.5),
                "mass": (F2(truth)[0] + rng.normal(0, 0.5), 0.5)}
        t0 = time.perf_counter()
        fam = family(surfaces, meas, NAMES, LOWS, HIGHS, n_steps=600, burn=150, max_steps=600, seed=trial)
        times.append(time.perf_counter() - t0)
        hit = list(_inside(fam, truth[0]).values())
        inside += hit
        joint.append(all(hit))
    rate = np.mean(inside)
    print(f"\ncoverage of 95 % intervals: {rate:.1%} of {len(inside)} parameter-truth pairs, "
          f"{np.mean(joint):.0%} of truths with both inside; family() {np.mean(times):.2f} s each")
    assert rate >= 0.85


def test_fixed_seed_reproduces_the_samples():
    rng = np.random.default_rng(1)
    x = _design()
    surfaces = {"heap": _fit(VALLEY, x, 0.5, rng)}
    meas = {"heap": (21.0, 0.5, 4)}
    kw = dict(n_steps=300, burn=100, max_steps=600)
    a = family(surfaces, meas, NAMES, LOWS, HIGHS, seed=7, **kw)
    b = family(surfaces, meas, NAMES, LOWS, HIGHS, seed=7, **kw)
    c = family(surfaces, meas, NAMES, LOWS, HIGHS, seed=8, **kw)
    pd.testing.assert_frame_equal(a.samples, b.samples)
    assert a.interval_95 == b.interval_95
    assert a.interval_95 != c.interval_95
    assert a.measurements["heap"]["standard_error"] == pytest.approx(0.25)


def test_inputs_are_checked():
    rng = np.random.default_rng(1)
    s = _fit(VALLEY, _design(), 0.5, rng)
    with pytest.raises(ValueError, match="no response surface"):
        family({"heap": s}, {"drum": (1.0, 0.1)}, NAMES, LOWS, HIGHS)
    with pytest.raises(ValueError, match="is over"):
        family({"heap": s}, {"heap": (1.0, 0.1)}, ["a", "b"], LOWS, HIGHS)
    with pytest.raises(ValueError, match="high"):
        family({"heap": s}, {"heap": (1.0, 0.1)}, NAMES, HIGHS, LOWS)


def test_pair_plot_renders(tmp_path):
    rng = np.random.default_rng(5)
    x = _design()
    s = _fit(VALLEY, x, 0.5, rng)
    truth = np.array([[0.2, -0.1]])
    fam = family({"heap": s}, {"heap": (VALLEY(truth)[0], 0.5)}, NAMES, LOWS, HIGHS,
                 n_steps=600, burn=200, seed=2)
    chosen = dict(zip(NAMES, _actual([0.1, 0.05])))
    fig = pair_plot(fam, chosen=chosen, truth=_actual(truth[0]))
    path = tmp_path / "family.png"
    fig.savefig(path, dpi=90)
    assert path.stat().st_size > 10_000
    labels = [ax.get_xlabel() for ax in fig.axes]
    assert NAMES[0] in labels and NAMES[1] in labels


def test_seed_term_for_replicated_verification_widens_the_family():
    rng = np.random.default_rng(11)
    x = _design()
    surfaces = {"angle": _fit(F1, x, 0.4, rng), "mass": _fit(F2, x, 0.4, rng)}
    meas = {"angle": (36.0, 0.2), "mass": (12.0, 0.2)}
    kw = dict(n_steps=600, burn=150, max_steps=600, seed=3)
    expected = family(surfaces, meas, NAMES, LOWS, HIGHS, **kw)
    one_run = family(surfaces, meas, NAMES, LOWS, HIGHS, replicates=1, **kw)
    six_runs = family(surfaces, meas, NAMES, LOWS, HIGHS, replicates=6,
                      seed_std={"angle": 0.4, "mass": 0.4}, **kw)
    assert np.all(_widths(one_run) > 1.2 * _widths(expected))
    assert np.all(_widths(expected) < _widths(six_runs)) and np.all(_widths(six_runs) < _widths(one_run))
    assert "seed variance / 6" in six_runs.diagnostics["noise"]


#: responses a quadratic cannot follow (a cube, a sine): the surrogate is wrong by about
#: the seed noise in places, as a Box-Behnken's quadratic on a real heap is (issue 25)
G1 = lambda x: 35 + 6 * x[:, 0] + 3 * x[:, 1] + 2.0 * x[:, 0] ** 3 + 1.5 * np.sin(3 * x[:, 1])  # noqa: E731
G2 = lambda x: 12 + 2 * x[:, 0] - 5 * x[:, 1] + 1.5 * np.cos(2.5 * x[:, 0]) - 1.2 * x[:, 1] ** 3  # noqa: E731


def _verified_families(funs, trials, rng, seed_sd=0.5, replicates=4):
    """Per truth: the family as it was (the fit's residual on 3 df, no model error) and as
    the verify stage now takes it (the seed noise pooled from `replicates` runs at the
    family's median, the surrogate's error from its miss there), on a 3 x 3 design of
    single runs, each measurement the mean of 5 seeds. Yields (truth, old, new)."""
    x = multilevel_factorial([3, 3])
    for trial in range(trials):
        truth = rng.uniform(-1, 1, (1, 2))
        surfaces = {k: _fit(f, x, seed_sd, rng) for k, f in funs.items()}
        meas = {k: (float(f(truth)[0] + rng.normal(0, seed_sd / np.sqrt(5))), seed_sd, 5) for k, f in funs.items()}
        kw = dict(n_steps=500, burn=150, max_steps=500, seed=trial)
        old = family(surfaces, meas, NAMES, LOWS, HIGHS, **kw)
        chosen = np.array([[old.samples[f"{n}_coded"].median() for n in NAMES]])
        noise, error = {}, {}
        for k, f in funs.items():
            runs = f(chosen)[0] + rng.normal(0, seed_sd, replicates)
            noise[k] = pooled_seed_std([runs], surfaces[k])
            error[k] = model_error_std(surfaces[k], [(chosen[0], runs)], noise[k])
        yield truth[0], old, family(surfaces, meas, NAMES, LOWS, HIGHS, noise_std=noise, model_std=error, **kw)


def test_intervals_hold_where_the_quadratic_is_wrong():
    """On responses a quadratic cannot follow, the family on the fit's own residual (3 df)
    covered the truth in under half of the parameter-truth pairs; with the seed noise as
    measured and the surrogate's error from its miss at the verified point, 95 % intervals
    cover it again (24 pairs: >= 85 % fails with probability ~3 % for a correct method;
    the seeds are fixed, so the test is deterministic)."""
    old, new = [], []
    for truth, before, after in _verified_families({"a": G1, "b": G2}, 12, np.random.default_rng(7)):
        old += list(_inside(before, truth).values())
        new += list(_inside(after, truth).values())
    print(f"\ncoverage where the quadratic is wrong: {np.mean(old):.0%} before, {np.mean(new):.0%} after")
    assert np.mean(old) < 0.7 and np.mean(new) >= 0.85


def test_where_the_quadratic_is_right_the_intervals_stay_narrow():
    """Where the surfaces are right the correction costs little width: the measured noise
    and the (small) miss widen the median interval by under half."""
    ratios, inside = [], []
    for truth, before, after in _verified_families({"a": F1, "b": F2}, 6, np.random.default_rng(3)):
        ratios.append(np.median(_widths(after) / _widths(before)))
        inside += list(_inside(after, truth).values())
    assert np.median(ratios) < 1.5 and np.mean(inside) >= 0.8


def test_pooled_seed_noise_and_model_error():
    rng = np.random.default_rng(5)
    x = np.vstack([multilevel_factorial([3, 3]), np.zeros((3, 2))])      # 3 centre runs: pure error
    s = _fit(F1, x, 0.5, rng)
    groups = [rng.normal(30, 0.5, 4), rng.normal(31, 0.5, 6)]
    pe = s.anova.set_index("term").loc["Pure error"]
    expected = np.sqrt((np.sum((groups[0] - groups[0].mean()) ** 2) + np.sum((groups[1] - groups[1].mean()) ** 2)
                        + pe["sum_sq"]) / (3 + 5 + pe["df"]))
    assert pooled_seed_std(groups, s) == pytest.approx(expected)
    assert pooled_seed_std([np.array([1.0])]) is None
    # a miss of 3 at a verified point, 8 runs of sd 0.5: the error is nearly all of it
    point = np.zeros(2)
    runs = s.predict(point[None, :])[0] + 3.0 + rng.normal(0, 0.5, 8)
    assert model_error_std(s, [(point, runs)], 0.5) == pytest.approx(3.0, abs=0.5)
    assert model_error_std(s, [(point, s.predict(point[None, :])[0] + rng.normal(0, 0.5, 8))], 0.5) < 0.5


def test_an_interval_piled_against_a_bound_is_cut_not_identified():
    """Measured at 42.9 where the reading tops out at 43 (static friction 0.8), the family
    piles against that bound: its interval is narrow but the range ends it, so it is
    `cut_by_bound` 'high' and not identified; a parameter the measurement leaves free
    keeps its percentiles in from the bounds and is not cut."""
    from dem_calib.analysis.identification import cut_by_bound
    rng = np.random.default_rng(4)
    s = _fit(lambda x: 35 + 8 * x[:, 0] + 0.0 * x[:, 1], _design(seeds=2), 0.2, rng)
    fam = family({"a": s}, {"a": (42.9, 0.3, 5)}, NAMES, LOWS, HIGHS, seed=1)
    mu, mu_r = NAMES
    assert fam.interval_95[mu][1] > 0.79 and fam.width_fraction[mu] < 0.2
    assert fam.cut_by_bound[mu] == "high" and not fam.identified[mu]
    assert fam.cut_by_bound[mu_r] is None and fam.to_dict()["parameters"][mu]["cut_by_bound"] == "high"
    assert cut_by_bound(0.2, 0.5, 0.2, 0.8) == "low" and cut_by_bound(0.215, 0.785, 0.2, 0.8) is None
