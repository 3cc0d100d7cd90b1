"""What the benchmarks share: a tiny funnel campaign (the tests' 700 grains on a 15 mm
plate) and a header naming the date and machine, so printed figures can be filed as is."""

from __future__ import annotations

import os
import platform
import time
from pathlib import Path

CAMPAIGN = """\
name: bench
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-soil: {restitution: 0.5, static_friction: 0.75, rolling_friction: 0.5, cohesion: 50000}
parameters:
  soil-soil.restitution: {low: 0.4, high: 0.6}
  soil-soil.static_friction: {low: 0.5, high: 1.0}
  soil-soil.rolling_friction: {low: 0.2, high: 0.9}
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.015, n_particles: 700}
measurements:
  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}
stages:
  - {kind: box_behnken, centre_points: 1}
engine: {jobs: 2, timeout_s: 600}
"""


def load(folder: Path):
    """The bench campaign, written into `folder` and loaded."""
    from dem_calib.config import load_campaign
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "campaign.yaml"
    path.write_text(CAMPAIGN)
    return load_campaign(path)


def header(title: str) -> str:
    cpu = "?"
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo")
                   if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    from dem_calib.execution.launcher import liggghts_version
    return (f"# {title}\n# {time.strftime('%Y-%m-%d %H:%M')}, {platform.system()} {platform.machine()}, "
            f"{os.cpu_count()} cores ({cpu}), {liggghts_version('liggghts')}")
