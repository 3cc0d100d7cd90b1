"""The film heap's levers: what each costs and what it does to the seed-to-seed scatter
of the cylinder-lift reading (campaigns/fang2025-film.yaml), at the point its Box-Behnken
calibrated (e 0.58, mu_r 0.80 EDEM, mu 0.89).

Levers, each at four seeds:
- `base`: the campaign as it is, 400 flakes of 10 um film (timestep 2.3e-6 s);
- `mass x10`, `mass x100`: the flakes 10 and 100 times heavier (`mass_scale`). The
  timestep grows with the square root of the mass. For a heap of frictional, non-cohesive
  grains the weight enters only through rho g r / G, the overlap under load, so a heavier
  film is the same lever as a softer one (G / 10 = mass x 10); what it does to the angle is
  measured here, not assumed;
- `1200` and `2400` flakes (mass x100, the tube widened to keep the column's aspect);
- `1200 flexible`: the 1200 flakes as sheets of springs that bend (`flexible`; 4.2 mm
  wide, so that their 0.7 mm spheres touch), also at film-film static friction 0.15, 0.30
  and 0.52 (the others at 0.89), and 1,200 and 2,400 sheets at fang2025-film's calibrated
  point (`calibrated`).
Both readings come from every run: the sector slope (`angle_of_repose`) and atan(H/R98)
(`height_angle`). Usage: python bench/film_heap.py [seeds, default 4] [lever ...,
default all]
"""

from __future__ import annotations

import re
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

CAMPAIGN = Path(__file__).parents[1] / "campaigns" / "fang2025-film.yaml"
POINT = {"film-film.restitution": 0.58, "film-film.rolling_friction": 0.80, "film-film.static_friction": 0.89}
FLAKE = {"side": 0.004, "spheres_per_side": 3, "thickness": 1.0e-5}
STUDY_FILM_STEEL = "film-steel: {restitution: 0.5, static_friction: 0.45, rolling_friction: 0.40}"
LEVERS = {   # name -> cylinder_lift settings over the campaign's
    "base": {},
    "mass x10": {"flake": FLAKE | {"mass_scale": 10}},
    "mass x100": {"flake": FLAKE | {"mass_scale": 100}},
    "1200, mass x100": {"flake": FLAKE | {"mass_scale": 100}, "n_particles": 1200, "cylinder_radius": 0.0216},
    "2400, mass x100": {"flake": FLAKE | {"mass_scale": 100}, "n_particles": 2400, "cylinder_radius": 0.0272},
    "1200 flexible, mass x100": {"flake": FLAKE | {"side": 0.0042, "mass_scale": 100, "flexible": True}, "n_particles": 1200,
                                 "cylinder_radius": 0.0216},
}
for _mu in (0.15, 0.30, 0.52):   # flexible sheets at lower film-film static friction
    LEVERS[f"1200 flexible, mu {_mu:.2f}"] = LEVERS["1200 flexible, mass x100"] | {
        "point": POINT | {"film-film.static_friction": _mu}}
#: sheets at fang2025-film's calibrated point (e 0.46, mu 0.459): 1,200 and 2,400 of them
CALIBRATED = POINT | {"film-film.restitution": 0.46, "film-film.static_friction": 0.459}
LEVERS["1200 flexible, calibrated"] = LEVERS["1200 flexible, mass x100"] | {"point": CALIBRATED}
LEVERS["2400 flexible, calibrated"] = LEVERS["1200 flexible, mass x100"] | {
    "point": CALIBRATED, "n_particles": 2400, "cylinder_radius": 0.0272}


def load(folder: Path):
    """The film campaign with film-steel at the study's values (Section 2.4.3) instead of
    film-steel-wall's calibration, so that the bench runs on its own."""
    text = re.sub(r"film-steel: \{calibration: [^}]*\}", STUDY_FILM_STEEL, CAMPAIGN.read_text())
    (folder / CAMPAIGN.name).write_text(text)
    return load_campaign(folder / CAMPAIGN.name)


def main(n_seeds: int = 4, levers: list[str] | None = None) -> None:
    launcher = Launcher()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        campaign = load(root)
        specs = [build_run(campaign, "lift", over.get("point", POINT), seed, launcher.version,
                           labels={"lever": lever, "seed": seed},
                           settings_override={k: v for k, v in over.items() if k != "point"})
                 for lever, over in LEVERS.items() if lever in (levers or LEVERS) for seed in range(n_seeds)]
        for spec, record in LocalExecutor(2).map(specs, root, launcher, 3600):
            responses = record.get("responses") or {}
            rows.append({"lever": spec.labels["lever"], "seed": spec.labels["seed"], "state": record["state"],
                         "wall_s": record.get("wall_s"), "timestep_s": _timestep(root / "runs" / spec.key),
                         "angle": responses.get("angle_of_repose"), "height_angle": responses.get("height_angle"),
                         "on_plate": responses.get("particles_on_plate"), "failure": record.get("kind")})
            print(rows[-1], file=sys.stderr, flush=True)
    report(pd.DataFrame(rows))


def _timestep(run_dir: Path) -> float | None:
    for line in (run_dir / "in.deck").read_text().splitlines():
        if line.startswith("timestep"):
            return float(line.split()[1])
    return None


def report(runs: pd.DataFrame) -> None:
    print(header(f"bench/film_heap.py: film heap levers at e 0.58, mu_r 0.80 (EDEM), mu 0.89 unless the lever names it ({CAMPAIGN.name})"))
    print(runs.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    done = runs[runs.state == "done"]
    table = done.groupby("lever", sort=False).agg(
        runs=("seed", "size"), timestep_s=("timestep_s", "first"), wall_s_mean=("wall_s", "mean"),
        angle_mean=("angle", "mean"), angle_sd=("angle", "std"),
        height_angle_mean=("height_angle", "mean"), height_angle_sd=("height_angle", "std"))
    print("# per lever (sd: seed-to-seed standard deviation, degrees; wall time with two runs at a time):")
    print(table.to_string(float_format=lambda v: f"{v:.3g}"))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 4, sys.argv[2:] or None)
