"""The sequential stage and its maths: Gaussian-process surrogates that carry the seed
noise, the plausibility of the measurements, the batch proposals, and the stage on the
FAKE LIGGGHTS (tests/fake_liggghts.py): it verifies in fewer runs than a Box-Behnken,
hands its replicates to `verify`, warm-starts from the store, and a resumed stage replays
its decisions and proposes the same points."""

import functools
import shutil
import types

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.analysis import acquisition as seq
from dem_calib.analysis.gaussian_process import fit_gaussian_process
from dem_calib.analysis.identification import family
from dem_calib.campaign.loading import load_campaign
from dem_calib.measurements import calibration_targets, measurement_cases
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.report.pdf import write_report
from dem_calib.report.tables import write_tables
from dem_calib.space import FactorSpace
from dem_calib.stages.sequential import warm_runs
from dem_calib.stages.sequential import SequentialResult
from fake_liggghts import FakeLauncher, fake_angle, fake_liggghts_run

NAMES = ["a", "b"]


def _noisy_plane(n, noise, seed=0):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1, 1, (n, 2))
    return x, 30 + 4 * x[:, 0] + 1 * x[:, 1] + rng.normal(0, noise, n)


def test_gaussian_process_separates_seed_noise_from_its_own_uncertainty():
    x, y = _noisy_plane(40, 0.5)
    s = fit_gaussian_process(x, y, NAMES)
    assert 0.3 < s.noise_std < 0.8                        # the seed scatter put in
    test = np.array([[0.2, -0.3], [-0.5, 0.5]])
    mean, var = s.mean_and_latent_variance(test)
    truth = 30 + 4 * test[:, 0] + test[:, 1]
    assert np.all(np.abs(mean - truth) < 4 * np.sqrt(var) + 0.1)
    assert np.all(np.sqrt(var) < s.noise_std)            # 40 runs know the mean better than one run
    lo, hi = s.prediction_interval(test)                  # a new run: noise included
    assert np.all(hi - lo > 2 * 1.96 * s.noise_std * 0.99)
    assert s.gradient(np.zeros(2)) == pytest.approx([4, 1], abs=0.5)


def test_the_batch_update_is_the_covariance_of_the_gp_refitted_with_that_run():
    """propose() updates the covariance by one rank as if a run had finished at the chosen
    point; refitting the GP (same kernel) with a run there must give the same covariance."""
    from sklearn.base import clone

    x, y = _noisy_plane(8, 0.3)
    s = fit_gaussian_process(x, y, NAMES)
    pts = seq.candidates(2)[:50]
    cov = s.latent_covariance(pts)
    assert np.diag(cov) == pytest.approx(s.latent_variance(pts), rel=1e-6, abs=1e-9)
    j = 7
    col = cov[:, j]
    updated = cov - np.outer(col, col) / (col[j] + s.noise_std ** 2)
    gp = clone(s.gp).set_params(kernel=s.gp.kernel_, optimizer=None)
    gp.fit(np.vstack([x, pts[j]]), np.append((y - s.y_mean) / s.y_scale, 0.0))
    _, refit = gp.predict(pts, return_cov=True)
    refit = s.y_scale ** 2 * refit - s.noise_std ** 2 * np.eye(len(pts))
    assert updated == pytest.approx(refit, abs=1e-8)


def test_family_on_a_gaussian_process_brackets_the_truth():
    x, y = _noisy_plane(30, 0.3, seed=2)
    s = fit_gaussian_process(x, y, NAMES)
    fam = family({"y": s}, {"y": (32.0, 0.1)}, NAMES, [-1, -1], [1, 1], n_steps=1500, burn=300)
    # 30 + 4a + b = 32 is a line: a is pinned to about (2 - b) / 4, b is free
    lo, hi = fam.interval_95["a"]
    assert lo < 0.5 < hi and hi - lo < 0.9
    assert not fam.identified["b"]


class _Known:
    """A surrogate whose mean and variance are given: for checking the formulas."""
    def __init__(self, mean, var, noise):
        self.mean, self.var, self.noise_std = mean, var, noise

    def mean_and_latent_variance(self, x):
        return np.full(len(x), self.mean), np.full(len(x), self.var)

    def latent_variance(self, x):
        return self.mean_and_latent_variance(x)[1]


def test_verification_probability_is_the_normal_mass_within_tolerance():
    s = _Known(mean=43.0, var=0.3 ** 2, noise=0.6)
    p = seq.verification_probability({"h": s}, {"h": 1.0}, {"h": (43.6, 0.0)}, np.zeros((1, 2)), replicates=4)
    sd = np.hypot(0.3, 0.6 / 2)
    draws = np.random.default_rng(0).normal(43.0, sd, 200_000)    # independent: Monte Carlo
    assert p[0] == pytest.approx(np.mean(np.abs(draws - 43.6) <= 1.0), abs=0.005)
    assert p[0] == pytest.approx(stats.norm.cdf(1.6 / sd) - stats.norm.cdf(-0.4 / sd))


def test_plausibility_and_intervals_follow_the_measurement():
    x, y = _noisy_plane(30, 0.2, seed=3)
    s = fit_gaussian_process(x, y, NAMES)
    cand = seq.candidates(2)
    w = seq.weights(seq.log_plausibility({"y": s}, {"y": (34.0, 0.1)}, cand))
    lo, hi = seq.intervals(cand, w, [0.0, 0.0], [1.0, 1.0])   # actual = (coded + 1) / 2
    # 30 + 4a + b = 34 in the box: a = 1 - b / 4 with b in [0, 1] coded, so a in
    # [0.875, 1] and b in [0.5, 1] actual
    assert 0.8 < lo[0] < 0.95 and hi[0] > 0.97
    assert 0.4 < lo[1] < 0.6 and hi[1] > 0.95


def test_a_batch_spreads_over_the_plausible_region():
    x, y = _noisy_plane(10, 0.2, seed=4)
    s = fit_gaussian_process(x, y, NAMES)
    cand = seq.candidates(2)
    w = seq.weights(seq.log_plausibility({"y": s}, {"y": (30.0, 0.1)}, cand))
    batch = seq.propose({"y": s}, {"y": 0.5}, cand, w, 3)
    points = cand[[i for i, _ in batch]]
    assert len({i for i, _ in batch}) == 3
    assert np.all(np.abs(s.predict(points) - 30.0) < 3.0)           # near the measured level
    # the family is the line a = -b / 4 and the runs lie at a > 0: the batch takes both
    # of its ends, where the surrogate knows least, rather than one spot three times
    assert points[:, 1].min() < -0.5 and points[:, 1].max() > 0.5


SEQUENTIAL = ("  - {kind: sequential, replicates: 3, tolerance: 1.0, budget: 16}\n"
              "  - {kind: verify, replicates: 3, tolerance: 1.0}\n")


def _campaign(folder, stages=SEQUENTIAL, base=CAMPAIGN):
    text = base.split("stages:\n")[0] + "stages:\n" + stages + "engine: {jobs: 2, timeout_s: 300}\n"
    return load_campaign(write_campaign(folder, text))


def _run(campaign, out, calls):
    return run_campaign(campaign, out, executor=LocalExecutor(2), progress=Progress(live=False),
                        launcher=FakeLauncher(functools.partial(fake_liggghts_run, calls=calls)))


@pytest.fixture(scope="module")
def whole(tmp_path_factory):
    """The sequential campaign run once on the fake: (campaign, folder, result, runs made)."""
    folder = tmp_path_factory.mktemp("whole")
    campaign, calls = _campaign(folder), []
    return campaign, folder, _run(campaign, folder / "out", calls), calls


def test_sequential_stage_verifies_in_fewer_runs_and_verify_reuses_its_replicates(whole):
    campaign, folder, result, calls = whole
    cal = result.calibration
    mu = cal["parameters"]["soil-soil.static_friction"]["value"]
    mur = cal["parameters"]["soil-soil.rolling_friction"]["value"]
    assert abs(fake_angle(mu, mur) - 38.0) < 1.0 and cal["verification"][0]["met"]
    assert len(calls) < 13 + 2                                   # the Box-Behnken route's runs
    sequence, verify = result.stages
    assert verify.runs.reused.all() and len(verify.runs) == 3    # the stage's replicates, not new runs
    history = result.latest(SequentialResult).history
    assert history.action.iloc[0] == "start" and "replicate" in set(history.action)
    assert history["stop"].iloc[-1].startswith("verified")
    # "stopped shrinking" is judged on batches that explore: replicates at one point cannot
    # narrow the intervals, so a verified point is followed by at least one batch that does
    first_verified = int(history.verified.astype(bool).idxmax())
    assert "explore" in set(history.action.iloc[first_verified + 1:])
    assert cal["rule"] == "most_probable"
    # restitution does not act on the fake's angle: not identified by the measurement
    assert not cal["parameters"]["soil-soil.restitution"]["identified"]
    paths = write_tables(result) + [write_report(result)]
    names = {p.name for p in paths}
    assert {"sequence_1-sequential.csv", "surrogate_1-sequential_angle_of_repose.json"} <= names
    assert pd.read_csv(folder / "out" / "sequence_1-sequential.csv")["runs"].is_monotonic_increasing


def test_a_sequential_stage_has_the_anova_of_a_polynomial_on_its_runs(whole):
    """Beside its Gaussian processes, a polynomial by OLS on the same runs (the model
    Design-Expert's fit summary suggests) gives the stage Design-Expert's ANOVA: its
    model F test is statsmodels' on those runs."""
    import statsmodels.formula.api as smf
    campaign, folder, result, _ = whole
    sequence = result.stages[0]
    (key, polynomial), = result.polynomials.items()
    assert key == (sequence.name, "funnel", "angle_of_repose") and hasattr(polynomial, "anova")
    done = sequence.runs[sequence.runs.status == "done"]
    names = ["soil-soil.restitution", "soil-soil.static_friction", "soil-soil.rolling_friction"]
    df = pd.DataFrame({f"x{i}": done[f"{n}_coded"].to_numpy() for i, n in enumerate(names)})
    df["y"] = done["resp_angle_of_repose"].to_numpy()
    formula = {"linear": "x0 + x1 + x2", "2fi": "(x0 + x1 + x2)**2",
               "quadratic": "(x0 + x1 + x2)**2 + I(x0**2) + I(x1**2) + I(x2**2)"}[polynomial.model]
    ols = smf.ols("y ~ " + formula, df).fit()
    model = polynomial.anova.set_index("term").loc["Model"]
    assert len(df) == len(polynomial.y) and model["p"] == pytest.approx(ols.f_pvalue, rel=1e-6)
    assert (folder / "out" / f"anova_{sequence.name}_angle_of_repose.csv").exists()


def test_a_resumed_sequence_proposes_the_same_points_and_reruns_nothing_finished(whole, tmp_path):
    campaign, folder, result, _ = whole
    runs = result.runs[result.runs.stage == "1-sequential"]
    assert runs.point.nunique() > 6                      # it went past the Latin hypercube
    # as if killed after the first 8 runs: the later run folders never finished
    shutil.copytree(folder / "out", tmp_path / "killed")
    later = runs.key.drop_duplicates().iloc[8:]
    for key in later:
        (tmp_path / "killed" / "runs" / key / "status.json").unlink()
    calls = []
    resumed = _run(campaign, tmp_path / "killed", calls)
    assert sorted(calls) == sorted(later)               # only the unfinished runs, no new ones
    cols = [c for c in runs.columns if c.endswith("_coded")]
    again = resumed.runs[resumed.runs.stage == "1-sequential"]
    assert np.array_equal(again[cols].to_numpy(), runs[cols].to_numpy())


def test_a_sequence_starts_from_matching_runs_already_in_the_store(whole, tmp_path):
    _, folder, result, made = whole
    shutil.copytree(folder / "out", tmp_path / "out")
    calls = []
    again = _run(_campaign(tmp_path, base=CAMPAIGN.replace("name: tiny", "name: again")), tmp_path / "out", calls)
    assert again.stages[0].warm_start == len(made)          # every run of the earlier campaign
    assert (tmp_path / "out" / "1-sequential_warm_start.json").exists()
    # with those known it starts with the 2-run minimum and finds its verification done
    assert len(calls) <= 2 + 3 and again.calibration["verification"][0]["met"]
    # a campaign whose soil-steel friction differs renders other decks: none is taken
    (tmp_path / "other").mkdir()
    other = _campaign(tmp_path / "other", base=CAMPAIGN.replace(
        "soil-steel: {restitution: 0.43, static_friction: 0.50", "soil-steel: {restitution: 0.43, static_friction: 0.60"
    ).replace("name: tiny", "name: other"))
    runner = types.SimpleNamespace(out=tmp_path / "out", campaign=other, version="fake")
    space = FactorSpace.of(other)
    assert len(warm_runs(runner, space, "1-sequential", measurement_cases(calibration_targets(other)))) == 0


def test_a_second_batch_calibrated_in_the_first_ones_folder_starts_from_its_runs(whole, tmp_path):
    """The same campaign with another measured value (another batch of the same soil) in
    the first calibration's folder: its stage does not replay the first one's (empty) warm
    start as a resume; it takes every stored run, runs no new Latin hypercube and verifies
    the new value in a handful of runs."""
    _, folder, result, made = whole
    shutil.copytree(folder / "out", tmp_path / "out")
    calls = []
    again = _run(_campaign(tmp_path, base=CAMPAIGN.replace("value: 38.0", "value: 37.0")), tmp_path / "out", calls)
    assert again.stages[0].warm_start == len(made)
    assert again.latest(SequentialResult).history.why.iloc[0].startswith("no new runs")
    cal = again.calibration
    mu = cal["parameters"]["soil-soil.static_friction"]["value"]
    mur = cal["parameters"]["soil-soil.rolling_friction"]["value"]
    assert abs(fake_angle(mu, mur) - 37.0) < 1.0 and cal["verification"][0]["met"]
    assert len(calls) <= 3 + 2                  # the new point's replicates and one batch that explores


def test_seed_index_inverts_prime_seed():
    """Warm start finds a stored run's seed index from its seed: the inverse must be exact
    for every index and refuse a seed no index gives."""
    from dem_calib.materials import prime_seed, seed_index
    for i in [0, 1, 2, 299, 60_000 * 3, 700_013 * 3 + 2, 2_000_000]:
        assert seed_index(prime_seed(i)) == i
    assert seed_index(prime_seed(5) + 2) is None and seed_index(10_006) is None


def test_a_one_parameter_sequence_starts_with_enough_runs_to_fit_and_verifies(tmp_path):
    """One calibrated factor: 2k = 2 runs cannot fit a Gaussian process (MIN_RUNS 3), so
    the Latin hypercube starts with 3 and the stage goes on to verify."""
    base = CAMPAIGN.replace("  soil-soil.restitution: {low: 0.4, high: 0.6}\n", "").replace(
        "  soil-soil.rolling_friction: {low: 0.2, high: 0.9}\n", "")
    calls = []
    result = _run(_campaign(tmp_path, base=base), tmp_path / "out", calls)
    cal = result.calibration
    assert result.latest(SequentialResult).history.action.iloc[0] == "start"
    assert len(result.stages[0].runs.drop_duplicates("point")) >= 3
    mu = cal["parameters"]["soil-soil.static_friction"]["value"]
    assert abs(fake_angle(mu, 0.5) - 38.0) < 1.0 and cal["verification"][0]["met"]
    # the report of one parameter: its family is one histogram with the chosen value on it
    write_tables(result)
    assert write_report(result).stat().st_size > 0
    assert any("family" in p.name for p in (tmp_path / "out" / "figures").glob("*.png"))
