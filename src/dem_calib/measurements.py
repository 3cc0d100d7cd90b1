"""Measurements: one measured response of a bench test, the CSV reader for a table of
them, and the measurement cases (test and conditions) a calibration must run."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

from pydantic import ConfigDict, Field

from .source import CampaignError, Strict


class Measurement(Strict):
    """One measured response of a bench test; extra condition columns set test settings."""
    model_config = ConfigDict(extra="allow", frozen=True)
    test: str
    response: str
    value: float
    std: float | None = Field(default=None, ge=0)
    n: int | None = Field(default=None, ge=1)
    held_out: bool = False
    target: bool = Field(default=True, description="solved for by the calibration; false: only "
                                                     "checked, by verification and the loop")

    @property
    def conditions(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


def read_measurements(path: Path) -> list[dict]:
    """Rows of `test,response,value,std,n[,conditions...]`; numbers parsed, blanks dropped."""
    try:
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except OSError as exc:
        raise CampaignError(path, None, "measurements", f"cannot read: {exc.strerror}") from None
    out = []
    for i, row in enumerate(rows, start=2):
        clean = {}
        for k, v in row.items():
            if k is None or v is None or v.strip() == "":
                continue
            clean[k.strip()] = _number(v.strip())
        for required in ("test", "response", "value"):
            if required not in clean:
                raise CampaignError(path, i, required, "missing value")
        if not isinstance(clean["value"], float) or not math.isfinite(clean["value"]):
            raise CampaignError(path, i, "value", f"not a number: {row['value']!r}")
        out.append(clean)
    if not out:
        raise CampaignError(path, 1, "measurements", "no measurement rows")
    return out


def _number(text: str):
    try:
        return float(text)
    except ValueError:
        return {"true": True, "false": False}.get(text.lower(), text)


def calibration_targets(campaign) -> list[Measurement]:
    """The measurements a calibration solves for (held-out ones only validate, and
    `target: false` ones are only checked)."""
    return [m for m in campaign.measurements if m.target and not m.held_out]


def measurement_cases(measurements) -> list[tuple[str, tuple]]:
    """Distinct (test, conditions) of the measurements, in their order: what must be run."""
    return list(dict.fromkeys(case_of(m) for m in measurements))


def case_of(m) -> tuple[str, tuple]:
    return m.test, tuple(sorted(m.conditions.items()))


def case_label(case: tuple[str, tuple]) -> str:
    """'funnel' or 'funnel[plate_radius=0.025]': the `case` column of runs.csv."""
    test, conditions = case
    return f"{test}[{','.join(f'{k}={v}' for k, v in conditions)}]" if conditions else test
