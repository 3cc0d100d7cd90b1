"""LIGGGHTS runs and wall time to a verified calibration, by route, each repeated with
three seed sets (`engine.seed_set`): the Box-Behnken route, the sequential stage, and
GrainLearning's iterative Bayesian filter driving `dem-calib simulate` as its users drive
their own simulators.

Campaigns (pairs of the same problem, one file per route):
- `demo`: campaigns/soil-funnel-demo.yaml (Box-Behnken, 15 + 6 verification runs) and
  campaigns/soil-funnel-sequential.yaml: 3 soil-soil parameters, one heap;
- `four`: campaigns/soil-identify-four.yaml and soil-identify-four-sequential.yaml: 4
  parameters, the heap, the drum and the bulk density (synthetic readings at a known truth).

A route's runs count every LIGGGHTS run it made, verification included (a run reused by
the verify stage counts once). GrainLearning (2.0.5 pins numpy below 2) gets its own
virtual environment under the output folder, made on first use; the product's is never
touched. Its answer is verified as the campaigns verify theirs (the same replicates and
tolerance, by `dem-calib simulate`), and those runs count too.

`--shifts` moves a one-measurement campaign's measured value (the demo's heap angle, in
its units) to calibrate against a target the campaign was not written for. The `warm`
route is the sequential campaign's second calibration: another batch of the same material
(the measured value moved by `--warm-shift`), run in the output folder of the sequential
route's first (same seed set and shift); it counts the runs the second one adds.

Every route's result is kept in OUT/<campaign><shift>-<route>-s<seed set>/bench.json, so
the benchmark resumes where it stopped and a table can be printed from what has finished.

Usage: python bench/run_count.py [--campaigns demo four] [--routes box_behnken sequential
grainlearning warm] [--seed-sets 0 1 2] [--shifts 0 -2 1.5] [--warm-shift -1]
[--out out/bench-run-count] [--table-only]
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))
from common import header  # noqa: E402

from dem_calib.campaign.loading import load_campaign  # noqa: E402
from dem_calib.stages.common import target_tolerance  # noqa: E402

ROOT = Path(__file__).parents[1]
CAMPAIGNS = {"demo": ("soil-funnel-demo.yaml", "soil-funnel-sequential.yaml"),
             "four": ("soil-identify-four.yaml", "soil-identify-four-sequential.yaml")}
ROUTES = ("box_behnken", "sequential", "grainlearning", "warm")
GRAINLEARNING = "grainlearning==2.0.5"
#: GrainLearning's runs take seed indices from here (apart from every stage's)
GL_SEED_BASE = 700_000
DEM_CALIB = Path(sys.executable).parent / "dem-calib"
#: GrainLearning's ensemble: 3 parameter sets per parameter (+1) an iteration, at most 8
#: iterations, and at most GL_MAX_RUNS LIGGGHTS runs before its verification, about twice
#: the Box-Behnken route's (four: 13 sets x 3 tests = 39 runs an iteration, so 4 iterations;
#: all 8 would take about 66 minutes a seed set on 2 cores)
GL_SAMPLES_PER_PARAMETER, GL_MAX_ITERATIONS, GL_MAX_RUNS = 3, 8, 160
SYMBOLS = {"restitution": "e", "static_friction": "mu", "rolling_friction": "mu_r", "cohesion": "cohesion"}


def with_seed_set(text: str, seed_set: int) -> str:
    """A campaign's text with `engine.seed_set` set (its engine line is a flow mapping)."""
    if "engine: {" not in text:
        raise ValueError("the campaign needs an `engine: {...}` line")
    return text.replace("engine: {", f"engine: {{seed_set: {seed_set}, ", 1)


MEASURED = re.compile(r"(^  - \{test: [\w-]+, response: \w+, value: )([-+0-9.eE]+)", re.M)


def shifted(text: str, shift: float) -> str:
    """A one-measurement campaign's text with its measured value moved by `shift`."""
    if not shift:
        return text
    if len(MEASURED.findall(text)) != 1:
        raise ValueError("--shifts needs a campaign with one measurement")
    return MEASURED.sub(lambda m: f"{m.group(1)}{float(m.group(2)) + shift:g}", text)


def campaign_route(folder: Path, text: str, warm_from: Path | None = None) -> dict:
    """`dem-calib run` of the campaign text into `folder` (into a copy of `warm_from`'s
    output folder when given, counting only the runs it adds): runs, time, answer."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "campaign.yaml"
    path.write_text(text)
    before = 0
    if warm_from is not None:
        shutil.rmtree(folder / "out", ignore_errors=True)
        shutil.copytree(warm_from, folder / "out")
        before = sum(1 for d in (folder / "out" / "runs").iterdir() if not d.name.startswith("."))
    start = time.monotonic()
    done = subprocess.run([str(DEM_CALIB), "run", str(path), "--out", str(folder / "out")],
                          capture_output=True, text=True)
    wall = time.monotonic() - start
    (folder / "run.log").write_text(done.stderr)
    runs = pd.read_csv(folder / "out" / "runs.csv")
    cal = json.loads((folder / "out" / "calibration.json").read_text())
    made = sum(1 for d in (folder / "out" / "runs").iterdir() if not d.name.startswith(".")) - before  # retries too
    return {"runs": made, "runs_to_verified": runs_to_verified(folder / "out", made),
            "failed": int((runs.drop_duplicates("key").status != "done").sum()),
            "wall_s": wall, "verified": bool(cal["met"]),
            "parameters": {n: p["value"] for n, p in cal["parameters"].items()},
            "width_fraction": {n: p.get("width_fraction") for n, p in cal["parameters"].items()},
            "checks": [{"response": c["response"], "simulated": c["simulated_mean"], "measured": c["measured"],
                        "met": c["met"]} for c in cal["verification"]]}


def runs_to_verified(out: Path, runs: int) -> int:
    """Runs made when a sequential stage first had its point verified (it may go on while
    the intervals shrink; a warm start's runs from the store are not counted); a fixed
    design's are all its runs."""
    for path in out.glob("sequence_*.csv"):
        history = pd.read_csv(path)
        done = history[history.verified.astype(bool)]
        if len(done):
            return int(done.runs.iloc[0])
    return runs


def grainlearning_venv(out: Path) -> Path:
    """The benchmark's own environment for GrainLearning (made once)."""
    venv = out / "grainlearning-venv"
    python = venv / "bin" / "python"
    if not python.exists():
        base = Path(sys.base_prefix) / "bin" / "python3"      # the interpreter the product's venv came from
        subprocess.run([str(base), "-m", "venv", str(venv)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", GRAINLEARNING], check=True)
    return python


def grainlearning_route(folder: Path, source: Path, seed_set: int, out: Path) -> dict:
    """GrainLearning's filter on the campaign's parameters and measurements, then its
    answer simulated with the campaign's verification replicates."""
    campaign = load_campaign(source)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "campaign.yaml"
    path.write_text(source.read_text())
    verify = next(s for s in campaign.stages if s.kind == "verify")
    targets = [m for m in campaign.measurements if m.target and not m.held_out]
    samples = GL_SAMPLES_PER_PARAMETER * len(campaign.parameters) + 1
    iterations = min(GL_MAX_ITERATIONS, GL_MAX_RUNS // (samples * len({m.test for m in targets})))
    args = [str(grainlearning_venv(out)), str(Path(__file__).parent / "grainlearning_driver.py"),
            "--campaign", str(path), "--dem-calib", str(DEM_CALIB), "--jobs", str(campaign.engine.jobs),
            "--seed-base", str(GL_SEED_BASE + 10_000 * seed_set), "--out", str(folder / "filter"),
            "--samples-per-iteration", str(samples), "--max-iterations", str(iterations)]
    for m in targets:
        args += ["--target", f"{m.test}:{m.response}:{m.value}:{m.std or 0.01 * abs(m.value)}"]
    for name, r in campaign.parameters.items():
        args += ["--param", f"{name}:{r.low}:{r.high}"]
    start = time.monotonic()
    done = subprocess.run(args, capture_output=True, text=True)
    (folder / "filter.log").write_text(done.stderr)
    if done.returncode != 0:
        raise RuntimeError(f"GrainLearning driver failed: {done.stderr[-2000:]}")
    summary = json.loads(done.stdout)
    checks, runs, failed = [], summary["runs"], summary.get("failed", 0)

    def reading(m, r: int):
        seed = GL_SEED_BASE + 10_000 * seed_set + 9_000 + 100 * targets.index(m) + r
        cmd = [str(DEM_CALIB), "simulate", str(path), "--test", m.test, "--seed", str(seed), "--json",
               "--out", str(folder / f"verify-{m.test}-{r}")]
        cmd += [a for n, v in summary["best"].items() for a in ("--set", f"{n}={v:.6g}")]
        got = subprocess.run(cmd, capture_output=True, text=True)
        return json.loads(got.stdout).get("responses", {}).get(m.response) if got.returncode == 0 else None

    for m in targets:                       # the verification runs, engine.jobs at a time as the campaigns run them
        with ThreadPoolExecutor(campaign.engine.jobs) as pool:
            values = list(pool.map(lambda r: reading(m, r), range(verify.replicates)))
        runs += len(values)
        failed += sum(v is None for v in values)
        readings = [v for v in values if v is not None]
        mean = float(np.mean(readings)) if readings else None
        checks.append({"response": m.response, "simulated": mean, "measured": m.value,
                       "met": mean is not None and abs(mean - m.value) <= target_tolerance(m, verify)})
    ranges = {n: r.high - r.low for n, r in campaign.parameters.items()}
    return {"runs": runs, "runs_to_verified": runs, "failed": failed, "wall_s": time.monotonic() - start,
            "verified": all(c["met"] for c in checks), "parameters": summary["best"],
            "width_fraction": {n: (hi - lo) / ranges[n] for n, (lo, hi) in summary["intervals"].items()},
            "checks": checks, "iterations": summary.get("iterations")}


def kept(folder: Path) -> dict | None:
    """A route's result measured earlier, or None."""
    if not (folder / "bench.json").exists():
        return None
    result = json.loads((folder / "bench.json").read_text())
    if "runs_to_verified" not in result:                   # kept by an earlier version of this script
        result["runs_to_verified"] = runs_to_verified(folder / "out", result["runs"])
    return result


def folder_of(out: Path, name: str, route: str, seed_set: int, shift: float) -> Path:
    return out / f"{name}{f'{shift:+g}' if shift else ''}-{route}-s{seed_set}"


def measure(name: str, route: str, seed_set: int, out: Path, shift: float = 0.0, warm_shift: float = -1.0) -> dict:
    folder = folder_of(out, name, route, seed_set, shift)
    if (result := kept(folder)) is not None:
        return result
    bb, seq = (ROOT / "campaigns" / f for f in CAMPAIGNS[name])
    source = seq if route in ("sequential", "warm") else bb
    text = with_seed_set(shifted(source.read_text(), shift), seed_set)
    if route == "grainlearning":
        result = grainlearning_route(folder, bb, seed_set, out)
    elif route == "warm":               # the first calibration first, then the second in its folder
        measure(name, "sequential", seed_set, out, shift)
        first = folder_of(out, name, "sequential", seed_set, shift) / "out"
        result = campaign_route(folder, shifted(text, warm_shift), warm_from=first) | {"warm_shift": warm_shift}
    else:
        result = campaign_route(folder, text)
    result |= {"campaign": name + (f"{shift:+g}" if shift else ""), "route": route, "seed_set": seed_set}
    (folder / "bench.json").write_text(json.dumps(result, indent=2))
    return result


def table(results: list[dict]) -> pd.DataFrame:
    """Median and range over seed sets of runs (and of the runs made when first verified)
    and wall time, how many verified, and the median 95 % interval width (fraction of the
    range) per parameter."""
    rows = []
    frame = pd.DataFrame(results)
    for (name, route), group in frame.groupby(["campaign", "route"], sort=False):
        widths = pd.DataFrame(list(group.width_fraction))
        rows.append({"campaign": name, "route": route, "seed sets": len(group),
                     "runs median": int(group.runs.median()), "runs range": f"{group.runs.min()}-{group.runs.max()}",
                     "to verified median": int(group.runs_to_verified.median()),
                     "wall min median": round(group.wall_s.median() / 60, 1),
                     "verified": f"{int(group.verified.sum())}/{len(group)}"}
                    | {f"width {_short(n)}": round(float(widths[n].median()), 2)
                       for n in widths.columns if widths[n].notna().any()})
    return pd.DataFrame(rows)


def _short(name: str) -> str:
    """'soil-soil.rolling_friction' -> 'soil-soil mu_r'."""
    pair, _, prop = name.rpartition(".")
    return f"{pair} {SYMBOLS.get(prop, prop)}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--campaigns", nargs="+", default=list(CAMPAIGNS), choices=list(CAMPAIGNS))
    parser.add_argument("--routes", nargs="+", default=list(ROUTES), choices=ROUTES)
    parser.add_argument("--seed-sets", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--shifts", nargs="+", type=float, default=[0.0],
                        help="move the one measured value by these amounts (its units)")
    parser.add_argument("--warm-shift", type=float, default=-1.0,
                        help="the warm route's second batch: its measured value moved by this")
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "bench-run-count")
    parser.add_argument("--table-only", action="store_true", help="print what has finished, run nothing")
    a = parser.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    results = []
    for name in a.campaigns:
        for shift in a.shifts:
            for route in a.routes:
                for s in a.seed_sets:
                    if a.table_only:
                        results += [r for r in [kept(folder_of(a.out, name, route, s, shift))] if r is not None]
                        continue
                    r = measure(name, route, s, a.out, shift, a.warm_shift)
                    print(f"{r['campaign']} {route} seed set {s}: {r['runs']} runs, {r['wall_s'] / 60:.1f} min, "
                          f"verified {r['verified']}", file=sys.stderr, flush=True)
                    results.append(r)
    print(header("run_count.py: LIGGGHTS runs to a verified calibration"))
    if results:
        print(table(results).to_markdown(index=False) if _has_tabulate() else table(results).to_string(index=False))


def _has_tabulate() -> bool:
    import importlib.util
    return importlib.util.find_spec("tabulate") is not None


if __name__ == "__main__":
    main()
