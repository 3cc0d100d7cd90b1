"""A published study's values, as data: the file `dem-calib replicate` sets beside
dem-calib's outputs (campaigns/fang2025-study.yaml is the reference study's).

Each row holds one published number (as printed, where that is not a plain number: a
bound "<0.0001" or a range "5-6"), where dem-calib's counterpart comes from (`source`) and
a plain note on why the two differ. The study's run tables ship as CSV files next to the
study file; its published ANOVA tables are given term by term and expand into one row per
printed cell. Every mistake is a CampaignError with the file, line and field.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import Field, ValidationError, field_validator, model_validator

from .analysis.terms import LETTERS, model_terms, term_label
from .source import Strict, field_error, read_yaml

ANOVA_COLUMNS = ("sum_sq", "df", "F", "p")
ANOVA_ROWS = ("Model", "Residual", "Lack of fit", "Pure error", "Cor total")
STATISTICS = ("r2", "adj_r2", "pred_r2")


class RunTable(Strict):
    """A run table of the study (CSV next to the study file), fitted as dem-calib's `fit`
    command fits it: factor columns in actual units with their values at coded -1 and +1."""
    file: str
    response: str
    factors: dict[str, tuple[float, float]] = Field(min_length=1, description="column: [low, high]")
    model: Literal["linear", "2fi", "quadratic"] = "quadratic"

    @field_validator("factors")
    @classmethod
    def _ordered(cls, v):
        for name, (low, high) in v.items():
            if not low < high:
                raise ValueError(f"{name}: low ({low}) must be below high ({high})")
        return v

    def labels(self) -> set[str]:
        """Term labels of the table's model (A, AB, A^2, ...) and the ANOVA's other rows."""
        letters = list(LETTERS[:len(self.factors)])
        return {term_label(t, letters) for t in model_terms(len(letters), self.model)} | set(ANOVA_ROWS)


Outputs = Annotated[list[str], Field(min_length=1)]


class _FromOutput(Strict):
    output: Outputs = Field(description="output names (campaign names), the first one holding the value wins")

    @field_validator("output", mode="before")
    @classmethod
    def _listed(cls, v):
        return [v] if isinstance(v, str) else v


class ParameterSource(_FromOutput):
    """A contact value in an output's calibration.json: calibrated, or held fixed."""
    kind: Literal["parameter"]
    name: str = Field(pattern=r"^[A-Za-z0-9_]+-[A-Za-z0-9_]+\.(restitution|static_friction|rolling_friction|cohesion)$")


class VerificationSource(_FromOutput):
    """A verified measurement in an output's calibration.json."""
    kind: Literal["verification"]
    test: str
    response: str
    value: Literal["measured", "simulated_mean", "abs_error_percent"] = "simulated_mean"


class SimulatedSource(_FromOutput):
    """A response of `dem-calib simulate` outputs (result.json): the mean over the runs."""
    kind: Literal["simulated"]
    response: str


class FitSource(Strict):
    """A number of dem-calib's fit of a run table: an ANOVA cell, a fit statistic, or the
    surface's prediction at actual factor values."""
    kind: Literal["fit"]
    table: str
    term: str | None = None
    column: Literal["sum_sq", "df", "F", "p"] | None = None
    statistic: Literal["r2", "adj_r2", "pred_r2"] | None = None
    predict: dict[str, float] | None = None

    @model_validator(mode="after")
    def _one(self):
        given = [self.term is not None and self.column is not None, self.statistic is not None,
                 self.predict is not None]
        if sum(given) != 1 or (self.term is None) != (self.column is None):
            raise ValueError("give exactly one of: term and column, statistic, predict")
        return self


class NoSource(Strict):
    """dem-calib has no counterpart yet; `reason` says why."""
    kind: Literal["none"]
    reason: str


Source = Annotated[Union[ParameterSource, VerificationSource, SimulatedSource, FitSource, NoSource],
                   Field(discriminator="kind")]


class Row(Strict):
    quantity: str
    section: str
    unit: str = ""
    study: float | None = Field(description="the published number; null where none is printed")
    printed: str | None = Field(default=None, description="as printed, when not a plain number")
    source: Source
    note: str = ""


Printed = Union[float, str, None]


def printed_number(value: Printed) -> tuple[float | None, str | None]:
    """A printed cell -> (number, text as printed unless a plain number): 0.36 -> (0.36,
    None); '<0.0001' -> (0.0001, '<0.0001'); None (blank) -> (None, 'blank')."""
    if value is None:
        return None, "blank"
    if isinstance(value, (int, float)):
        return float(value), None
    text = value.strip()
    try:
        number = float(text.lstrip("<>"))
    except ValueError:
        raise ValueError(f"{value!r}: expected a number, '<number' or '>number'") from None
    if not math.isfinite(number):
        raise ValueError(f"{value!r} is not finite")
    return number, text


class PublishedAnova(Strict):
    """A published ANOVA table, term by term as printed, and the run table it analyses."""
    name: str
    section: str
    table: str
    terms: dict[str, dict[Literal["sum_sq", "df", "F", "p"], Printed]]
    notes: dict[str, str] = Field(default_factory=dict, description="a column's note for every term")
    term_notes: dict[str, str] = Field(default_factory=dict,
                                       description="'<term>' or '<term> <column>': overrides the column's")

    @field_validator("terms")
    @classmethod
    def _numbers(cls, v):
        for term, cells in v.items():
            for column, cell in cells.items():
                try:
                    printed_number(cell)
                except ValueError as exc:
                    raise ValueError(f"{term} {column}: {exc}") from None
        return v


class Study(Strict):
    study: str = Field(description="the citation")
    rolling_friction_convention: Literal["liggghts", "edem"] = Field(
        description="the convention of the study's rolling-friction values")
    tables: dict[str, RunTable] = Field(default_factory=dict)
    replication: list[Row] = Field(default_factory=list)
    validation: list[Row] = Field(default_factory=list)
    anova: list[PublishedAnova] = Field(default_factory=list)

    @model_validator(mode="after")
    def _tables_named(self):
        for group in ("replication", "validation"):
            for i, row in enumerate(getattr(self, group)):
                s = row.source
                if isinstance(s, FitSource):
                    where = f"{group}: {i}: source"
                    if s.table not in self.tables:
                        raise ValueError(f"{where}: table {s.table!r} is not one of {sorted(self.tables)}")
                    table = self.tables[s.table]
                    if s.term is not None and s.term not in table.labels():
                        raise ValueError(f"{where}: term {s.term!r} is not one of {sorted(table.labels())}")
                    if s.predict is not None and set(s.predict) != set(table.factors):
                        raise ValueError(f"{where}: predict needs every factor of {s.table}: "
                                         f"{sorted(table.factors)}")
        for i, a in enumerate(self.anova):
            if a.table not in self.tables:
                raise ValueError(f"anova: {i}: table {a.table!r} is not one of {sorted(self.tables)}")
            unknown = set(a.terms) - self.tables[a.table].labels()
            if unknown:
                raise ValueError(f"anova: {i}: term {sorted(unknown)[0]!r} is not one of "
                                 f"{sorted(self.tables[a.table].labels())}")
        return self


def _loc_of(msg: str) -> tuple[tuple, str]:
    """'replication: 3: source: ...' -> (('replication', 3, 'source'), '...')."""
    parts = msg.split(": ")
    loc = []
    for part in parts[:-1]:
        if part.isdigit():
            loc.append(int(part))
        elif part in ("replication", "validation", "anova", "source", "tables"):
            loc.append(part)
        else:
            break
    return tuple(loc), ": ".join(parts[len(loc):])


def load_study(path: str | Path) -> Study:
    """Read and validate a study file; its run tables must exist (relative to the file)."""
    path = Path(path)
    doc, data = read_yaml(path, "study file")
    try:
        study = Study.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        msg = err["msg"].removeprefix("Value error, ")
        loc = tuple(err["loc"])
        if not loc:
            loc, msg = _loc_of(msg)
        raise field_error(path, doc, loc, msg) from None
    for name, table in study.tables.items():
        if not table_path(path, table).is_file():
            raise field_error(path, doc, ("tables", name, "file"),
                              f"no such file: {table_path(path, table)}")
    return study


def table_path(study_file: str | Path, table: RunTable) -> Path:
    return Path(study_file).parent / table.file
