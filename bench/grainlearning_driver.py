"""GrainLearning's iterative Bayesian filter (IBF) calibrating with `dem-calib simulate` runs.

Why: bench/run_count.py compares how many simulator runs calibration methods need. This
script is the GrainLearning entry: it drives the same runs as `dem-calib simulate`, the way
GrainLearning users drive their own simulators (a `DynamicSystem` filled by a callback), and
stops by GrainLearning's own criterion (normalized sigma below `sigma_tol`) or after
`--max-iterations`.

GrainLearning 2.0.5 pins numpy < 2, so this runs with the python of a venv of its own (made
by run_count.py) and imports only grainlearning, numpy and the standard library; it talks
to dem-calib through its command line only:

    GLVENV/bin/python bench/grainlearning_driver.py --campaign campaigns/X.yaml \\
        --dem-calib .venv/bin/dem-calib --test funnel --response height_angle \\
        --measured 43.6 --sigma 0.5 --param soil-soil.static_friction:0.6:1.0 ... \\
        --samples-per-iteration 8 --max-iterations 6 --seed-base 700000 --jobs 2 --out DIR

More targets: `--target TEST:RESPONSE:MEASURED:SIGMA`, repeated. Each parameter set runs
every test of the targets once (seed index `--seed-base` + a running counter, folder
DIR/runs/NNNN). The measured values are GrainLearning's observations; their standard
deviations weigh them (`inv_obs_weight`) and set the default `sigma_tol`: the IBF stops once
its annealed likelihood is no wider than the measurements' uncertainty. The filter's settings
are those of GrainLearning's DEM tutorials: effective sample size target 0.3, new parameter
sets drawn from a Bayesian Gaussian mixture of at most 2 full-covariance components.

A failed run (non-zero exit, no JSON, or no finite reading) is counted and its parameter set
gets a stand-in reading so far off that its likelihood, hence its posterior weight, is zero:
it drops out of the posterior and of the Gaussian mixture fitted to it, while the ensemble
keeps its size. `--dry-simulator CMD` replaces `DEM_CALIB simulate` by CMD (same arguments)
for testing without the simulator.

Prints one JSON object (also DIR/summary.json); DIR/runs.csv lists every run.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import math
import shlex
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from importlib.metadata import version
from pathlib import Path

import numpy as np
from grainlearning import BayesianCalibration, DynamicSystem

#: a failed run's stand-in reading: measured + FAR * |measured|, zero likelihood at any sigma tried
FAR = 1.0e9


@dataclass(frozen=True)
class Target:
    """A measured response of a bench test: value and standard deviation, in the units dem-calib
    reports the response in."""
    test: str
    response: str
    measured: float
    sigma: float

    @property
    def label(self) -> str:
        return f"{self.test}.{self.response}"


def parse_param(text: str) -> tuple[str, float, float]:
    """'soil-soil.static_friction:0.6:1.0' -> (name, low, high)."""
    try:
        name, low, high = text.rsplit(":", 2)
        low, high = float(low), float(high)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected NAME:LOW:HIGH") from None
    if not name or not low < high:
        raise argparse.ArgumentTypeError(f"{text!r}: expected NAME:LOW:HIGH with LOW < HIGH")
    return name, low, high


def parse_target(text: str) -> Target:
    """'funnel:height_angle:43.6:0.5' -> Target."""
    try:
        test, response, measured, sigma = text.split(":")
        target = Target(test, response, float(measured), float(sigma))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected TEST:RESPONSE:MEASURED:SIGMA") from None
    return check_target(target)


def check_target(t: Target) -> Target:
    """GrainLearning scales its covariance with the observation: it must not be zero."""
    if not (t.test and t.response and t.measured != 0 and t.sigma > 0):
        raise argparse.ArgumentTypeError(f"{t.label}: needs a non-zero measured value and sigma > 0")
    return t


def parse_args(argv=None) -> argparse.Namespace:
    """The command line, checked; the --test/--response/--measured/--sigma group becomes a target."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--campaign", required=True, help="campaign YAML passed to dem-calib simulate")
    p.add_argument("--dem-calib", default="dem-calib", help="the dem-calib executable (product's venv)")
    p.add_argument("--dry-simulator", metavar="CMD", default=None,
                   help="command replacing 'DEM_CALIB simulate', taking the same arguments (tests)")
    p.add_argument("--test", help="bench test of a target given by --test/--response/--measured/--sigma")
    p.add_argument("--response")
    p.add_argument("--measured", type=float)
    p.add_argument("--sigma", type=float, help="standard deviation of the measured value")
    p.add_argument("--target", type=parse_target, action="append", default=[],
                   metavar="TEST:RESPONSE:MEASURED:SIGMA", help="a further target (repeatable)")
    p.add_argument("--param", type=parse_param, action="append", required=True,
                   metavar="NAME:LOW:HIGH", help="parameter and its range (repeatable)")
    p.add_argument("--samples-per-iteration", type=int, required=True)
    p.add_argument("--max-iterations", type=int, default=10)
    p.add_argument("--ess-target", type=float, default=0.3, help="target effective sample size (fraction)")
    p.add_argument("--sigma-tol", type=float, default=None,
                   help="stop when the normalized sigma falls below this (default: the measurements' "
                        "geometric mean of (sigma/measured)^2)")
    p.add_argument("--components", type=int, default=2, help="Gaussian mixture components (max)")
    p.add_argument("--seed-base", type=int, default=0, help="seed index of the first run")
    p.add_argument("--jobs", type=int, default=1, help="runs at once")
    p.add_argument("--out", required=True, help="folder for runs/, runs.csv and summary.json")
    args = p.parse_args(argv)
    single = [args.test, args.response, args.measured, args.sigma]
    if any(v is not None for v in single):
        if any(v is None for v in single):
            p.error("--test, --response, --measured and --sigma go together")
        try:
            args.target.insert(0, check_target(Target(*single)))
        except argparse.ArgumentTypeError as exc:
            p.error(str(exc))
    if not args.target:
        p.error("give a target: --test/--response/--measured/--sigma or --target")
    if len({t.label for t in args.target}) < len(args.target):
        p.error("a target (test, response) is given twice")
    if len({name for name, _, _ in args.param}) < len(args.param):
        p.error("a --param is given twice")
    if any(Path(args.out, "runs").glob("*")):
        p.error(f"{args.out}/runs holds earlier runs (dem-calib would reuse them); give a fresh --out")
    if args.samples_per_iteration < 2 or args.max_iterations < 1 or args.jobs < 1:
        p.error("--samples-per-iteration >= 2, --max-iterations >= 1 and --jobs >= 1")
    return args


def run_simulate(command: list[str], campaign: str, test: str, values: dict, seed: int,
                 folder: Path, responses: list[str]) -> tuple[dict | None, str]:
    """One `simulate --json` run -> ({response: reading}, '') or (None, why it failed)."""
    argv = command + [campaign, "--test", test]
    for name, value in values.items():
        argv += ["--set", f"{name}={value!r}"]
    argv += ["--seed", str(seed), "--out", str(folder), "--json"]
    try:
        proc = subprocess.run(argv, capture_output=True, text=True)
    except OSError as exc:
        return None, f"cannot start {argv[0]}: {exc}"
    try:
        result, _ = json.JSONDecoder().raw_decode(proc.stdout[proc.stdout.index("{"):])
    except ValueError:                       # no JSON: bad input (exit 2) or a crash
        lines = (proc.stderr or proc.stdout).strip().splitlines()
        return None, f"exit {proc.returncode}: " + (lines[-1] if lines else "no output")
    if proc.returncode != 0 or result.get("status") != "done":
        return None, f"{result.get('status', 'exit ' + str(proc.returncode))}: " \
                     f"{result.get('failure') or ''} {result.get('reason') or ''}".strip()
    readings = {}
    for r in responses:
        try:
            readings[r] = float((result.get("responses") or {})[r])
        except (KeyError, TypeError, ValueError):
            return None, f"no reading of {r}"
        if not math.isfinite(readings[r]):
            return None, f"{r} = {readings[r]}"
    return readings, ""


class Simulations:
    """GrainLearning's callback: runs every test at each proposed parameter set, fills sim_data."""

    def __init__(self, args: argparse.Namespace, command: list[str]):
        self.args, self.command = args, command
        self.names = [name for name, _, _ in args.param]
        self.tests = list(dict.fromkeys(t.test for t in args.target))
        self.next_seed = args.seed_base
        self.rows: list[dict] = []           # one per run, for runs.csv

    def __call__(self, calib: BayesianCalibration) -> None:
        params = calib.system.param_data
        jobs = []
        for sample, row in enumerate(params):
            values = {name: float(v) for name, v in zip(self.names, row)}
            for test in self.tests:
                folder = Path(self.args.out, "runs", f"{len(self.rows) + len(jobs):04d}")
                responses = [t.response for t in self.args.target if t.test == test]
                jobs.append((sample, test, values, self.next_seed, folder, responses))
                self.next_seed += 1
        with ThreadPoolExecutor(self.args.jobs) as pool:
            results = list(pool.map(lambda j: run_simulate(self.command, self.args.campaign, j[1], j[2],
                                                           j[3], j[4], j[5]), jobs))
        readings = [{} for _ in params]      # per sample: {label: reading}; None once a run failed
        for (sample, test, values, seed, folder, _), (got, why) in zip(jobs, results):
            self.rows.append({"iteration": calib.curr_iter, "sample": sample, "test": test, "seed": seed,
                              **values, **{f"{test}.{r}": v for r, v in (got or {}).items()},
                              "status": "done" if got else "failed", "reason": why, "dir": str(folder)})
            if got is None:
                readings[sample] = None
            elif readings[sample] is not None:
                readings[sample].update({f"{test}.{r}": v for r, v in got.items()})
        if all(r is None for r in readings):
            raise RuntimeError(f"every run of iteration {calib.curr_iter} failed "
                               f"(last: {self.rows[-1]['reason']})")
        sim = np.array([[r[t.label] if r is not None else t.measured + FAR * abs(t.measured)]
                        for r in readings for t in self.args.target]).reshape(len(params), -1, 1)
        calib.system.set_sim_data(sim)       # shape (num_samples, num_obs, num_steps = 1)
        failed = sum(r is None for r in readings)
        print(f"iteration {calib.curr_iter}: {len(jobs)} runs, {failed} parameter sets failed",
              file=sys.stderr)


class Calibration(BayesianCalibration):
    """BayesianCalibration whose printed error report is relative to |measured|: 2.0.5's
    divides by the range of the observations, zero for a single scalar target. The report
    only informs (no error_tol / gl_error_tol is set); sigma_tol decides when to stop."""

    def compute_errors(self):
        obs = self.system.obs_data[:, 0]
        self.error_array = np.mean(np.abs(self.system.sim_data[:, :, 0] - obs) / np.abs(obs), axis=1)
        self.gl_errors.append(float(self.error_array @ self.inference.posterior))


def weighted_quantiles(values: np.ndarray, weights: np.ndarray, qs) -> list[float]:
    """Quantiles of weighted samples (midpoint rule on the cumulative weights)."""
    keep = weights > 0
    order = np.argsort(values[keep])
    v, w = values[keep][order], weights[keep][order]
    cdf = (np.cumsum(w) - 0.5 * w) / w.sum()
    return [float(x) for x in np.interp(qs, cdf, v)]


def write_runs(path: Path, rows: list[dict], names: list[str], targets: list[Target]) -> None:
    """runs.csv: iteration, sample, test, seed, parameters, readings, status, reason, dir."""
    fields = ["iteration", "sample", "test", "seed", *names, *[t.label for t in targets],
              "status", "reason", "dir"]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fields, restval="")
        writer.writeheader()
        writer.writerows(rows)


def calibrate(calib: BayesianCalibration, max_iterations: int):
    """BayesianCalibration.run(), keeping the last evaluated parameter sets and their posterior
    weights -> (converged, error or None, (param_data, weights) or None, iterations)."""
    converged, error, last, iterations = False, None, None, 0
    try:
        with contextlib.redirect_stdout(sys.stderr):         # GrainLearning prints progress
            for _ in range(max_iterations):
                converged = calib.run_one_iteration()
                last, iterations = (calib.system.param_data.copy(), calib.inference.posterior), iterations + 1
                if converged:
                    break
    except Exception as exc:     # every run of an iteration failed, or GrainLearning's resampling did
        error = f"{type(exc).__name__}: {exc}"
        print(f"calibration stopped: {error}", file=sys.stderr)
        post = calib.inference.posterior
        if calib.system.sim_data is not None and post is not None and (last is None or post is not last[1]):
            last, iterations = (calib.system.param_data.copy(), post), iterations + 1   # inference done
    return converged, error, last, iterations


def main(argv=None) -> int:
    args = parse_args(argv)
    start = time.monotonic()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    command = shlex.split(args.dry_simulator) if args.dry_simulator else [args.dem_calib, "simulate"]
    targets, names = args.target, [name for name, _, _ in args.param]
    rel_var = [(t.sigma / t.measured) ** 2 for t in targets]
    sigma_tol = args.sigma_tol or float(np.exp(np.mean(np.log(rel_var))))
    simulations = Simulations(args, command)
    calib = Calibration.from_dict({
        "num_iter": args.max_iterations,
        "callback": simulations,
        "system": {
            "system_type": DynamicSystem,
            "param_names": names,
            "param_min": [low for _, low, _ in args.param],
            "param_max": [high for _, _, high in args.param],
            "num_samples": args.samples_per_iteration,
            "obs_data": [[t.measured] for t in targets],    # (num_obs, num_steps = 1)
            "obs_names": [t.label for t in targets],
            "inv_obs_weight": rel_var,     # covariance of target i ~ sigma * sigma_i^2 / sigma_tol
            "sigma_tol": sigma_tol,
            "sim_name": "dem-calib",
        },
        "inference": {
            "Bayes_filter": {"ess_target": args.ess_target},
            "sampling": {"max_num_components": args.components, "covariance_type": "full", "n_init": 1,
                         "random_state": args.seed_base % 2**32},     # as GrainLearning's DEM tutorials
        },
        "save_fig": -1,
    })

    converged, error, last, iterations = calibrate(calib, args.max_iterations)

    summary = {"method": "grainlearning", "runs": len(simulations.rows),
               "failed": sum(r["status"] != "done" for r in simulations.rows),
               "iterations": iterations, "converged": converged,
               "best": None, "mean": None, "intervals": None,
               "sigma": float(np.ravel(calib.system.sigma_max)[0]) if last else None, "sigma_tol": sigma_tol}
    if last:
        params, weights = last
        summary["best"] = dict(zip(names, map(float, params[np.argmax(weights)])))   # most probable
        summary["mean"] = dict(zip(names, map(float, weights @ params)))
        summary["intervals"] = {name: weighted_quantiles(params[:, i], weights, [0.025, 0.975])
                                for i, name in enumerate(names)}
    if error:
        summary["error"] = error
    summary["wall_s"] = round(time.monotonic() - start, 3)
    summary["grainlearning_version"] = version("grainlearning")
    write_runs(out / "runs.csv", simulations.rows, names, targets)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps(summary, indent=2))
    return 0 if last else 1


if __name__ == "__main__":
    sys.exit(main())
