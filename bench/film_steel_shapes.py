"""The film's shape in the film-steel wall tests (campaigns/film-steel-wall.yaml): what a
rigid flake, a flexible sheet and a ball (a crumpled piece) give in the drop and on the
slope, against the lab's readings (Section 2.4.3: S1 = 30 mm, t2 = 0.16 s, S = 150 mm).

- drop: the normal restitution and down-slope ratio of the rebound, S1 and t2, over a grid
  of film-steel friction and deck restitution, for the sheet and the rigid flake. S1 and
  t2 together ask a normal restitution of 0.57 and a down-slope ratio of 0.37
  (`dem-calib measure collision`).
- slope: S from L = 140 mm up the 45-degree slope, for the three shapes over friction (and
  rolling friction for the ball), beside the lossless slide L (sin / mu - cos).
All runs are deterministic (one run a point). Usage: python bench/film_steel_shapes.py
"""

from __future__ import annotations

import itertools
import math
import sys
import tempfile
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))
from common import header  # noqa: E402

from dem_calib.execution.build import build_run  # noqa: E402
from dem_calib.campaign.loading import load_campaign  # noqa: E402
from dem_calib.execution.launcher import Launcher  # noqa: E402
from dem_calib.execution.local import LocalExecutor  # noqa: E402

CAMPAIGN = Path(__file__).parents[1] / "campaigns" / "film-steel-wall.yaml"
SHEET = {"side": 0.0042, "spheres_per_side": 3, "thickness": 1.0e-5, "flexible": True}
RIGID = {"side": 0.004, "spheres_per_side": 3, "thickness": 1.0e-5}
SHAPES = {"sheet": {"flake": SHEET}, "rigid flake": {"flake": RIGID}, "ball": {"flake": None}}
L_M, SLOPE_DEG = 0.140, 45.0


def points() -> list[tuple[str, str, dict, dict]]:
    """(test, shape, pair values, settings) of every run."""
    out = []
    for shape in ("sheet", "rigid flake"):
        for mu, e in itertools.product((0.36, 0.40, 0.44), (0.55, 0.60, 0.83)):
            out.append(("collision", shape, {"film-steel.static_friction": mu, "film-steel.restitution": e},
                        SHAPES[shape]))
    for shape in ("sheet", "rigid flake"):
        for mu in (0.36, 0.40, 0.44):
            out.append(("roll", shape, {"film-steel.static_friction": mu, "film-steel.restitution": 0.6},
                        SHAPES[shape]))
    for mu, mu_r in itertools.product((0.40, 0.44), (0.2, 0.3, 0.4)):
        out.append(("roll", "ball", {"film-steel.static_friction": mu, "film-steel.rolling_friction": mu_r,
                                     "film-steel.restitution": 0.6}, SHAPES["ball"]))
    return out


def main() -> None:
    launcher = Launcher()
    campaign = load_campaign(CAMPAIGN)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        specs = [build_run(campaign, test, values, 0, launcher.version, labels={"shape": shape, **values},
                           settings_override=settings) for test, shape, values, settings in points()]
        for spec, record in LocalExecutor(2).map(specs, root, launcher, 600):
            r = record.get("responses") or {}
            mu = spec.labels["film-steel.static_friction"]
            rows.append({"test": spec.test, "shape": spec.labels["shape"], "mu": mu,
                         "e_deck": spec.labels.get("film-steel.restitution"),
                         "mu_r": spec.labels.get("film-steel.rolling_friction"), "state": record["state"],
                         "e_normal": r.get("restitution"), "down_slope_ratio": r.get("tangential_ratio"),
                         "S1_mm": 1000 * r["landing_distance"] if "landing_distance" in r else None,
                         "t2_s": r.get("flight_time"),
                         "S_mm": 1000 * r["roll_distance"] if "roll_distance" in r else None,
                         "S_lossless_mm": None if spec.labels["shape"] == "ball" else  # a slider's bound
                         1000 * L_M * (math.sin(math.radians(SLOPE_DEG)) / mu - math.cos(math.radians(SLOPE_DEG))),
                         "eq12": r.get("rolling_friction_eq12"), "wall_s": record.get("wall_s")})
    table = pd.DataFrame(rows).sort_values(["test", "shape", "mu", "e_deck", "mu_r"])
    print(header("bench/film_steel_shapes.py: the film's shape in the film-steel drop and slope "
                 "(the lab: S1 30 mm, t2 0.16 s, S 150 mm)"))
    fmt = lambda v: f"{v:.3g}"
    drop = table[table.test == "collision"].dropna(axis=1, how="all").drop(columns=["test", "S_lossless_mm"])
    print("# drop from 150 mm onto the 45-degree plate (one run a point):")
    print(drop.to_string(index=False, float_format=fmt))
    slope = table[table.test == "roll"].dropna(axis=1, how="all").drop(columns=["test"])
    print("# released 140 mm up the 45-degree slope (S on the flat; Eq. 12 on it):")
    print(slope.to_string(index=False, float_format=fmt))


if __name__ == "__main__":
    main()
