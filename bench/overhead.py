"""dem-calib's own time per run (render the deck, hash the spec, write the run store,
classify and parse the result) against the LIGGGHTS time of the same run.

One run at a time, so that the LIGGGHTS time is that of an idle core. Prints a table.
Usage: python bench/overhead.py [N_RUNS]
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))
from common import header, load  # noqa: E402

from dem_calib.benchtests import bench_test  # noqa: E402
from dem_calib.benchtests.common import RunFailed  # noqa: E402
from dem_calib.execution.build import build_run  # noqa: E402
from dem_calib.execution.launcher import Launcher, classify_failure  # noqa: E402
from dem_calib.execution.store import RunStore  # noqa: E402


def one_run(campaign, store: RunStore, launcher: Launcher, values: dict, seed_index: int) -> dict:
    """Seconds of each step of `execution.run.execute`, timed apart."""
    t = {}
    t0 = time.perf_counter()
    spec = build_run(campaign, "funnel", values, seed_index, launcher.version)
    t["render"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    key = spec.key
    t["hash"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    assert store.record(key) is None
    run_dir = store.prepare(spec)
    t["store_prepare"] = time.perf_counter() - t0
    outcome = launcher.run(run_dir, campaign.engine.timeout_s)
    t["liggghts"] = outcome.wall_s
    t0 = time.perf_counter()
    failure = classify_failure(run_dir, outcome)
    test = bench_test(spec.template)
    responses = {}
    if failure is None:
        try:
            responses = test.parse(run_dir, test.Settings.model_validate(spec.settings))
        except RunFailed as exc:
            failure = (exc.kind, exc.reason)
    t["classify_parse"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    store.finish(key, "done" if failure is None else "failed", responses, wall_s=outcome.wall_s)
    t["store_finish"] = time.perf_counter() - t0
    return t | {"state": "done" if failure is None else failure[0]}


def main(n_runs: int = 3) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        campaign = load(Path(tmp))
        launcher = Launcher()
        t0 = time.perf_counter()
        launcher.version                      # `liggghts -h`, once per campaign
        version_s = time.perf_counter() - t0
        store = RunStore(Path(tmp) / "out")
        rows = [one_run(campaign, store, launcher, {"soil-soil.static_friction": 0.5 + 0.25 * i}, i)
                for i in range(n_runs)]
    table = pd.DataFrame(rows)
    steps = ["render", "hash", "store_prepare", "classify_parse", "store_finish"]
    table["dem_calib"] = table[steps].sum(axis=1)
    table["overhead_%"] = 100 * table["dem_calib"] / table["liggghts"]
    ms = table[steps + ["dem_calib"]] * 1000
    print(header("bench/overhead.py: dem-calib per-run overhead vs LIGGGHTS (700 grains, 15 mm plate)"))
    print(f"# once per campaign: LIGGGHTS version probe {version_s * 1000:.0f} ms")
    out = ms.round(1)
    out.columns = [f"{c}_ms" for c in out.columns]
    out["liggghts_s"] = table["liggghts"].round(2)
    out["overhead_%"] = table["overhead_%"].round(3)
    out["state"] = table["state"]
    out.loc["mean"] = list(out.iloc[:, :-1].mean().round(3)) + [""]
    print(out.to_string())


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
