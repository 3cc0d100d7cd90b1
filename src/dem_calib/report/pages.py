"""Pieces of report pages that page 1 and the stages' own pages share (each result draws
its pages: `StageResult.pages`): table headers, a frame or lines as pages, a parameter's
standing, the ANOVA as Design-Expert prints it and a design stage's surface pages."""

from __future__ import annotations

import itertools

import numpy as np

from ..benchtests import response_unit
from ..measurements import case_label, case_of
from ..numbers import PROPERTY_SYMBOLS, fmt, fmt_p, fmt_stat, missing
from .layout import Book, Sheet
from .surface_plots import (contour_plot, normal_probability_plot, predicted_vs_actual, residuals_vs_run_order,
                            surface_3d_plot)


def short(column: str) -> str:
    """'soil-soil.static_friction_coded' -> 'soil-soil mu_s coded' (table headers)."""
    pair, dot, rest = column.partition(".")
    for prop, short in PROPERTY_SYMBOLS.items():
        if dot and rest.startswith(prop):
            return f"{pair} {short}{rest[len(prop):].replace('_', ' ')}"
    return column


def conditions_text(cond: dict) -> str:
    """'plate_radius 0.045, n_particles 1500': a case's conditions in a table cell."""
    return ", ".join(f"{k} {v:g}" if isinstance(v, (int, float)) else f"{k} {v}" for k, v in (cond or {}).items())


def settings_text(cond: dict) -> str:
    """'plate_radius=0.045, n_particles=500': conditions as the settings a user would write."""
    return ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in (cond or {}).items())


def frame_page(book: Book, title: str, frame) -> None:
    """A data frame as a table, numbers to 4 significant digits, blank for missing."""
    sheet = Sheet(book, title, title)
    rows = [[fmt_stat(v) if isinstance(v, float) else ("" if v is None else str(v)) for v in row]
            for row in frame.to_numpy()]
    cols = [str(k).replace("_", " ") for k in frame.columns]
    sheet.table(cols, rows, [min(0.15, 0.88 / max(1, len(cols)))] * len(cols), size=7)
    sheet.close()


def lines_page(book: Book, title: str, lines: list[str]) -> None:
    """`lines` wrapped to the page (leading spaces indent), over as many pages as needed."""
    sheet = Sheet(book, title, title)
    for line in lines:
        sheet.para(line, size=8, indent=0.02 * ((len(line) - len(line.lstrip())) // 2))
    sheet.close()


def _cut(p: dict) -> str:
    """', cut by the upper bound: widen the range' for an interval its range ends."""
    bound = {"high": "upper", "low": "lower"}.get(p.get("cut_by_bound"))
    return f", cut by the {bound} bound: widen the range" if bound else ""


#: how page 1 words a parameter the measurements do not inform (calibration.json "informed": false)
DECLARED = "declared value, not informed by the measurements"


def status(p: dict) -> str:
    """A parameter entry's standing: held, declared (not informed), identified or not."""
    if p.get("informed") is False:
        return DECLARED
    if p.get("screened_out") or p.get("held"):
        return "held (screened out)" if p.get("screened_out") else "held: no interval"
    return ("identified" if p.get("identified", True) else "NOT identified") + _cut(p)


#: the ANOVA rows that are not terms of the model
NOT_TERMS = ("Model", "Residual", "Lack of fit", "Pure error", "Cor total")


def anova_page(book: Book, title: str, surface, unit: str) -> None:
    """ANOVA as Design-Expert prints it: Model first, the terms, Residual, Lack of Fit,
    Pure Error and Cor Total; p '< 0.0001'; the model's and lack of fit's significance;
    the fit statistics beneath."""
    a = surface.anova.set_index("term")
    model_label = {"linear": "Linear", "2fi": "2FI", "quadratic": "Quadratic"}.get(surface.model, surface.model)
    sheet = Sheet(book, title, title)
    sheet.para(f"ANOVA for the {model_label} model (coded factors: "
               + ", ".join(f"{k} = {v}" for k, v in surface.factors.items()) + ").", size=8)
    order = ["Model"] + [t for t in a.index if t not in NOT_TERMS] + list(NOT_TERMS[1:])
    rows, bold = [], set()
    alpha = getattr(surface, "alpha", 0.05)
    for t in order:
        if t not in a.index:
            continue
        r = a.loc[t]
        p = r.get("p")
        note = ""
        if not missing(p):
            if t == "Model":
                note = "significant" if p < alpha else "not significant"
            elif t == "Lack of fit":
                note = "significant (the model misses)" if p < alpha else "not significant"
            elif p < alpha:
                note = "*"
        label = {"Lack of fit": "Lack of Fit", "Pure error": "Pure Error", "Cor total": "Cor Total"}.get(t, t)
        if t in surface.factors:                         # Design-Expert's 'A-restitution'
            label = f"  {t}-{short(surface.factors[t])}"
        elif t not in NOT_TERMS:
            label = f"  {label}"
        if t in ("Model", "Residual", "Cor total"):
            bold.add(len(rows))
        rows.append([label, fmt_stat(r.get("sum_sq")), fmt(r.get("df"), "count"), fmt_stat(r.get("mean_sq")),
                     "" if missing(r.get("F")) else _two_decimals(float(r["F"])), fmt_p(p), note])
    sheet.table(["Source", "Sum of Squares", "df", "Mean Square", "F-value", "p-value", ""], rows,
                [0.24, 0.13, 0.04, 0.13, 0.09, 0.09, 0.17],
                align=["left", "right", "right", "right", "right", "right", "left"], bold_rows=bold)
    sheet.para(f"* significant at alpha {alpha:g}. Response unit: {unit}.", size=7)
    stats = [("Std. Dev.", fmt_stat(surface.std_dev)), ("Mean", fmt_stat(surface.mean)),
             ("C.V. %", "" if missing(surface.cv_percent) else f"{surface.cv_percent:.2f}"),
             ("R2", f"{surface.r2:.4f}"), ("Adjusted R2", "" if missing(surface.adj_r2) else f"{surface.adj_r2:.4f}"),
             ("Predicted R2", "undefined" if surface.pred_r2 is None else f"{surface.pred_r2:.4f}"),
             ("Adeq Precision", "undefined" if surface.adeq_precision is None else _two_decimals(surface.adeq_precision))]
    sheet.space()
    sheet.table(["Fit statistic", "value"], [list(s) for s in stats], [0.2, 0.12])
    for w in surface.warnings:
        sheet.para(w, size=7.5, bullet="-")
    sheet.close()


def _two_decimals(v: float) -> str:
    """An F value or adequate precision as Design-Expert prints it (two decimals), in four
    significant digits once that would be wider than its column (a deterministic test's
    near-exact fit makes F values of 1e10)."""
    return f"{v:.2f}" if abs(v) < 1e4 else fmt_stat(v)


def chosen_point(result):
    """(the design's factor space, the calibrated point in it, coded), or (None, None)."""
    space, cal = result.space, result.calibration or {}
    if space is None:
        return None, None
    params = cal.get("parameters", {})
    coded = [params.get(n, {}).get("coded") for n in space.names]
    if all(c is not None for c in coded):
        return space, np.array(coded, dtype=float)
    point = getattr(result.solution, "point", None)
    return space, None if point is None else np.asarray(point, dtype=float)


def measured_value(c, case: str, response: str) -> float | None:
    """The measured value of a surface's case and response, if measured."""
    return next((m.value for m in c.measurements if case_label(case_of(m)) == case and m.response == response),
                None)


def surface_pages(book: Book, result, design) -> None:
    """A design stage's pages: the ANOVA of each polynomial fitted beside its Gaussian
    processes, then per surface its ANOVA (a polynomial), contour and 3D plots of each factor
    pair and, for a polynomial, its residual checks."""
    space, chosen = chosen_point(result)
    for (stage, case, response), surface in design.polynomials.items():   # beside Gaussian processes
        unit = response_unit(result.campaign, case.partition("[")[0], response)
        anova_page(book, f"ANOVA {stage} {case}: {response} (a polynomial on the stage's runs)", surface, unit)
    for (stage, case, response), surface in design.surfaces.items():
        unit = response_unit(result.campaign, case.partition("[")[0], response)
        polynomial = hasattr(surface, "anova")        # else a Gaussian process: no ANOVA, no residual plots
        if polynomial:
            anova_page(book, f"ANOVA {stage} {case}: {response}", surface, unit)
        pairs = list(itertools.combinations(surface.names, 2))
        tag = f"{stage}_{case}_{response}"
        ours = space is not None and tuple(space.names) == tuple(surface.names)
        label = f"{response} ({unit})" if unit not in ("1", "") else response
        contours = ((f"contour_plot_{x}_{y}", contour_plot(
            surface, x, y, response=label, space=space if ours else None,
            target=measured_value(result.campaign, case, response), chosen=chosen if ours else None))
            for x, y in pairs)
        checks = (("predicted_vs_actual", lambda: predicted_vs_actual(surface, response)),
                  ("normal_probability", lambda: normal_probability_plot(surface)),
                  ("residuals_vs_run_order", lambda: residuals_vs_run_order(surface))) if polynomial else ()
        for kind, fig in (*contours, *((f"surface_3d_plot_{x}_{y}", surface_3d_plot(surface, x, y, response=label))
                                       for x, y in pairs), *((k, f()) for k, f in checks)):
            book.save(fig, f"{tag}_{kind}")
