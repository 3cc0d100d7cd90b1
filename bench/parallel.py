"""Parallel efficiency of a small campaign (13 Box-Behnken funnel runs) on this machine:
`--jobs 1` and `--jobs 2` with the local executor, then the Dask executor on a
LocalCluster of 2 workers. Efficiency = sum of the runs' wall times / (slots x elapsed):
the share of the slots kept busy with LIGGGHTS. Speed-up is against `--jobs 1`.
Usage: python bench/parallel.py
"""

from __future__ import annotations

import io
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))
from common import header, load  # noqa: E402

from dem_calib.execution.dask import DaskExecutor  # noqa: E402
from dem_calib.execution.local import LocalExecutor  # noqa: E402
from dem_calib.pipeline import run_campaign  # noqa: E402
from dem_calib.progress import Progress  # noqa: E402


def timed(campaign, out: Path, executor) -> tuple[float, pd.DataFrame]:
    t0 = time.perf_counter()
    result = run_campaign(campaign, out, executor=executor, progress=Progress(io.StringIO(), live=False))
    return time.perf_counter() - t0, result.runs


def row(name: str, slots: int, elapsed: float, runs: pd.DataFrame, startup: float = 0.0) -> dict:
    busy = runs.wall_s.sum()
    return {"executor": name, "slots": slots, "runs": len(runs), "done": int((runs.status == "done").sum()),
            "startup_s": round(startup, 1), "elapsed_s": round(elapsed, 1), "sum_run_wall_s": round(busy, 1),
            "mean_run_s": round(runs.wall_s.mean(), 2),
            "efficiency": round(busy / (slots * elapsed), 3),
            "efficiency_with_startup": round(busy / (slots * (elapsed + startup)), 3)}


def main() -> None:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        campaign = load(tmp)
        for jobs in (1, 2):
            elapsed, runs = timed(campaign, tmp / f"local{jobs}", LocalExecutor(jobs))
            rows.append(row(f"local --jobs {jobs}", jobs, elapsed, runs))
        t0 = time.perf_counter()
        with DaskExecutor(n_workers=2) as executor:
            executor.connect(cores=1)
            startup = time.perf_counter() - t0
            elapsed, runs = timed(campaign, tmp / "dask", executor)
        rows.append(row("dask LocalCluster(2)", 2, elapsed, runs, startup))
    table = pd.DataFrame(rows)
    table["speedup"] = (table.elapsed_s[0] / (table.elapsed_s + table.startup_s)).round(2)
    print(header("bench/parallel.py: 13 funnel runs (700 grains, 15 mm plate), whole campaign incl. fit"))
    print(table.to_string(index=False))


if __name__ == "__main__":
    main()
