"""Read LIGGGHTS/LAMMPS text dumps (`dump ... custom ... id type x y z radius ...`).

Only the last snapshot of a file is returned: bench tests dump the settled state at the end,
and a file may hold several `ITEM: TIMESTEP` blocks. Gzipped dumps (`*.gz`) are read too.
"""

from __future__ import annotations

import gzip
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

_INT_COLUMNS = ("id", "type", "mol", "proc", "procp1")


@dataclass(frozen=True)
class Snapshot:
    """One dump snapshot.

    timestep: the `ITEM: TIMESTEP` value. box: ((xlo, xhi), (ylo, yhi), (zlo, zhi)) in
    simulation units (m for SI decks; the bounding box for a triclinic cell).
    boundary: the boundary flags of the header, e.g. ("pp", "pp", "ff").
    atoms: one row per atom, columns named as in `ITEM: ATOMS`, sorted by `id` if present.
    """

    timestep: int
    box: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]
    boundary: tuple[str, ...]
    atoms: pd.DataFrame


def read_dump(path: str | Path) -> Snapshot:
    """Return the last snapshot of a text dump file.

    Raises ValueError if the file is empty, holds no snapshot, or its last snapshot is
    truncated or malformed (e.g. the run died while writing it).
    """
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as fh:
        text = fh.read()
    start = text.rfind("ITEM: TIMESTEP")
    if start < 0:
        raise ValueError(f"{path}: no 'ITEM: TIMESTEP' found (empty or not a text dump)")
    if not text.endswith("\n"):
        raise ValueError(f"{path}: last snapshot is truncated (file does not end in a newline)")
    try:
        return _parse_snapshot(text[start:].splitlines())
    except ValueError as exc:
        raise ValueError(f"{path}: last snapshot is truncated or malformed: {exc}") from None


def _parse_snapshot(lines: list[str]) -> Snapshot:
    """Parse one snapshot starting at its `ITEM: TIMESTEP` line."""
    if len(lines) < 9:
        raise ValueError(f"header has {len(lines)} of its 9 lines")
    timestep = int(lines[1])
    if not lines[2].startswith("ITEM: NUMBER OF ATOMS"):
        raise ValueError(f"expected 'ITEM: NUMBER OF ATOMS', got {lines[2]!r}")
    n_atoms = int(lines[3])
    if not lines[4].startswith("ITEM: BOX BOUNDS"):
        raise ValueError(f"expected 'ITEM: BOX BOUNDS', got {lines[4]!r}")
    flags = lines[4].split()[3:]
    boundary = tuple(f for f in flags if f not in ("xy", "xz", "yz"))
    box = tuple(_bounds(lines[5 + i]) for i in range(3))
    if not lines[8].startswith("ITEM: ATOMS"):
        raise ValueError(f"expected 'ITEM: ATOMS', got {lines[8]!r}")
    columns = lines[8].split()[2:]
    rows = [ln for ln in lines[9 : 9 + n_atoms] if ln.strip()]
    if len(rows) != n_atoms:
        raise ValueError(f"header says {n_atoms} atoms, found {len(rows)} lines")
    data = np.loadtxt(io.StringIO("\n".join(rows)), ndmin=2) if rows else np.empty((0, len(columns)))
    if data.shape[1] != len(columns):
        raise ValueError(f"{len(columns)} columns in header, {data.shape[1]} in data")
    atoms = pd.DataFrame(data, columns=columns)
    for col in _INT_COLUMNS:
        if col in atoms:
            atoms[col] = atoms[col].astype(np.int64)
    if "id" in atoms:
        atoms = atoms.sort_values("id", ignore_index=True)
    return Snapshot(timestep=timestep, box=box, boundary=boundary, atoms=atoms)


def _bounds(line: str) -> tuple[float, float]:
    """(lo, hi) from a box line ("lo hi" or "lo hi tilt")."""
    lo, hi = (float(v) for v in line.split()[:2])
    return lo, hi
