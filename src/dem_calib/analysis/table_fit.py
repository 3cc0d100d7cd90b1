"""Fit a response surface to any CSV table (lab data, a paper's run table) whose factor
columns are in actual units, optionally solve a target on it, and write the results.

Factors are given as ``NAME:LOW:HIGH`` (the column and the actual values coded -1 and +1);
they get Design-Expert letters A, B, C ... in the order given. Every user mistake raises
:class:`TableError` with the file and, where there is one, the line and the column.

Pure functions: :func:`parse_factor`, :func:`read_table`, :func:`fit_table`,
:func:`fit_document`, :func:`summary_text`; :func:`write_fit` writes ``anova.csv`` and
``fit.json``.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..doe.coding import to_actual, to_coded
from ._json import plain
from .response_surface import ResponseSurface, fit_response_surface, reduce
from .target import TargetSolution, solve_target
from .terms import LETTERS, MODELS, model_terms

MODEL_CHOICES = ("auto", *MODELS)
CODED_DECIMALS = 12  # drop the float noise of (x - centre) / half, so replicates group exactly


class TableError(ValueError):
    """A user mistake in a table or in the options describing it."""

    def __init__(self, message: str, file: str | Path | None = None, line: int | None = None,
                 column: str | None = None):
        self.file, self.line, self.column, self.message = file, line, column, message
        where = [str(file)] if file is not None else []
        if line is not None:
            where.append(f"line {line}")
        if column is not None:
            where.append(f"column {column!r}")
        super().__init__(f"{', '.join(where)}: {message}" if where else message)


@dataclass(frozen=True)
class Factor:
    """A table column used as a factor; ``low`` and ``high`` are the actual values coded
    -1 and +1."""

    name: str
    low: float
    high: float


@dataclass(frozen=True, eq=False)
class TableFit:
    """Result of :func:`fit_table`: the surface in coded units, the factors in --factor
    order and, with a target, its solution."""

    path: str
    response: str
    factors: tuple[Factor, ...]
    actual: pd.DataFrame
    surface: ResponseSurface
    solution: TargetSolution | None = None
    format: "TableFormat" = None
    data_warnings: tuple[str, ...] = ()

    @property
    def lows(self) -> np.ndarray:
        return np.array([f.low for f in self.factors])

    @property
    def highs(self) -> np.ndarray:
        return np.array([f.high for f in self.factors])


def parse_factor(spec: str) -> Factor:
    """``NAME:LOW:HIGH`` -> :class:`Factor` (the name may itself contain colons)."""
    parts = spec.rsplit(":", 2)
    if len(parts) != 3 or not parts[0].strip():
        raise TableError(f"--factor {spec!r}: expected NAME:LOW:HIGH, e.g. restitution:0.4:0.6")
    name, low_text, high_text = (p.strip() for p in parts)
    values = []
    for label, text in (("LOW", low_text), ("HIGH", high_text)):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise TableError(f"--factor {spec!r}: {label} {text!r} is not a finite number "
                             "(expected NAME:LOW:HIGH)")
        values.append(value)
    low, high = values
    if low >= high:
        raise TableError(f"--factor {spec!r}: LOW ({low:g}) must be below HIGH ({high:g})")
    return Factor(name, low, high)


SEPARATORS = (",", ";", "\t")
SEPARATOR_NAMES = {",": "comma", ";": "semicolon", "\t": "tab"}
_DECIMAL_COMMA = re.compile(r"^[+-]?(\d+,\d*|,\d+)([eE][+-]?\d+)?$")


@dataclass(frozen=True)
class TableFormat:
    """How a table was read: its field separator and decimal mark."""

    separator: str = ","
    decimal: str = "."

    def as_dict(self) -> dict:
        return {"separator": SEPARATOR_NAMES[self.separator], "decimal": self.decimal}


def read_table(path: str | Path, columns: list[str]) -> pd.DataFrame:
    """The named columns of a CSV file (header on the first line) as floats, one row per
    data line; blank lines are skipped. The index holds each row's line number in the
    file; ``attrs["format"]`` the :class:`TableFormat` it was read with. Other columns may
    hold anything.

    The separator is sniffed (comma, semicolon or tab: the one that splits the header
    into several fields and every data line into as many); in a semicolon- or
    tab-separated file a decimal comma (``0,2``) reads as 0.2."""
    path = Path(path)
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            text = fh.read()
    except FileNotFoundError:
        raise TableError("no such file", path) from None
    except IsADirectoryError:
        raise TableError("is a directory, not a CSV file", path) from None
    except UnicodeDecodeError:
        raise TableError("is not a UTF-8 text file", path) from None
    except OSError as exc:
        raise TableError(f"cannot read: {exc.strerror}", path) from None
    separator = sniff_separator(text)
    rows = _records(text, path, separator)
    if not rows:
        raise TableError("the file is empty (expected a header line and data rows)", path)
    header_line, header = rows[0]
    header = [h.strip() for h in header]
    index = {}
    for name in columns:
        hits = [i for i, h in enumerate(header) if h == name]
        if not hits:
            raise TableError(f"no such column; the header has {', '.join(map(repr, header))}",
                             path, header_line, name)
        if len(hits) > 1:
            raise TableError("the header names this column more than once", path, header_line, name)
        index[name] = hits[0]
    data, lines, decimal = {name: [] for name in columns}, [], "."
    for line, row in rows[1:]:
        for name in columns:
            i = index[name]
            if i >= len(row):
                raise TableError(f"missing value (the row has {len(row)} fields, the header "
                                 f"{len(header)})", path, line, name)
            text = row[i].strip()
            if not text:
                raise TableError("empty cell (drop the row or fill in the value)", path, line, name)
            if _DECIMAL_COMMA.match(text):
                if separator == ",":
                    point = text.replace(",", ".")
                    raise TableError(f"decimal comma: {text!r} is not a number in a comma-separated "
                                     f"file; write {point}, or separate the fields with ';' (then "
                                     "decimal commas are read)", path, line, name)
                text, decimal = text.replace(",", "."), ","
            try:
                value = float(text)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                shown = row[i].strip()
                hint = (" (decimal comma: a number like 1.234,5 with a thousands separator is not "
                        "read; write 1234.5)" if "," in shown and separator != "," else "")
                raise TableError(f"{shown!r} is not a finite number{hint}", path, line, name)
            data[name].append(value)
        lines.append(line)
    if not lines:
        raise TableError("no data rows after the header", path)
    table = pd.DataFrame(data, index=pd.Index(lines, name="line"))
    table.attrs["format"] = TableFormat(separator, decimal)
    return table


def sniff_separator(text: str) -> str:
    """',', ';' or tab: the separator that splits the first non-blank line into the most
    fields (more than one) with the most data lines of that many fields; ',' when none
    splits it."""
    lines = [line for line in text.splitlines() if line.strip()][:200]
    best, best_score = ",", None
    for sep in SEPARATORS:
        try:
            records = list(csv.reader(lines, delimiter=sep))
        except csv.Error:
            continue
        if not records or len(records[0]) < 2:
            continue
        width = len(records[0])
        same = sum(len(r) == width for r in records[1:])
        score = (same, width)
        if best_score is None or score > best_score:
            best, best_score = sep, score
    return best


def _records(text: str, path, separator: str = ",") -> list[tuple[int, list[str]]]:
    """(line number where the record starts, fields) of every non-blank CSV record."""
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=separator)
    out, start = [], 1
    try:
        for row in reader:
            if any(cell.strip() for cell in row):
                out.append((start, row))
            start = reader.line_num + 1
    except csv.Error as exc:
        raise TableError(f"malformed CSV: {exc}", path, reader.line_num) from None
    return out


def fit_table(path: str | Path, factors: list[Factor], response: str, model: str = "auto",
              reduce_terms: bool = False, target: float | None = None,
              alpha: float = 0.05) -> TableFit:
    """Read the table, code the factors, fit ``model`` ('auto' = Design-Expert's fit
    summary), optionally reduce it (backward elimination, hierarchical, p > 0.1) and solve
    ``target`` on it inside the coded box."""
    factors = tuple(factors)
    names = [f.name for f in factors]
    if not factors:
        raise TableError("give at least one --factor NAME:LOW:HIGH")
    if len(set(names)) != len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        raise TableError(f"--factor names {', '.join(map(repr, twice))} more than once")
    if response in names:
        raise TableError(f"--response {response!r} is also given as a --factor")
    if len(factors) > len(LETTERS):
        raise TableError(f"at most {len(LETTERS)} factors can be labelled A..Z, got {len(factors)}")
    if model not in MODEL_CHOICES:
        raise TableError(f"--model must be one of {', '.join(MODEL_CHOICES)}, not {model!r}")
    if target is not None and not math.isfinite(target):
        raise TableError(f"--target must be a finite number, not {target!r}")
    table = read_table(path, [*names, response])
    for f in factors:
        column = table[f.name]
        if column.nunique() < 2:
            raise TableError(f"the factor does not vary (every row holds {column.iloc[0]:g}); "
                             "drop it from --factor", path, None, f.name)
    if table[response].nunique() < 2:
        raise TableError(f"the response does not vary (every row holds "
                         f"{table[response].iloc[0]:g}); there is nothing to fit",
                         path, None, response)
    needed = 1 + len(model_terms(len(factors), "linear" if model == "auto" else model))
    if len(table) < needed:
        which = "even the linear model" if model == "auto" else f"the {model} model"
        raise TableError(f"{len(table)} data rows, but {which} in {len(factors)} factors has "
                         f"{needed} coefficients: at least {needed} rows are needed"
                         + ("" if model in ("auto", "linear") else " (or use a lower --model)"),
                         path)
    actual = table[names]
    coded = pd.DataFrame(to_coded(actual.to_numpy(), [f.low for f in factors],
                                  [f.high for f in factors]), columns=names).round(CODED_DECIMALS)
    try:
        surface = fit_response_surface(coded, table[response].to_numpy(), model=model, alpha=alpha)
        if reduce_terms:  # keep auto's fit summary: it explains the order that was reduced
            surface = dataclasses.replace(reduce(surface), fit_summary=surface.fit_summary)
    except ValueError as exc:
        raise TableError(f"cannot fit {response!r}: {exc}", path) from None
    if not surface.terms:
        surface.warnings.append("Reduction removed every term: no factor acts on the response "
                                "at p <= 0.1, so the model is the mean of the runs.")
    solution = solve_target(surface, target, alpha=alpha) if target is not None else None
    return TableFit(path=str(path), response=response, factors=factors, actual=actual,
                    surface=surface, solution=solution, format=table.attrs.get("format"),
                    data_warnings=tuple(range_warnings(path, factors, actual)))


def range_warnings(path, factors, actual: pd.DataFrame) -> list[str]:
    """Warnings (not errors) for factors whose data do not fit their --factor range: runs
    outside it (coded beyond +-1, the line numbers named), or data covering less than half
    of it (a range typed for other data, or in other units: the coded effects shrink)."""
    out = []
    for f in factors:
        column = actual[f.name]
        lo, hi = float(column.min()), float(column.max())
        tol = 1e-9 * (f.high - f.low)
        where = f"{path}, column {f.name!r}"
        spec = f"--factor {f.name}:{f.low:g}:{f.high:g}"
        beyond = column[(column < f.low - tol) | (column > f.high + tol)]
        if len(beyond):
            lines = ", ".join(map(str, list(beyond.index[:8]))) + (", ..." if len(beyond) > 8 else "")
            out.append(f"{where}: {len(beyond)} of {len(column)} runs lie outside {spec} (data "
                       f"{lo:g}..{hi:g}; line{'s' if len(beyond) > 1 else ''} {lines}); coded values "
                       "beyond +-1 are fitted, but a target is solved only inside the range")
        cover = (hi - lo) / (f.high - f.low)
        if cover < 0.5:
            out.append(f"{where}: the data ({lo:g}..{hi:g}) cover {100 * cover:.0f}% of {spec}; "
                       "is the range right? The coded coefficients describe the whole range, "
                       f"far beyond the data (--factor {f.name}:{lo:g}:{hi:g} codes the data's own range)")
    return out


def _actual_point(fit: TableFit, coded) -> dict[str, float]:
    values = to_actual(np.asarray(coded, dtype=float)[None, :], fit.lows, fit.highs)[0]
    return {f.name: float(v) for f, v in zip(fit.factors, values)}


def target_document(fit: TableFit) -> dict | None:
    """The ``target`` section of fit.json (None without a target)."""
    sol = fit.solution
    if sol is None:
        return None
    extent = {}
    for f in fit.factors:
        if f.name in sol.extent:
            lo, hi = sol.extent[f.name]
            extent[f.name] = [float(v) for v in to_actual([lo, hi], f.low, f.high)]
    return plain({
        "value": sol.target, "reachable": sol.reachable, "rule": sol.rule,
        "rule_description": sol.rule_description,
        "point_coded": dict(zip(sol.names, map(float, sol.point))),
        "point_actual": _actual_point(fit, sol.point),
        "predicted": sol.predicted, "interval": list(sol.interval),
        "interval_level": 1.0 - sol.alpha, "box_range": list(sol.box_range),
        "extent": extent, "extent_coded": {k: list(v) for k, v in sol.extent.items()},
        "unidentified": sol.unidentified, "direction": sol.direction,
        "solution_samples": len(sol.samples),
    })


def fit_document(fit: TableFit) -> dict:
    """Contents of fit.json (plain JSON; undefined statistics are null)."""
    s = fit.surface
    doc = {
        "table": fit.path, "response": fit.response, "runs": len(s.y),
        "factors": s.factors,
        "ranges": {f.name: {"low": f.low, "high": f.high} for f in fit.factors},
        "model": s.model, "coefficients": s.coefficients,
        "r2": s.r2, "adj_r2": s.adj_r2, "pred_r2": s.pred_r2,
        "adeq_precision": s.adeq_precision, "std_dev": s.std_dev, "mean": s.mean,
        "cv_percent": s.cv_percent, "press": s.press, "alpha": s.alpha,
        "equation_coded": dict(coded_equation(fit)),
        "equation_actual": dict(actual_equation(fit)),
        "warnings": list(fit.data_warnings) + list(s.warnings),
    }
    if fit.format is not None:
        doc["table_format"] = fit.format.as_dict()
    if s.fit_summary is not None:
        doc["fit_summary"] = s.fit_summary
    if fit.solution is not None:
        doc["target"] = target_document(fit)
    return plain(doc)


def coded_equation(fit: TableFit) -> list[tuple[str, float]]:
    """The fitted equation in coded factors, Design-Expert's labels: [('Intercept', b0),
    ('A', b_A), ('AB', b_AB), ('A^2', b_AA), ...]."""
    return [(k, float(v)) for k, v in fit.surface.coefficients.items()]


def _monomial(exponents: tuple[int, ...], names: list[str]) -> str:
    """'Intercept', 'x', 'x * y', 'x^2' (factor names, actual units)."""
    parts = [name if e == 1 else f"{name}^{e}" for name, e in zip(names, exponents) if e]
    return " * ".join(parts) if parts else "Intercept"


def actual_polynomial(fit: TableFit) -> dict[tuple[int, ...], float]:
    """The coded polynomial expanded exactly in actual units: exponents per factor ->
    coefficient, with coded x_i = (X_i - centre_i) / half_i."""
    s = fit.surface
    k = len(fit.factors)
    centre = (fit.highs + fit.lows) / 2.0
    half = (fit.highs - fit.lows) / 2.0
    poly: dict[tuple[int, ...], float] = {(0,) * k: float(s.params[0])}
    for b, term in zip(s.params[1:], s.terms):
        product = {(0,) * k: float(b)}          # multiply out prod_i (X_i / h_i - c_i / h_i)
        for i in term:
            step = {}
            for exps, c in product.items():
                up = tuple(e + (j == i) for j, e in enumerate(exps))
                step[up] = step.get(up, 0.0) + c / half[i]
                step[exps] = step.get(exps, 0.0) - c * centre[i] / half[i]
            product = step
        for exps, c in product.items():
            poly[exps] = poly.get(exps, 0.0) + c
    return poly


def actual_equation(fit: TableFit) -> list[tuple[str, float]]:
    """The fitted equation in actual factors (Design-Expert's 'Final Equation in Terms of
    Actual Factors'), terms in the coded equation's order: [('Intercept', b0),
    ('restitution', b), ('restitution * static_friction', b), ('restitution^2', b), ...]."""
    names = [f.name for f in fit.factors]
    k = len(names)
    poly = actual_polynomial(fit)

    def exps_of(term) -> tuple[int, ...]:
        return tuple(term.count(i) for i in range(k))

    order = [(0,) * k] + [exps_of(t) for t in fit.surface.terms]
    order += sorted((e for e in poly if e not in order), key=lambda e: (sum(e), [-x for x in e]))
    return [(_monomial(e, names), poly[e]) for e in order if e in poly]


def predict_actual(fit: TableFit, point: dict[str, float]) -> float:
    """The actual-units equation evaluated at a point in actual units."""
    x = [point[f.name] for f in fit.factors]
    return float(sum(c * np.prod([xi ** e for xi, e in zip(x, exps)])
                     for exps, c in actual_polynomial(fit).items()))


def _equation_lines(response: str, terms: list[tuple[str, float]], digits: int) -> list[str]:
    lines = [f"  {response} ="]
    for label, c in terms:
        lines.append(f"    {c:+.{digits}g}" + ("" if label == "Intercept" else f" * {label}"))
    return lines


def anova_output(fit: TableFit) -> pd.DataFrame:
    """The ANOVA as written and printed: the Cor total row's mean square (and F, p) blank,
    as Design-Expert leaves it."""
    table = fit.surface.anova.copy()
    total = table["term"] == "Cor total"
    table.loc[total, ["mean_sq", "F", "p"]] = np.nan
    return table


def write_fit(fit: TableFit, out: str | Path) -> list[Path]:
    """Write ``out/anova.csv`` (term,sum_sq,df,mean_sq,F,p) and ``out/fit.json``."""
    out = Path(out)
    paths = [out / "anova.csv", out / "fit.json"]
    try:
        out.mkdir(parents=True, exist_ok=True)
        anova_output(fit).to_csv(paths[0], index=False)
        paths[1].write_text(json.dumps(fit_document(fit), indent=2) + "\n")
    except OSError as exc:
        raise TableError(f"cannot write the results: {exc.strerror}", exc.filename or out) from None
    return paths


def _num(value, digits: int = 4) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{value:.{digits}g}"


def summary_text(fit: TableFit) -> str:
    """A readable summary: factors, ANOVA, fit statistics, warnings and the chosen point."""
    s = fit.surface
    lines = [f"{fit.response} from {fit.path}: {s.model} model, {len(s.y)} runs"]
    for (letter, name), f in zip(s.factors.items(), fit.factors):
        lines.append(f"  {letter} = {name} ({f.low:g} .. {f.high:g})")
    lines.append("")
    header = ("term", "sum_sq", "df", "mean_sq", "F", "p")
    rows = [header] + [(r.term, _num(r.sum_sq), str(r.df), *(("", "", "") if r.term == "Cor total" else
                        (_num(r.mean_sq), _num(r.F), _num(r.p, 3)))) for r in s.anova.itertuples()]
    widths = [max(len(row[i]) for row in rows) for i in range(len(header))]
    for row in rows:
        lines.append(("  " + "  ".join(cell.ljust(w) if i == 0 else cell.rjust(w)
                                       for i, (cell, w) in enumerate(zip(row, widths)))).rstrip())
    lines.append("")
    lines.append(f"R2 {_num(s.r2)}   adjusted R2 {_num(s.adj_r2)}   predicted R2 "
                 f"{_num(s.pred_r2)}   adequate precision {_num(s.adeq_precision)}")
    lines.append("")
    lines.append("Final Equation in Terms of Coded Factors:")
    lines += _equation_lines(fit.response, coded_equation(fit), 6)
    lines.append("Final Equation in Terms of Actual Factors:")
    lines += _equation_lines(fit.response, actual_equation(fit), 8)
    if s.warnings:
        lines.append("warnings:")
        lines += [f"  - {w}" for w in s.warnings]
    sol = fit.solution
    if sol is not None:
        lines.append("")
        point = _actual_point(fit, sol.point)
        lo, hi = sol.box_range
        if sol.reachable:
            lines.append(f"target {fit.response} = {sol.target:g}: reachable (surface spans "
                         f"{lo:.4g} .. {hi:.4g} in the box); chosen point: {sol.rule_description}")
        else:
            lines.append(f"target {fit.response} = {sol.target:g}: NOT reachable (surface spans "
                         f"{lo:.4g} .. {hi:.4g} in the box); best reachable point:")
        for (name, value), c in zip(point.items(), sol.point):
            lines.append(f"  {name} = {value:.6g} (coded {c:+.4f})")
        level = round(100 * (1 - sol.alpha))
        lines.append(f"  predicted {sol.predicted:.6g}, {level}% prediction interval "
                     f"{_num(sol.interval[0], 6)} .. {_num(sol.interval[1], 6)}")
        if sol.unidentified:
            lines.append(f"  not identified by this target (the solution set spans more than "
                         f"half their range): {', '.join(sol.unidentified)}")
        if sol.direction:
            moves = [f"{n} {'up' if d > 0 else 'down'}" for n, d in sol.direction.items() if d]
            lines.append("  move the ranges: " + (", ".join(moves) if moves else "no single "
                                                  "range shift helps"))
    return "\n".join(lines)
