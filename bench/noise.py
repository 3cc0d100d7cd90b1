"""Noise per core-second of every reading: each bench test of a campaign run with several
insertion seeds at the campaign's declared contact values (a fixed point), two LIGGGHTS
processes at a time. Per reading: the mean, the seed standard deviation, the LIGGGHTS
core-seconds of a run, and sd * sqrt(core-s), the figure to lower: a reading with half of
it reaches the same standard error in a quarter of the core time.

Usage: python bench/noise.py CAMPAIGN.yaml [--seeds N] [--keep DIR] [TEST ...] (default
5 seeds, every test of the campaign; --keep leaves the run folders in DIR, to read them
again another way). A deterministic test (one that inserts nothing at random) runs once:
its seed sd is 0.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from common import header  # noqa: E402

from dem_calib.benchtests import bench_test  # noqa: E402
from dem_calib.campaign.loading import load_campaign  # noqa: E402
from dem_calib.simulate import simulate_once  # noqa: E402


def noise_rows(campaign, test: str, results: list[dict]) -> list[dict]:
    """One row per reading of `test` over its finished runs."""
    bt = bench_test(campaign.tests[test].template)
    done = [r for r in results if r["status"] == "done"]
    core_s = [r["wall_s"] * campaign.engine.mpi_ranks for r in done]
    reasons = sorted({r["reason"] or r["failure"] for r in results if r["status"] != "done"})
    why = {"why": reasons[0] + (f" (and {len(reasons) - 1} more)" if len(reasons) > 1 else "")} if reasons else {}
    rows = []
    for reading in bt.readings:
        values = [r["responses"][reading] for r in done if reading in r["responses"]]
        if not values:
            continue
        sd = statistics.stdev(values) if len(values) > 1 else 0.0
        cs = statistics.mean(core_s)
        rows.append({"test": test, "reading": reading, "unit": bt.responses[reading], "n": len(values),
                     "failed": len(results) - len(done), "mean": statistics.mean(values), "sd": sd,
                     "core_s": cs, "merit": sd * math.sqrt(cs)} | why)
    if not rows:
        rows.append({"test": test, "reading": "-", "unit": "", "n": 0, "failed": len(results), "mean": math.nan,
                     "sd": math.nan, "core_s": math.nan, "merit": math.nan} | why)
    return rows


def main(argv: list[str]) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("campaign", type=Path)
    ap.add_argument("tests", nargs="*")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--keep", type=Path, help="leave the run folders here")
    args = ap.parse_args(argv)
    campaign = load_campaign(args.campaign)
    tests = args.tests or list(campaign.tests)
    if unknown := [t for t in tests if t not in campaign.tests]:
        ap.error(f"{args.campaign}: no test {', '.join(unknown)}; its tests: {', '.join(campaign.tests)}")
    print(header(f"bench/noise.py: seed noise per core-second of {args.campaign.name}'s readings "
                 f"({args.seeds} seeds at the declared contact values, 2 runs at a time)"))
    print(f"{'test':14s} {'reading':18s} {'unit':6s} {'n':>2s} {'mean':>10s} {'sd':>9s} {'core-s':>7s} "
          f"{'sd*sqrt(core-s)':>16s}")
    with tempfile.TemporaryDirectory() as scratch, ThreadPoolExecutor(2) as pool:
        tmp = args.keep or scratch
        for test in tests:
            seeds = 1 if bench_test(campaign.tests[test].template).deterministic else args.seeds
            results = list(pool.map(lambda i: simulate_once(campaign, test, {}, {}, i, Path(tmp) / f"{test}_{i}"),
                                    range(seeds)))
            for r in noise_rows(campaign, test, results):
                print(f"{r['test']:14s} {r['reading']:18s} {r['unit']:6s} {r['n']:2d} {r['mean']:10.4g} "
                      f"{r['sd']:9.3g} {r['core_s']:7.1f} {r['merit']:16.3g}"
                      + (f"  failed {r['failed']}" if r["failed"] else "") + (f"  {r['why']}" if "why" in r else ""),
                      flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
