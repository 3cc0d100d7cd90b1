"""CSV and JSON outputs of a campaign (DESIGN section 4)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from ..execution.store import write_json
from ..manifest import atomic
from .material import write_card


def write_tables(result) -> list[Path]:
    """runs.csv, every stage's own files (`StageResult.files`: anova_<stage>_<response>.csv
    or surrogate_<stage>_<response>.json of a design's surfaces, screening_<stage>.csv,
    ascent_<stage>.csv, sequence_<stage>.csv, calibration.json and family.csv, loop.json,
    advise.json), the material card (material.json, material.liggghts, material_edem.csv)
    and page 1's tables (parameters.csv, verification.csv) into the output folder."""
    out = Path(result.out)
    written = [_csv(result.runs, out / "runs.csv")]
    for name, data in {name: data for r in result.stages for name, data in r.files().items()}.items():
        written.append(out / name)
        if isinstance(data, dict):
            write_json(written[-1], data)
        else:
            _csv(data, written[-1])
    written += write_card(result) + write_answer_tables(result)
    return written


def write_answer_tables(result) -> list[Path]:
    """parameters.csv and verification.csv: page 1's tables, unrounded. A rolling friction
    row names the convention of its `value` and interval (the campaign's) and gives the
    value and interval in both (`_liggghts`, `_edem`); other rows repeat their value there."""
    cal, out, written = result.calibration or {}, Path(result.out), []
    if cal.get("parameters"):
        rows = [_parameter_row(n, p) for n, p in cal["parameters"].items()]
        written.append(_csv(pd.DataFrame(rows), out / "parameters.csv"))
    if cal.get("verification"):
        keys = ["test", "response", "unit", "measured", "measured_std", "simulated_mean", "simulated_std", "n", "error",
                "error_percent", "tolerance", "met", "held_out"]
        rows = [{k: v.get(k) for k in keys} | {"conditions": json.dumps(v.get("conditions") or {})}
                for v in cal["verification"]]
        written.append(_csv(pd.DataFrame(rows), out / "verification.csv"))
    return written


def _parameter_row(name: str, p: dict) -> dict:
    """A parameters.csv row of a calibration.json parameter."""
    interval = p.get("interval_95") or [None, None]
    row = {"parameter": name, "convention": p.get("convention") or "", "value": p["value"],
           "interval_low": interval[0], "interval_high": interval[1]}
    for c in ("liggghts", "edem"):
        low, high = p.get(f"interval_95_{c}") or interval
        row |= {f"value_{c}": p.get(f"value_{c}", p["value"]), f"interval_low_{c}": low, f"interval_high_{c}": high}
    return row | {"identified": p.get("identified"), "informed": p.get("informed", True),
                  "screened_out": p.get("screened_out")}


def _csv(frame: pd.DataFrame, path: Path) -> Path:
    """`frame` as CSV at `path`, written atomically."""
    with atomic(path) as tmp:
        frame.to_csv(tmp, index=False)
    return path
