"""What stopping funnel runs once settled saves against fixed-length runs, at equal
accuracy of the response.

Three parameter points (low, middle and high friction) x 2 seeds, each run (a) as
dem-calib runs it, stopping at the first 0.05 s chunk after `min_time` with the mean grain
speed under `settle_speed`, and (b) for fixed lengths (settle_speed 1e-9 m/s, so only
`max_time` ends it). Every heap is read the same way (the funnel test's heap reader on the final dump).
Accuracy is the error against the longest fixed run of the same point and seed (the
settled heap). The equal-accuracy fixed length is the shortest one whose worst error is
no larger than settle-stop's; in a real campaign it must cover the slowest heap of the
design, known only afterwards. Simulated time is the deterministic cost; wall time is
noisier (2 runs at a time). Usage: python bench/settle_stop.py
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))
from common import header, load  # noqa: E402

from dem_calib.benchtests import bench_test  # noqa: E402
from dem_calib.benchtests.common import mark_values, marks  # noqa: E402
from dem_calib.execution.build import build_run  # noqa: E402
from dem_calib.execution.launcher import Launcher  # noqa: E402
from dem_calib.execution.local import LocalExecutor  # noqa: E402

HEAP = {"plate_radius": 0.02, "n_particles": 1500}           # the tests' small heap
POINTS = {"low": (0.5, 0.2), "mid": (0.75, 0.55), "high": (1.0, 0.9)}   # (mu, mu_r) soil-soil
SEEDS = (0, 1)
FIXED = (0.5, 0.75, 1.0, 2.0)                          # s of simulated time


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        campaign = load(Path(tmp))
        launcher = Launcher()
        specs = []
        for mode in ["settle-stop", *FIXED]:
            over = HEAP if mode == "settle-stop" else HEAP | {"settle_speed": 1e-9, "max_time": mode}
            for name, (mu, mur) in POINTS.items():
                for seed in SEEDS:
                    values = {"soil-soil.static_friction": mu, "soil-soil.rolling_friction": mur}
                    specs.append(build_run(campaign, "funnel", values, seed, launcher.version,
                                           labels={"mode": mode, "point": name, "seed": seed},
                                           settings_override=over))
        root = Path(tmp) / "out"
        rows = []
        for spec, record in LocalExecutor(2).map(specs, root, launcher, 900):
            run_dir = root / "runs" / spec.key
            final = mark_values(marks(run_dir)["final"])
            funnel = bench_test("funnel")
            heap = funnel.heap(run_dir, funnel.Settings.model_validate(spec.settings))
            rows.append(spec.labels | {"sim_s": final["time"], "wall_s": record["wall_s"],
                                       "angle": heap.angle_deg, "height_angle": heap.height_angle_deg})
    report(pd.DataFrame(rows))


def report(runs: pd.DataFrame) -> None:
    """Print the per-run and per-mode tables and the equal-accuracy saving."""
    runs = runs[["mode", "point", "seed", "sim_s", "wall_s", "angle", "height_angle"]]
    ref = runs[runs["mode"] == FIXED[-1]][["point", "seed", "angle", "height_angle"]]
    runs = runs.merge(ref, on=["point", "seed"], suffixes=("", "_ref"))
    runs["err_angle"] = (runs.angle - runs.angle_ref).abs()
    runs["err_height_angle"] = (runs.height_angle - runs.height_angle_ref).abs()
    runs = runs.drop(columns=["angle_ref", "height_angle_ref"])
    table = runs.groupby("mode", sort=False).agg(
        runs=("wall_s", "size"), sim_s_mean=("sim_s", "mean"), sim_s_max=("sim_s", "max"),
        wall_s_total=("wall_s", "sum"), max_err_angle=("err_angle", "max"),
        max_err_height_angle=("err_height_angle", "max"))
    stop = table.loc["settle-stop"]
    table["stop_saves_sim_%"] = 100 * (1 - stop.sim_s_mean / table.sim_s_mean)
    table["stop_saves_wall_%"] = 100 * (1 - stop.wall_s_total / table.wall_s_total)
    print(header("bench/settle_stop.py: settle-stop vs fixed-length funnel runs (1500 grains, 20 mm plate)"))
    print(f"# per run (err_* = |difference| from the {FIXED[-1]} s run of the same point and seed, degrees):")
    print(runs.sort_values(["point", "seed"], kind="stable").round(3).to_string(index=False))
    print("# per mode:")
    print(table.round(3).to_string())
    equal = [m for m in FIXED if table.loc[m, "max_err_angle"] <= stop.max_err_angle + 0.01]
    m = equal[0]
    print(f"# settle-stop's worst angle error: {stop.max_err_angle:.2f} deg; shortest fixed length as accurate: "
          f"{m} s; settle-stop saves {table.loc[m, 'stop_saves_sim_%']:.0f}% of its simulated time "
          f"({table.loc[m, 'stop_saves_wall_%']:.0f}% of its wall time)")
    spread = runs[runs["mode"] == FIXED[-1]].groupby("point").angle.std().mean()
    print(f"# for scale: seed-to-seed std of the angle, mean over points: {spread:.2f} deg")

if __name__ == "__main__":
    main()
