"""`dem-calib replicate`: a study's published values beside dem-calib's (replication.csv)
and the report's replication and validation pages (replication.pdf).

`load_outputs` and `fit_tables` read; `replication_table` and `anova_sheet` are pure (the
study, the loaded outputs and the fits in, a pandas table out); `write_replication`
writes. A value whose output is missing (its campaign not run yet) is left empty and its
source named.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats
from matplotlib.backends.backend_pdf import PdfPages

from ..analysis.table_fit import Factor, TableError, TableFit, fit_table
from ..benchtests import film_picking
from ..source import CampaignError
from ..doe.coding import to_coded
from ..execution.store import read_json
from ..manifest import problems
from ..materials import rolling_in
from ..study import (ANOVA_COLUMNS, FitSource, NoSource, ParameterSource, PublishedAnova, Row, SimulatedSource, Study,
                     VerificationSource, load_study, printed_number, table_path)
from ..numbers import fmt, missing
from .pdf import _table_page, _text_page
from .tooth_torque_plot import tooth_torque_plot

COLUMNS = ["group", "quantity", "section", "unit", "study", "printed", "dem_calib", "dem_calib_liggghts",
           "difference", "difference_percent", "source", "note"]


@dataclass(frozen=True)
class Output:
    """One named dem-calib output: a campaign's calibration.json, or the result.json of
    one or more `dem-calib simulate` folders (seeds of one test)."""
    name: str
    folders: tuple[Path, ...]
    calibration: dict | None = None
    results: tuple[dict, ...] = ()


def _name_of(folder: Path) -> str | None:
    """A folder's output name: its campaign (campaign.json, calibration.json) or, for a
    `simulate` folder, its test (result.json)."""
    for file, key in (("campaign.json", "name"), ("calibration.json", "campaign"), ("result.json", "test")):
        name = (read_json(folder / file) or {}).get(key)
        if name:
            return str(name)
    return None


def load_outputs(folders: list[str | Path], names: list[str | None] | None = None) -> dict[str, Output]:
    """The outputs in `folders`, by name (`names[i]`, else the folder's campaign or test).
    Simulate folders of one name are pooled; two campaign folders of one name are an error."""
    found: dict[str, Output] = {}
    for folder, name in zip(map(Path, folders), names or [None] * len(folders)):
        if not folder.is_dir():
            raise CampaignError(folder, None, "OUT_DIR", "no such folder")
        name = name or _name_of(folder)
        if name is None:
            raise CampaignError(folder, None, "OUT_DIR", "not a dem-calib output folder (no campaign.json, "
                                "calibration.json or result.json); name it NAME=DIR")
        incomplete = problems(folder)
        if incomplete:
            raise CampaignError(folder, None, "OUT_DIR", "its outputs are incomplete (" + "; ".join(incomplete)
                                + "); run the command that wrote it again (finished runs are reused)")
        calibration, result = read_json(folder / "calibration.json"), read_json(folder / "result.json")
        old = found.get(name, Output(name, ()))
        if calibration and old.calibration:
            raise CampaignError(folder, None, "OUT_DIR", f"a second output of campaign {name!r} "
                                f"(the first: {old.folders[0]}); give one, or name them NAME=DIR")
        found[name] = Output(name, (*old.folders, folder), calibration or old.calibration,
                             old.results + ((result,) if result else ()))
    return found


def fit_tables(study: Study, study_file: str | Path) -> dict[str, TableFit]:
    """dem-calib's fit of every run table of the study, as `dem-calib fit` makes it."""
    fits = {}
    for name, t in study.tables.items():
        try:
            fits[name] = fit_table(table_path(study_file, t), [Factor(n, lo, hi) for n, (lo, hi) in t.factors.items()],
                                   t.response, model=t.model)
        except TableError as exc:
            raise CampaignError(exc.file or study_file, exc.line, exc.column or f"tables.{name}", exc.message) from None
    return fits


# ---------------------------------------------------------------- the values (pure)

@dataclass(frozen=True)
class Value:
    value: float = math.nan
    liggghts: float = math.nan      # rolling friction in LIGGGHTS' convention
    source: str = ""


def _to_convention(pair: str, value_liggghts: float, convention: str) -> float:
    """A LIGGGHTS-convention rolling friction in `convention` (EDEM halves particle-particle)."""
    return rolling_in(pair, value_liggghts, "liggghts", convention)


def _first(outputs: dict[str, Output], names: list[str], has) -> Output | None:
    return next((outputs[n] for n in names if n in outputs and has(outputs[n])), None)


def _missing(names: list[str], what: str, outputs: dict[str, Output]) -> Value:
    """No value: its outputs were not given (their campaigns not run yet), or lack it."""
    given = [n for n in names if n in outputs]
    absent = [n for n in names if n not in outputs]
    why = [f"not in {', '.join(given)}"] if given else []
    why += [f"{', '.join(absent)} not run yet"] if absent else []
    return Value(source=f"{' or '.join(names)}: {what} ({'; '.join(why)})")


def outputs_not_given(study: Study, outputs: dict[str, Output]) -> list[str]:
    """Names of the outputs the study's rows read that were not given."""
    named = {n for row in [*study.replication, *study.validation] for n in getattr(row.source, "output", [])}
    return sorted(named - set(outputs))


def parameter_value(s: ParameterSource, outputs: dict[str, Output], convention: str) -> Value:
    """A calibrated (or held) contact value, rolling friction in the study's convention."""
    pair, _, prop = s.name.rpartition(".")
    def has(o):
        cal = o.calibration or {}
        fixed = cal.get("fixed", {}).get(pair, {})
        return s.name in cal.get("parameters", {}) or prop in fixed or f"{prop}_liggghts" in fixed
    out = _first(outputs, s.output, has)
    if out is None:
        return _missing(s.output, f"calibration.json {s.name}", outputs)
    entry = out.calibration.get("parameters", {}).get(s.name)
    how = "calibrated" if entry else "held fixed"
    if prop != "rolling_friction":
        value = entry["value"] if entry else out.calibration["fixed"][pair][prop]
        return Value(float(value), source=f"{out.name}: calibration.json {s.name} ({how})")
    fixed = out.calibration.get("fixed", {}).get(pair, {})
    liggghts = float(entry["value_liggghts"] if entry else fixed.get("rolling_friction_liggghts",
                                                                     fixed.get("rolling_friction")))
    return Value(_to_convention(pair, liggghts, convention), liggghts,
                 f"{out.name}: calibration.json {s.name} ({how}; LIGGGHTS {liggghts:.4g})")


def verification_value(s: VerificationSource, outputs: dict[str, Output]) -> Value:
    """A verified measurement: the measured value, the simulated mean, or |error| in %."""
    def check(o):
        return next((c for c in (o.calibration or {}).get("verification", [])
                     if c["test"] == s.test and c["response"] == s.response and not c.get("conditions")), None)
    out = _first(outputs, s.output, check)
    label = f"verification {s.test}.{s.response}"
    if out is None:
        return _missing(s.output, f"calibration.json {label}", outputs)
    c = check(out)
    value = {"measured": c["measured"], "simulated_mean": c["simulated_mean"],
             "abs_error_percent": None if c["error_percent"] is None else abs(c["error_percent"])}[s.value]
    spread = f", sd {c['simulated_std']:.3g}" if c.get("simulated_std") is not None else ""
    return Value(math.nan if value is None else float(value),
                 source=f"{out.name}: calibration.json {label} {s.value} (n={c['n']}{spread})")


def simulated_value(s: SimulatedSource, outputs: dict[str, Output]) -> Value:
    """The mean of a response over an output's finished `simulate` runs."""
    def values(o):
        return [r["responses"][s.response] for r in o.results
                if r.get("status") == "done" and (r.get("responses") or {}).get(s.response) is not None]
    out = _first(outputs, s.output, values)
    if out is None:
        return _missing(s.output, f"result.json {s.response}", outputs)
    v = np.asarray(values(out), dtype=float)
    spread = ""
    if len(v) > 1:
        half = stats.t.ppf(0.975, len(v) - 1) * v.std(ddof=1) / math.sqrt(len(v))
        spread = f", sd {v.std(ddof=1):.3g}, mean's 95 % interval {v.mean() - half:.3g} to {v.mean() + half:.3g}"
    return Value(float(v.mean()), source=f"{out.name}: result.json {s.response}, mean of {len(v)} run(s){spread}")


def fit_value(s: FitSource, fits: dict[str, TableFit]) -> Value:
    """An ANOVA cell, a fit statistic or a prediction of dem-calib's fit of a run table."""
    fit = fits[s.table]
    where = f"dem-calib fit of {Path(fit.path).name}"
    if s.term is not None:
        value = fit.surface.anova.set_index("term").loc[s.term, s.column]
        return Value(float(value), source=f"{where}: ANOVA {s.term} {s.column}")
    if s.statistic is not None:
        value = getattr(fit.surface, s.statistic)
        return Value(math.nan if value is None else float(value), source=f"{where}: {s.statistic}")
    point = [s.predict[f.name] for f in fit.factors]
    coded = to_coded(point, fit.lows, fit.highs)
    return Value(float(fit.surface.predict(coded)[0]),
                 source=f"{where}: predicted at " + ", ".join(f"{f.name} {v:g}" for f, v in zip(fit.factors, point)))


def source_value(row: Row, outputs: dict[str, Output], fits: dict[str, TableFit], convention: str) -> Value:
    s = row.source
    if isinstance(s, ParameterSource):
        return parameter_value(s, outputs, convention)
    if isinstance(s, VerificationSource):
        return verification_value(s, outputs)
    if isinstance(s, SimulatedSource):
        return simulated_value(s, outputs)
    if isinstance(s, FitSource):
        return fit_value(s, fits)
    assert isinstance(s, NoSource)
    return Value(source=f"none: {s.reason}")


def anova_rows(a: PublishedAnova) -> list[Row]:
    """One row per printed cell of a published ANOVA table."""
    rows = []
    for term, cells in a.terms.items():
        for column, cell in cells.items():
            study, printed = printed_number(cell)
            note = a.term_notes.get(f"{term} {column}", a.term_notes.get(term, a.notes.get(column, "")))
            rows.append(Row(quantity=f"{a.name} {term} {column}", section=a.section, study=study,
                            printed=printed, note=note,
                            source=FitSource(kind="fit", table=a.table, term=term, column=column)))
    return rows


def replication_table(study: Study, outputs: dict[str, Output], fits: dict[str, TableFit]) -> pd.DataFrame:
    """Every published value beside dem-calib's: quantity, section, study, dem_calib,
    difference (dem-calib - study), difference_percent (of the study's), source, note."""
    groups = [("replication", study.replication), ("validation", study.validation)]
    groups += [(anova_group(a), anova_rows(a)) for a in study.anova]
    records = []
    for group, rows in groups:
        for row in rows:
            v = source_value(row, outputs, fits, study.rolling_friction_convention)
            study_value = math.nan if row.study is None else row.study
            difference = v.value - study_value
            records.append({"group": group, "quantity": row.quantity, "section": row.section, "unit": row.unit,
                            "study": study_value, "printed": row.printed or "", "dem_calib": v.value,
                            "dem_calib_liggghts": v.liggghts, "difference": difference,
                            "difference_percent": 100 * difference / study_value if study_value else math.nan,
                            "source": v.source, "note": row.note})
    return pd.DataFrame.from_records(records, columns=COLUMNS)


def anova_group(a: PublishedAnova) -> str:
    return f"{a.name} (from {a.table})"


def anova_sheet(table: pd.DataFrame, a: PublishedAnova) -> pd.DataFrame:
    """A published ANOVA table's rows side by side: term, then for each printed column the
    study's value (as printed) and dem-calib's."""
    rows = table[table.group == anova_group(a)].set_index("quantity")
    columns = [c for c in ANOVA_COLUMNS if any(c in cells for cells in a.terms.values())]
    records = []
    for term, cells in a.terms.items():
        record = {"term": term}
        for c in columns:
            r = rows.loc[f"{a.name} {term} {c}"] if c in cells else None
            label = "SS" if c == "sum_sq" else c
            record[f"{label} study"] = "" if r is None else r.printed or _cell(r.study)
            record[f"{label} dem-calib"] = "" if r is None else _cell(r.dem_calib)
        records.append(record)
    return pd.DataFrame.from_records(records)


# ---------------------------------------------------------------- writing

def _cell(v) -> str:
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.4g}"


def _percent(v) -> str:
    """A difference in percent to 0.1 (what two runs of a heap can tell apart)."""
    if missing(v):
        return ""
    text = f"{float(v):+.1f}"
    return "0.0" if text in ("+0.0", "-0.0") else text


def _rows_page(pdf: PdfPages, title: str, rows: pd.DataFrame, first_note: int) -> list[str]:
    """A table of rows (numbered notes) and the notes' lines."""
    shown = pd.DataFrame({
        "#": range(first_note, first_note + len(rows)), "quantity": rows.quantity, "section": rows.section,
        "study": [p or _cell(s) for p, s in zip(rows.printed, rows.study)],
        "dem-calib": [fmt(v, u if isinstance(u, str) and u else "1") for v, u in zip(rows.dem_calib, rows.unit)],
        "diff %": rows.difference_percent.map(_percent), "unit": rows.unit})
    _table_page(pdf, title, shown, max_rows=len(shown), col_widths=[0.04, 0.5, 0.06, 0.12, 0.09, 0.08, 0.05])
    lines = []
    for i, r in enumerate(rows.itertuples(), start=first_note):
        text = f"[{i}] {r.quantity}: {r.note or '-'} Source: {r.source}."
        lines += textwrap.wrap(text, 100, subsequent_indent="     ") + [""]
    return lines


def _notes_pages(pdf: PdfPages, title: str, lines: list[str], per_page: int = 72) -> None:
    for start in range(0, max(len(lines), 1), per_page):
        _text_page(pdf, title if not start else f"{title} (continued)", lines[start:start + per_page])


def torque_figures(outputs: dict[str, Output]) -> list:
    """The torque on the teeth through the first finished film-picking pass of each output
    (`tooth_torque_plot`), the study's Figure 11 beside it."""
    figures = []
    for out in outputs.values():
        for folder in out.folders:
            result = read_json(folder / "result.json") or {}
            run_dir = folder / "runs" / str(result.get("key"))
            spec = read_json(run_dir / "spec.json") or {}
            if result.get("status") != "done" or spec.get("template") != "film_picking":
                continue
            settings = film_picking.Settings.model_validate(spec["settings"])
            figures.append(tooth_torque_plot(run_dir, settings, f"{out.name} ({folder.name}): torque on "
                                             "the teeth, full size; shaded: full depth\n(the study's Figure 11: "
                                             "5-6 N m on an elastic tooth)"))
            break
    return figures


def write_replication(table: pd.DataFrame, study: Study, out: str | Path, figures: list = ()) -> list[Path]:
    """OUT/replication.csv (every row) and OUT/replication.pdf: the replication page, one
    page per published ANOVA table beside dem-calib's, the validation page, their notes,
    and `figures` after them."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "replication.csv", out / "replication.pdf"]
    table.to_csv(paths[0], index=False)
    with PdfPages(paths[1]) as pdf:
        for group, title in (("replication", "Replication"), ("validation", "Validation")):
            rows = table[table.group == group]
            if not len(rows):
                continue
            for start in range(0, len(rows), 40):
                lines = _rows_page(pdf, f"{title}: {study.study} beside dem-calib", rows.iloc[start:start + 40],
                                   start + 1)
                _notes_pages(pdf, f"{title}: notes", lines)
            if group == "replication":
                for a in study.anova:
                    _table_page(pdf, f"{a.name} as printed (Section {a.section}) beside dem-calib's ANOVA of "
                                f"the study's {a.table}", anova_sheet(table, a))
                    notes = [n for n in dict.fromkeys([*a.notes.values(), *a.term_notes.values()]) if n]
                    _notes_pages(pdf, f"{a.name}: what differs", [line for n in notes for line in
                                                                  textwrap.wrap(n, 100) + [""]])
        for fig in figures:
            pdf.savefig(fig)
    return paths


def replicate(study_file: str | Path, folders: list[str | Path], names: list[str | None],
              out: str | Path) -> tuple[pd.DataFrame, list[Path], list[str]]:
    """The whole command: read the study and the outputs, fit the run tables, write the
    table and the pages; also return the names of the outputs not given."""
    study = load_study(study_file)
    outputs = load_outputs(folders, names)
    table = replication_table(study, outputs, fit_tables(study, study_file))
    return table, write_replication(table, study, out, torque_figures(outputs)), outputs_not_given(study, outputs)
