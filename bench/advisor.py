"""The advisor's promises on hidden truths (issue 25): for each truth, a small heap is
"measured" (the mean of 5 seeds at the truth, their spread as its std), calibrated with an
advise stage, the advisor's first candidate measured at the same truth the same way, and
the two solved jointly in the same folder (the heap's runs reused). Printed per truth and
parameter: the truth, the heap-alone 95 % interval, the width the advisor predicted with
its candidate, the joint interval, whether each interval holds the truth, and whether the
achieved width is within a factor 1.5 of the predicted one (`advice_check`).

Run: .venv/bin/python bench/advisor.py [--truths N] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))

CAMPAIGN = """\
name: {name}
rolling_friction_convention: liggghts
materials:
  soil: {{density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}}
  steel: {{density: 7850, poisson: 0.30, shear_modulus: 7.9e10}}
interactions:
  soil-steel: {{restitution: 0.43, static_friction: 0.5, rolling_friction: 0.31}}
  soil-soil: {{restitution: 0.5, static_friction: 0.5, rolling_friction: 0.2}}
parameters:
  soil-soil.restitution: {{low: 0.3, high: 0.7}}
  soil-soil.static_friction: {{low: 0.3, high: 0.9}}
  soil-soil.rolling_friction: {{low: 0.05, high: 0.45}}
tests:
  funnel: {{template: funnel, material: soil, wall: steel, plate_radius: 0.015, n_particles: 700}}
{tests}measurements:
{measurements}stages:
  - {{kind: box_behnken, centre_points: 1}}
  - {{kind: verify, replicates: 3}}
  - {{kind: advise, seeds: 2, points: 3, candidates: [{{test: incline_slip, wall: soil}},
      {{test: collision, wall: soil}}, {{test: funnel, conditions: {{plate_radius: 0.0225}}}}]}}
engine: {{jobs: 2, timeout_s: 600}}
"""
#: hidden truths in coded units (restitution, static friction, rolling friction): spread
#: over the box, away from its centre
TRUTHS = [(-0.5, -0.5, 0.5), (0.5, 0.5, -0.5), (-0.5, 0.5, 0.5), (0.5, -0.5, -0.5), (0.0, 0.6, -0.6)]
HEAP = ("funnel", "height_angle", {})
LAB_REPEATS = 5
TRUTH_SEED_BASE = 900_000


def _campaign(folder: Path, name: str, measurements: list[dict], tests: str = ""):
    from dem_calib.campaign.loading import load_campaign
    rows = "".join("  - " + json.dumps(m).replace('"', "") + "\n" for m in measurements)
    path = folder / f"{name}.yaml"
    path.write_text(CAMPAIGN.format(name=name, tests=tests, measurements=rows))
    return load_campaign(path)


def truth_values(campaign, coded) -> dict[str, float]:
    from dem_calib.space import FactorSpace
    return FactorSpace.of(campaign).values(np.asarray(coded, dtype=float))


def measure_at(campaign, test: str, response: str, conditions: dict, values: dict, folder: Path) -> dict:
    """The lab's measurement of `response` at the truth: the mean of LAB_REPEATS seeds,
    their spread as its std (a deterministic reading: 1 % of its value)."""
    from dem_calib.execution.build import build_run
    from dem_calib.execution.launcher import Launcher
    from dem_calib.execution.local import LocalExecutor
    launcher = Launcher()
    specs = [build_run(campaign, test, values, TRUTH_SEED_BASE + s, launcher.version,
                       settings_override=dict(conditions) or None) for s in range(LAB_REPEATS)]
    got = [rec["responses"][response] for _, rec in LocalExecutor(2).map(specs, folder / "truth", launcher, 600)
           if rec["state"] == "done"]
    std = float(np.std(got, ddof=1))
    std = std if std > 1e-6 * abs(np.mean(got)) else 0.01 * abs(float(np.mean(got)))
    return {"test": test, "response": response, "value": float(f"{np.mean(got):.5g}"), "std": float(f"{std:.3g}"),
            "n": len(got)} | dict(conditions)


def one_truth(root: Path, i: int, coded) -> list[dict]:
    """Heap -> advise -> measure the first candidate -> joint, for one hidden truth; a row
    per parameter."""
    from dem_calib.execution.local import LocalExecutor
    from dem_calib.pipeline import calibrate, level_folder
    from dem_calib.progress import Progress
    folder = level_folder(root, f"truth{i}")              # one run store: the heap's design runs once
    name = f"advisor{i}"
    heap_campaign = _campaign(folder, name, [{"test": "funnel", "response": "height_angle", "value": 30, "std": 1}])
    values = truth_values(heap_campaign, coded)
    heap = measure_at(heap_campaign, *HEAP, values, folder)
    alone, _ = calibrate(_campaign(folder, name, [heap]), folder, executor=LocalExecutor(2),
                         progress=Progress(live=False))
    first = alone.advice["candidates"][0]
    extra = "" if first["test"] == "funnel" else \
        f"  {first['test']}: {{template: {first['template']}, material: {first['material']}, wall: {first['wall']}}}\n"
    with_test = _campaign(folder, name, [heap], extra)
    added = measure_at(with_test, first["test"], first["response"], first["conditions"], values, folder)
    joint, _ = calibrate(_campaign(folder, name, [heap, added], extra), folder, executor=LocalExecutor(2),
                         progress=Progress(live=False))
    check = (joint.calibration.get("advice_check") or [{}])[0]
    rows = []
    for n, truth in values.items():
        a, j = alone.calibration["parameters"][n], joint.calibration["parameters"][n]
        inside = lambda p: bool(p["interval_95"][0] <= truth <= p["interval_95"][1])
        rows.append({"truth": i, "parameter": n.split(".")[-1], "value": round(truth, 3),
                     "advised": f"{first['test']}.{first['response']}",
                     "alone": "{:.3f}-{:.3f}".format(*a["interval_95"]), "alone_in": inside(a),
                     "width_before": round(first["width_before"][n], 3),
                     "predicted": round(first["width_after"][n], 3),
                     "joint": "{:.3f}-{:.3f}".format(*j["interval_95"]), "joint_in": inside(j),
                     "achieved": round(j["interval_95"][1] - j["interval_95"][0], 3),
                     "ratio": round(check.get("ratio", {}).get(n, np.nan), 2),
                     "as_predicted": check.get("as_predicted", {}).get(n),
                     "runs": len(joint.runs)})
    return rows


def main() -> None:
    from common import header
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--truths", type=int, default=len(TRUTHS))
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    root = args.out or Path(tempfile.mkdtemp(prefix="advisor-"))
    rows = []
    for i, coded in enumerate(TRUTHS[:args.truths]):
        rows += one_truth(root, i, coded)
        print(pd.DataFrame(rows[-3:]).to_string(index=False), flush=True)
    table = pd.DataFrame(rows)
    print(header(f"bench/advisor.py: heap -> advise -> measure -> joint on {args.truths} hidden truths "
                 "(funnel 700 grains, 15 mm plate; lab readings the mean of 5 seeds)"))
    print(table.to_string(index=False))
    print(f"truth inside the 95 % interval: heap alone {table.alone_in.mean():.0%}, joint {table.joint_in.mean():.0%} "
          f"of {len(table)} parameter-truth pairs; achieved width within a factor 1.5 of the predicted: "
          f"{table.as_predicted.astype(bool).mean():.0%}")


if __name__ == "__main__":
    main()
