"""Measurements: one measured response of a bench test, the CSV reader for a table of
them, and the measurement cases (test and conditions) a calibration must run."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

from pydantic import ConfigDict, Field, field_validator

from .source import CampaignError, Strict, decode_text


#: the numeric columns of a measurement row, and every column that is not a test condition
NUMBERS = ("value", "std", "n", "tolerance", "tolerance_percent")
COLUMNS = ("test", "response", *NUMBERS, "held_out", "target")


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
    tolerance: float | None = Field(default=None, gt=0, description="accepted |error| of its verification, "
                                    "in the response's units (the stage's tolerance otherwise)")
    tolerance_percent: float | None = Field(default=None, gt=0, le=100, description="accepted |error| of its "
                                            "verification in percent of its value")

    @field_validator("std")
    @classmethod
    def _not_exact(cls, v: float | None):
        if v == 0:
            raise ValueError("0 would make the reading exact and weigh the solve without limit: give the "
                             "spread of its repeats, or leave std out (then 1 % of its value)")
        return v

    @property
    def conditions(self) -> dict[str, Any]:
        return dict(self.model_extra or {})


def read_measurements(path: Path) -> list[dict]:
    """Rows of `test,response,value,std,n[,conditions...]`; numbers parsed, blanks dropped."""
    return read_measurement_rows(path)[0]


def read_measurement_rows(path: Path) -> tuple[list[dict], list[int]]:
    """The rows of a measurements CSV and each row's line in the file (1-based, the header
    is line 1). Undecodable text, ragged rows, another delimiter, missing or non-finite
    values and repeated rows are CampaignErrors naming the CSV's line."""
    path = Path(path)
    text = decode_text(path, "measurements CSV")
    reader = csv.reader(text.splitlines(keepends=True))
    try:
        header = next(reader, None)
    except csv.Error as exc:
        raise CampaignError(path, 1, "", f"not a readable CSV: {exc}") from None
    if not header or not any(h.strip() for h in header):
        raise CampaignError(path, 1, "measurements", "empty file: expected a header test,response,value,std,n")
    header = [h.strip() for h in header]
    if len(header) == 1 and header[0].count(";") >= 2:
        raise CampaignError(path, 1, "", "the file is separated by semicolons (a spreadsheet's export in a "
                            "comma-decimal locale?); dem-calib reads comma-separated CSV with a decimal "
                            "point: test,response,value,std,n")
    if len(header) == 1 and header[0].count("\t") >= 2:
        raise CampaignError(path, 1, "", "the file is separated by tabs; dem-calib reads comma-separated "
                            "CSV: test,response,value,std,n")
    for required in ("test", "response", "value"):
        if required not in header:
            raise CampaignError(path, 1, required, f"header has no {required!r} column (it has "
                                f"{', '.join(header)}); expected test,response,value,std,n")
    dup = [h for h in header if header.count(h) > 1]
    if dup:
        raise CampaignError(path, 1, dup[0], "column appears twice in the header")
    out, lines, seen = [], [], {}
    while True:
        try:
            row = next(reader)
        except StopIteration:
            break
        except csv.Error as exc:
            raise CampaignError(path, reader.line_num, "", f"not a readable CSV row: {exc}") from None
        line = reader.line_num
        if not any(c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise CampaignError(path, line, "", f"row has {len(row)} fields, the header has {len(header)} "
                                f"({','.join(header)}): a missing or extra comma (a decimal comma?)")
        clean = {}
        for k, v in zip(header, row):
            if v.strip() == "":
                continue
            clean[k] = _number(v.strip())
        for required in ("test", "response", "value"):
            if required not in clean:
                raise CampaignError(path, line, required, "missing value")
        for k in NUMBERS:
            if k in clean and not isinstance(clean[k], float):
                raise CampaignError(path, line, k, f"not a number: {clean[k]!r}")
            if k in clean and not math.isfinite(clean[k]):
                raise CampaignError(path, line, k, f"{clean[k]} is not a finite number")
        if "n" in clean and float(clean["n"]).is_integer():
            clean["n"] = int(clean["n"])
        key = (clean["test"], clean["response"],
               tuple(sorted((k, v) for k, v in clean.items() if k not in COLUMNS)))
        if key in seen:
            raise CampaignError(path, line, "", f"repeats the measurement of line {seen[key]} (test "
                                f"{clean['test']}, response {clean['response']}, same conditions): give one "
                                "row per measurement, repeats as its std and n")
        seen[key] = line
        out.append(clean)
        lines.append(line)
    if not out:
        raise CampaignError(path, 1, "measurements", "no measurement rows")
    return out, lines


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


def target_scale(m) -> float:
    """What one unit of a target's standardised error is: its measurement std, else 1 %
    of its value (targets in different units must be weighed against each other)."""
    return float(m.std or 0.01 * abs(m.value) or 1.0)


def family_measurement(m) -> tuple:
    """A measurement as the family takes it (`analysis.identification.family`): its
    (value, std, n), or a reading with no std known to its scale, as the solver weighs it
    (taken as exact, a deterministic test's near-exact surface would pin the family to a
    width of nothing, and conflicting readings to their own compromise, not the solver's)."""
    return (m.value, m.std, m.n) if m.std is not None else (m.value, target_scale(m))
