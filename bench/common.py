"""What the benchmarks share: a tiny funnel campaign (the conformance suite's, with 700
grains on a 15 mm plate) and a header naming the date and machine, so printed figures can
be filed as is."""

from __future__ import annotations

import os
import platform
import time
from pathlib import Path

from dem_calib.testing.stages import CAMPAIGN as SUITE_CAMPAIGN

CAMPAIGN = (SUITE_CAMPAIGN.replace("name: tiny", "name: bench")
            .replace("plate_radius: 0.02, n_particles: 1500", "plate_radius: 0.015, n_particles: 700")
            .split("stages:\n")[0] + "stages:\n  - {kind: box_behnken, centre_points: 1}\n"
            "engine: {jobs: 2, timeout_s: 600}\n")


def load(folder: Path):
    """The bench campaign, written into `folder` and loaded."""
    from dem_calib.campaign.loading import load_campaign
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
