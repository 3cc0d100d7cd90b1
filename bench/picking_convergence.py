"""Does the picking pass's torque converge with grain size, and does its scaling law hold?

A series of the campaign's film_picking tests that differ only in model grain size
(coarsest first; the default pass is the study's 1:5 Froude model with 4 mm grains), and
one at another model scale with grains and film pieces scaled with it (geometrically
similar to the first: the same grains per tooth and per bin), `--seeds` seeds each, two
LIGGGHTS processes at a time. Per variant: the mean and sd over seeds of the torque about
one tooth's root and about the axle, the wheel's total (all at full size, model torque x
k^-4) and the pick rate, and the core-seconds of a pass. Then:

- convergence: the change of each torque from the coarsest to the finest grains against
  its seed spread, and the straight line in grain diameter through the grain sizes,
  extrapolated to the model grain of `--target-diameter` at full size (the study's 2 mm
  grains: 0.4 mm in a 1:5 model) with its standard error;
- the scaling law: the similar pair's full-size torques should agree within their seed
  spread (Welch's t); a coarse-graining rule (grain size kept while the device scales)
  would instead need the grain-size series to be flat.

Run folders are kept in `--out` (a run already in a folder's store is read back, not
rerun), so the study can be stopped and resumed.

Usage: python bench/picking_convergence.py CAMPAIGN.yaml SERIES_TEST ... --similar TEST
          [--seeds 3] [--out DIR]
e.g.   python bench/picking_convergence.py campaigns/reference-materials.yaml \
          picking picking_d3mm picking_d2p5mm --similar picking_scale0p15
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import statsmodels.api as sm
from scipy import stats

sys.path.insert(0, str(Path(__file__).parent))
from common import header  # noqa: E402

from dem_calib.campaign.loading import load_campaign  # noqa: E402
from dem_calib.simulate import simulate_once  # noqa: E402

READINGS = {"tooth_torque_root_mean": "tooth, about its root", "tooth_torque_axis_mean": "tooth, about the axle",
            "torque_mean": "wheel", "pick_rate": "pick rate"}


def run_all(campaign, tests: list[str], seeds: int, out: Path) -> dict[str, list[dict]]:
    """Every test with seeds 0..seeds-1 (a run already in a folder's store is read back)."""
    def one(job):
        test, index = job
        return test, simulate_once(campaign, test, {}, {}, index, out / f"{test}_{index}")

    results: dict[str, list[dict]] = {test: [] for test in tests}
    with ThreadPoolExecutor(2) as pool:
        for test, r in pool.map(one, [(t, i) for t in tests for i in range(seeds)]):
            results[test].append(r)
            print(f"  {test} seed {len(results[test]) - 1}: {r['status']}, {r['wall_s']:.0f} s", flush=True)
    return results


def summary(runs: list[dict], reading: str) -> tuple[float, float, int]:
    values = [r["responses"][reading] for r in runs if r["status"] == "done" and reading in r["responses"]]
    sd = statistics.stdev(values) if len(values) > 1 else math.nan
    return (statistics.mean(values) if values else math.nan), sd, len(values)


def extrapolate(d: np.ndarray, y: np.ndarray, target: float) -> tuple[float, float]:
    """The straight line y = a + b d fitted by least squares through every run, at `target`,
    with its standard error (statsmodels OLS)."""
    fit = sm.OLS(y, sm.add_constant(d)).fit()
    at = fit.get_prediction(np.array([[1.0, target]]))
    return float(at.predicted_mean[0]), float(at.se_mean[0])


def main(argv: list[str]) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("campaign", type=Path)
    ap.add_argument("series", nargs="+", help="the grain-size series' tests, coarsest first")
    ap.add_argument("--similar", required=True, help="the test at another scale, grains and pieces scaled alike")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--target-diameter", type=float, default=0.002,
                    help="full-size grain diameter to extrapolate to, m (the study's 2 mm grains)")
    ap.add_argument("--out", type=Path, default=Path("out/picking-convergence"))
    args = ap.parse_args(argv)
    campaign = load_campaign(args.campaign)
    tests = {t: campaign.tests[t] for t in [args.series[0], args.similar, *args.series[1:]]}  # the cheap pair first
    print(header(f"bench/picking_convergence.py: {args.campaign.name}'s picking pass at model grain "
                 f"sizes and a second scale ({args.seeds} seeds each, 2 runs at a time)"))
    results = run_all(campaign, list(tests), args.seeds, args.out)
    diameters = {t: 2 * tests[t].grain_radius for t in tests}
    print(f"{'variant':22s} {'reading':24s} {'n':>2s} {'mean':>8s} {'sd':>7s} {'core-s':>7s}")
    for name, runs in results.items():
        core_s = statistics.mean(r["wall_s"] for r in runs) * campaign.engine.mpi_ranks
        for reading in READINGS:
            m, sd, n = summary(runs, reading)
            print(f"{name:22s} {reading:24s} {n:2d} {m:8.3g} {sd:7.2g} {core_s:7.0f}")
    series = args.series
    first, last = diameters[series[0]], diameters[series[-1]]
    scale = tests[series[0]].scale
    target = args.target_diameter * scale                     # the model's grain for it
    print(f"\nconvergence (model grains {1000 * first:g} -> {1000 * last:g} mm, {1000 * first / scale:g} -> "
          f"{1000 * last / scale:g} mm at full size) and the line in d at {1000 * args.target_diameter:g} mm "
          f"full size ({1000 * target:g} mm model), an extrapolation:")
    for reading in list(READINGS)[:3]:
        d, y = [], []
        for name in series:
            for r in results[name]:
                if r["status"] == "done":
                    d.append(diameters[name])
                    y.append(r["responses"][reading])
        m0, m1 = summary(results[series[0]], reading)[0], summary(results[series[-1]], reading)[0]
        at, se = extrapolate(np.array(d), np.array(y), target)
        p = stats.ttest_ind([v for v, dd in zip(y, d) if dd == first],
                            [v for v, dd in zip(y, d) if dd == last], equal_var=False).pvalue
        print(f"  {reading:24s} {m0:.3g} -> {m1:.3g} N m ({100 * (m1 / m0 - 1):+.0f} %, Welch p {p:.2g}); "
              f"at {1000 * args.target_diameter:g} mm {at:.3g} +- {se:.2g} N m")
    similar = args.similar
    print(f"\nscaling law (torque x k^-4), {series[0]} at scale {tests[series[0]].scale:g} against {similar} "
          f"at {tests[similar].scale:g}:")
    for reading in list(READINGS)[:3]:
        a = [r["responses"][reading] for r in results[series[0]] if r["status"] == "done"]
        b = [r["responses"][reading] for r in results[similar] if r["status"] == "done"]
        p = stats.ttest_ind(a, b, equal_var=False).pvalue
        print(f"  {reading:24s} {statistics.mean(a):.3g} +- {statistics.stdev(a):.2g} against "
              f"{statistics.mean(b):.3g} +- {statistics.stdev(b):.2g} N m (Welch p {p:.2g})")


if __name__ == "__main__":
    main(sys.argv[1:])
