"""Reading the trajectories that single-particle decks print with `fix print ... file`."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .common import RunFailed

TRAJECTORY = "trajectory.txt"


def read_trajectory(run_dir: Path, columns: int) -> np.ndarray:
    """Rows of `columns` numbers from `trajectory.txt` (after its title line); a row of
    another width is skipped, and a file that ends mid-line (a finished run's does not: a
    cut number would read as another) is `missing_output`."""
    path = Path(run_dir) / TRAJECTORY
    if not path.exists():
        raise RunFailed("missing_output", f"no {TRAJECTORY}")
    text = path.read_text()
    if text and not text.endswith("\n"):
        raise RunFailed("missing_output", f"{TRAJECTORY} ends mid-line")
    try:
        rows = [[float(v) for v in line.split()] for line in text.splitlines()[1:]
                if len(line.split()) == columns]
    except ValueError as exc:
        raise RunFailed("missing_output", f"unreadable {TRAJECTORY}: {exc}") from None
    if len(rows) < 3:
        raise RunFailed("missing_output", f"{TRAJECTORY} has {len(rows)} rows")
    return np.array(rows)
