"""Other readings of the same heaps, at no extra core time: the seed standard deviation of
each way of reading a funnel heap, over run folders `bench/noise.py --keep` left (the same
point, one folder per seed). Ways, each in degrees:
- sector_mean: today's angle_of_repose (a Theil-Sen line per sector, their mean);
- pooled: one Theil-Sen line through every sector's surface points at once;
- sectors_16: today's reading with 16 sectors instead of the test's;
- cone_volume: the cone of the heap's height and volume, atan(H / sqrt(3 V / (pi H))),
  V the solid of revolution under every sector's surface points;
- height_angle: today's atan(H / R98), H the median of the three highest column tops;
- top_20: atan(H20 / R98), H20 the mean of the 20 highest surface points, and apex_fit:
  atan(H0 / R98), H0 a parabola's apex fitted to the surface points within 0.3 R98 of the
  axis (heights read from more of the heap's top).

Usage: python bench/heap_readings.py CAMPAIGN.yaml TEST RUNS_DIR (RUNS_DIR holds
<TEST>_<seed>/runs/<key>/ folders).
"""

from __future__ import annotations

import math
import statistics
import sys
from pathlib import Path

import numpy as np
from scipy.stats import theilslopes

sys.path.insert(0, str(Path(__file__).parent))
from common import header  # noqa: E402

from dem_calib.benchtests import bench_test  # noqa: E402
from dem_calib.campaign.loading import load_campaign  # noqa: E402
from dem_calib.responses.angle_of_repose import heap_angle  # noqa: E402
from dem_calib.responses.dump import read_dump  # noqa: E402


def pooled_angle(heap) -> float:
    """One Theil-Sen line through every sector's surface points in the fit range (deg)."""
    lo, hi = heap.fit_range
    r = np.concatenate([s.r for s in heap.sectors])
    h = np.concatenate([s.height for s in heap.sectors])
    keep = (r >= lo) & (r <= hi)
    slope = theilslopes(h[keep], r[keep])[0]
    return math.degrees(math.atan(-slope))


def cone_volume_angle(heap) -> float:
    """The angle of the cone with the heap's height and the volume of revolution under its
    sectors' surface points (each sector its share of the turn), degrees."""
    volume = 0.0
    for s in heap.sectors:
        r, h = np.asarray(s.r), np.clip(np.asarray(s.height), 0.0, None)
        order = np.argsort(r)
        volume += np.trapezoid(h[order] * r[order], r[order]) * (2 * math.pi / len(heap.sectors))
    radius = math.sqrt(3 * volume / (math.pi * heap.height))
    return math.degrees(math.atan(heap.height / radius))


def top_heights(heap) -> tuple[float, float]:
    """(mean of the 20 highest surface points, apex of a parabola fitted within 0.3 R98)
    as angles atan(h / R98), degrees."""
    r = np.concatenate([s.r for s in heap.sectors])
    h = np.concatenate([s.height for s in heap.sectors])
    top = np.sort(h)[-20:].mean()
    near = r < 0.3 * heap.r98
    apex = np.linalg.lstsq(np.c_[np.ones(near.sum()), r[near] ** 2], h[near], rcond=None)[0][0]
    return tuple(math.degrees(math.atan2(v, heap.r98)) for v in (top, apex))


def readings(run_dir: Path, settings) -> dict[str, float]:
    test = bench_test(settings.template)
    heap = test.heap(run_dir, settings)
    atoms = read_dump(run_dir / "final.dump").atoms
    wide = heap_angle(atoms.x.to_numpy(), atoms.y.to_numpy(), atoms.z.to_numpy(), atoms.radius.to_numpy(),
                      base_z=0.0, base_radius=settings.plate_radius, n_sectors=16, axis=(0.0, 0.0))
    return ({"sector_mean": heap.angle_deg, "pooled": pooled_angle(heap), "sectors_16": wide.angle_deg,
             "cone_volume": cone_volume_angle(heap), "height_angle": heap.height_angle_deg}
            | dict(zip(("top_20", "apex_fit"), top_heights(heap))))


def main(argv: list[str]) -> None:
    campaign, test, runs = load_campaign(Path(argv[0])), argv[1], Path(argv[2])
    settings = campaign.tests[test]
    folders = sorted(p for p in runs.glob(f"{test}_*/runs/*") if (p / "final.dump").exists())
    if len(folders) < 2:
        sys.exit(f"{runs}: {len(folders)} finished {test} runs (<test>_<seed>/runs/<key>/final.dump); "
                 "a seed spread needs 2 or more (bench/noise.py --keep)")
    rows = [readings(p, settings) for p in folders]
    print(header(f"bench/heap_readings.py: ways of reading the {test} heaps of {Path(argv[0]).name} "
                 f"({len(rows)} seeds, the same runs)"))
    print(f"{'reading':14s} {'mean deg':>9s} {'sd deg':>7s}  per seed")
    for way in rows[0]:
        values = [r[way] for r in rows]
        print(f"{way:14s} {statistics.mean(values):9.2f} {statistics.stdev(values):7.2f}  "
              + " ".join(f"{v:.2f}" for v in values))


if __name__ == "__main__":
    main(sys.argv[1:])
