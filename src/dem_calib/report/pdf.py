"""report.pdf: the human review of a campaign (design, ANOVA, surfaces, heaps, verification)."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from ..analysis.identification import pair_plot  # noqa: E402
from ..manifest import atomic  # noqa: E402
from ..benchtests import bench_test, response_unit  # noqa: E402
from ..measurements import case_label, case_of  # noqa: E402
from .heap_plot import plot_heap_profile, plot_heap_side  # noqa: E402
from ..responses.dump import read_dump  # noqa: E402
from ..stages.base import AdviceResult, AscentResult, LoopResult, ScreeningResult  # noqa: E402
from ..stages.sequential import SequentialResult  # noqa: E402
from .loop_plot import residual_plot  # noqa: E402
from .sequence_plot import sequence_plot  # noqa: E402
from .verification_plot import verification_plot  # noqa: E402
from .surface_plots import (contour_plot, normal_probability_plot, pareto_chart,  # noqa: E402
                            predicted_vs_actual, residuals_vs_run_order, surface_3d_plot)

from .closing import advice_sentences, met_findings  # noqa: E402
from .layout import A4, Book, Sheet  # noqa: E402
from ..numbers import (PROPERTY_SYMBOLS, fmt, fmt_difference, fmt_interval, fmt_p, fmt_pm, fmt_stat,  # noqa: E402
                      missing, significant, unit_of)


def _short(column: str) -> str:
    """'soil-soil.static_friction_coded' -> 'soil-soil mu_s coded' (table headers)."""
    pair, dot, rest = column.partition(".")
    for prop, short in PROPERTY_SYMBOLS.items():
        if dot and rest.startswith(prop):
            return f"{pair} {short}{rest[len(prop):].replace('_', ' ')}"
    return column


def _text_page(pdf: PdfPages, title: str, lines: list[str]) -> None:
    """A monospace page of `lines` (the replication report's pages)."""
    fig = plt.figure(figsize=A4)
    fig.text(0.06, 0.96, title, fontsize=15, weight="bold", va="top")
    fig.text(0.06, 0.92, "\n".join(lines), fontsize=8.5, va="top", family="monospace")
    pdf.savefig(fig)
    plt.close(fig)


def _table_page(pdf: PdfPages, title: str, frame, max_rows: int = 45, col_widths=None) -> None:
    """The first `max_rows` rows of `frame` as a grid table (the replication report's pages)."""
    fig, ax = plt.subplots(figsize=A4)
    ax.axis("off")
    ax.set_title(title, fontsize=12, loc="left")
    shown = frame.head(max_rows)
    cells = [[f"{v:.4g}" if isinstance(v, float) else str(v) for v in row] for row in shown.to_numpy()]
    table = ax.table(cellText=cells, colLabels=list(shown.columns), loc="upper center", cellLoc="right",
                     colWidths=col_widths)
    table.auto_set_font_size(False)
    table.set_fontsize(6.5)
    table.scale(1.0, 1.15)
    pdf.savefig(fig)
    plt.close(fig)


def _lines_page(book: Book, title: str, lines: list[str]) -> None:
    """`lines` wrapped to the page (leading spaces indent), over as many pages as needed."""
    sheet = Sheet(book, title, title)
    for line in lines:
        sheet.para(line, size=8, indent=0.02 * ((len(line) - len(line.lstrip())) // 2))
    sheet.close()




def measured_responses(campaign) -> list[str]:
    """The responses the campaign measures, in the order they first appear."""
    out = []
    for m in campaign.measurements:
        if m.response not in out:
            out.append(m.response)
    return out


def _conditions(cond: dict) -> str:
    return ", ".join(f"{k} {v:g}" if isinstance(v, (int, float)) else f"{k} {v}" for k, v in (cond or {}).items())


def write_report(result, page_size: str = "A4") -> Path:
    """Write report.pdf into the campaign's output folder (and every page and figure as
    PNG into figures/) and return its path. Every page is `page_size` ('A4' portrait or
    'Letter'), the figures scaled into it (layout.fit_to_page)."""
    out = Path(result.out)
    path = out / "report.pdf"
    runs = result.runs
    with atomic(path) as tmp, PdfPages(tmp) as pdf:
        book = Book(pdf, out / "figures", page_size)
        _answer_page(book, result)
        if result.calibration.get("verification"):
            book.save(verification_plot(result.calibration["verification"], lambda t, r: response_unit(
                result.campaign, t, r)), "verification")
        if result.family is not None:
            cal = result.calibration
            chosen = {n: cal["parameters"][n]["value"] for n in result.family.names}
            declared = {n: p["declared"] for n, p in cal["parameters"].items() if p.get("informed") is False}
            book.save(pair_plot(result.family, chosen=chosen, declared=declared), "family_pairs")
        if len(runs):
            _runs_table(book, result)
        for r in result.of(ScreeningResult):
            if r.effects is not None:
                _frame_page(book, f"Screening {r.name}: main effects on {r.effects.attrs['response']} "
                            f"(error df {r.effects.attrs['df_error']})", r.effects)
                book.save(pareto_chart(r.effects, alpha=r.effects.attrs["alpha"]), f"pareto_{r.name}")
        for r in result.of(AscentResult):
            if r.path is not None:
                _frame_page(book, f"Steepest ascent {r.name}", r.path.rename(columns=_short))
        space, chosen = _chosen(result)
        _sequence_pages(book, result)
        for (stage, case, response), surface in result.polynomials.items():   # beside Gaussian processes
            unit = response_unit(result.campaign, case.partition("[")[0], response)
            _anova_page(book, f"ANOVA {stage} {case}: {response} (a polynomial on the stage's runs)", surface, unit)
        for (stage, case, response), surface in result.surfaces.items():
            unit = response_unit(result.campaign, case.partition("[")[0], response)
            polynomial = hasattr(surface, "anova")        # else a Gaussian process: no ANOVA, no residual plots
            if polynomial:
                _anova_page(book, f"ANOVA {stage} {case}: {response}", surface, unit)
            pairs = list(itertools.combinations(surface.names, 2))
            tag = f"{stage}_{case}_{response}"
            ours = space is not None and tuple(space.names) == tuple(surface.names)
            label = f"{response} ({unit})" if unit not in ("1", "") else response
            contours = ((f"contour_plot_{x}_{y}", contour_plot(
                surface, x, y, response=label, space=space if ours else None,
                target=_measured(result.campaign, case, response), chosen=chosen if ours else None))
                for x, y in pairs)
            checks = (("predicted_vs_actual", lambda: predicted_vs_actual(surface, response)),
                      ("normal_probability", lambda: normal_probability_plot(surface)),
                      ("residuals_vs_run_order", lambda: residuals_vs_run_order(surface))) if polynomial else ()
            for kind, fig in (*contours, *((f"surface_3d_plot_{x}_{y}", surface_3d_plot(surface, x, y, response=label))
                                           for x, y in pairs), *((k, f()) for k, f in checks)):
                book.save(fig, f"{tag}_{kind}")
        if (loop := result.latest(LoopResult)) and loop.loop:
            _loop_pages(book, loop.loop)
        if (advice := result.latest(AdviceResult)) and advice.advice:
            _advice_page(book, advice.advice)
        _heap_pages(book, result)
    return path


def _chosen(result):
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


def _measured(c, case: str, response: str) -> float | None:
    """The measured value of a surface's case and response, if measured."""
    return next((m.value for m in c.measurements if case_label(case_of(m)) == case and m.response == response),
                None)


def input_warnings(result) -> list[str]:
    """The campaign file's warnings, as `run` printed them: the campaign's own when it was
    loaded from its file, else the output folder's input_warnings.json."""
    own = list(getattr(result.campaign, "warnings", []) or [])
    if own:
        return own
    try:
        return list(json.loads((Path(result.out) / "input_warnings.json").read_text())["warnings"])
    except (OSError, ValueError, KeyError, TypeError):
        return []


def _answer_page(book: Book, result) -> None:
    """Page 1: the calibrated parameters, the fixed contact values, the verification, the
    runs and the warnings, rounded by report.numbers."""
    c, runs, cal = result.campaign, result.runs, result.calibration
    sheet = Sheet(book, f"Calibration of {c.name}", "answer")
    if c.description:
        sheet.para(c.description)
    edem = c.rolling_friction_convention == "edem"
    sheet.para("Rolling friction is given in the campaign's convention, "
               + ("EDEM's (torque limit mu_r |Fn| R); the LIGGGHTS column is what a deck uses "
                  "(mu_r |Fn| R*, R* = R/2 for two equal spheres: particle-particle values doubled)."
                  if edem else "LIGGGHTS' (torque limit mu_r |Fn| R*, R* = R/2 for two equal spheres; "
                  "EDEM's particle-particle value is half of it)."), size=7.5)
    if not cal:
        sheet.para("No calibration: the campaign has no verification stage, or it did not finish.")
    else:
        _parameter_table(sheet, c, cal, edem)
    _fixed_table(sheet, c, cal, edem)
    if cal:
        _verification_table(sheet, c, cal)
        _met(sheet, c, cal)
    _rests_on(sheet, result)
    if cal:
        _solution_sentences(sheet, c, cal)
    _runs_summary(sheet, runs, result.failed)
    warnings = list(dict.fromkeys((cal or {}).get("surface_warnings") or []))    # one per text
    if warnings:
        sheet.heading("Warnings")
        for w in warnings:
            sheet.para(w, bullet="-")
    inputs = input_warnings(result)
    if inputs:
        sheet.heading("Input warnings (implausible, not impossible: check them)")
        for w in inputs:
            sheet.para(w, bullet="-", size=7.5)
    sheet.para("The material card (material.json, material.liggghts) holds these values for a production deck; "
               "calibration.json, unrounded.", size=7.5)
    sheet.close()


#: the ANOVA rows that are not terms of the model
_NOT_TERMS = ("Model", "Residual", "Lack of fit", "Pure error", "Cor total")


def _p_text(p) -> str:
    """A p value rounded to what it means: '< 0.0001', else two significant digits (0.00085,
    0.054, 0.60)."""
    if missing(p):
        return "-"
    return "< 0.0001" if p < 1e-4 else (f"{p:.5f}" if p < 1e-3 else significant(float(p), 2))


def _term_text(term: str, factors: dict) -> str:
    """'B (soil-soil mu_s)', 'BC (mu_s x mu_r)', 'B^2 (soil-soil mu_s squared)'."""
    letters = term.replace("^2", "")
    names = [_short(factors[k]) for k in letters if k in factors]
    if len(names) != len(letters):
        return term
    if term.endswith("^2"):
        return f"{term} ({names[0]} squared)"
    if len(names) == 1:
        return f"{term} ({names[0]})"
    return f"{term} (" + " x ".join(n.split(" ")[-1] for n in names) + ")"


def surface_support(result) -> list[dict]:
    """Per fitted surface of a measured reading, what the answer rests on: stage, case,
    response, unit, model_p and pred_r2 (of the surface, or of the polynomial beside a
    Gaussian process; None without one), alpha, `terms` (significant (term, p), smallest p
    first), `nearest` (the term of smallest p), `silent` (the factor letters no significant
    term involves), `factors` (letter -> name), `weak` (model p > alpha or predicted R2 < 0)
    and `check` (its verification entry of calibration.json, or None)."""
    c, cal = result.campaign, result.calibration or {}
    checks = {(case_label((v["test"], tuple(sorted((v.get("conditions") or {}).items())))), v["response"]): v
              for v in cal.get("verification") or []}
    out = []
    for (stage, case, response), surface in result.surfaces.items():
        if _measured(c, case, response) is None:
            continue
        poly = surface if hasattr(surface, "anova") else result.polynomials.get((stage, case, response))
        row = {"stage": stage, "case": case, "response": response, "polynomial": poly is surface,
               "unit": response_unit(c, case.partition("[")[0], response), "model_p": None, "pred_r2": None,
               "alpha": getattr(poly, "alpha", 0.05), "terms": [], "nearest": None, "silent": [], "factors": {},
               "weak": False, "check": checks.get((case, response))}
        if poly is not None:
            a = poly.anova.set_index("term")
            p = a["p"].get("Model")
            terms = sorted(((t, float(q)) for t, q in a["p"].items() if t not in _NOT_TERMS and not missing(q)),
                           key=lambda tq: tq[1])
            used = {k for t, q in terms if q < row["alpha"] for k in t.replace("^2", "")}
            row.update(model_p=None if missing(p) else float(p), pred_r2=poly.pred_r2,
                       terms=[(t, q) for t, q in terms if q < row["alpha"]], nearest=terms[0] if terms else None,
                       silent=[k for k in poly.factors if k not in used], factors=dict(poly.factors))
            row["weak"] = (row["model_p"] is not None and row["model_p"] > row["alpha"]) or \
                (row["pred_r2"] is not None and row["pred_r2"] < 0)
        out.append(row)
    return out


def _rests_on(sheet: Sheet, result) -> None:
    """'What the answer rests on': per surface of a measured reading its model p,
    predicted R2, significant terms and the factors none involves; for a weak surface, a
    sentence that the calibration rests on its verification runs (their number, range,
    mean and seed sd in the reading's unit)."""
    rows = surface_support(result)
    if not rows:
        return
    sheet.heading("What the answer rests on")
    table = []
    for r in rows:
        name = f"{r['case']} {r['response']} ({r['stage']}" + ("" if r["polynomial"] else ", its polynomial") + ")"
        if not r["factors"]:
            table.append([name, "-", "-", "a Gaussian process: no ANOVA", "-"])
            continue
        f, alpha = r["factors"], r["alpha"]
        p = _p_text(r["model_p"]) + (f" (> {alpha:g})" if r["model_p"] is not None and r["model_p"] > alpha else "")
        r2 = "undefined" if r["pred_r2"] is None else f"{r['pred_r2']:.2f}" + (" (< 0)" if r["pred_r2"] < 0 else "")
        terms = "; ".join(f"{_term_text(t, f)} p {_p_text(q)}" for t, q in r["terms"]) or \
            f"none at alpha {alpha:g}" + (f" (smallest p: {_term_text(r['nearest'][0], f)}, "
                                          f"{_p_text(r['nearest'][1])})" if r["nearest"] else "")
        table.append([name, p, r2, terms, ", ".join(_term_text(k, f) for k in r["silent"]) or "none"])
    sheet.table(["surface of a measured reading", "model p", "predicted R2", "significant terms",
                 "factors no significant term involves"], table, [0.2, 0.12, 0.1, 0.27, 0.2], size=7,
                align=["left", "right", "right", "left", "left"])
    for r in (r for r in rows if r["weak"]):
        sheet.para(_weak_sentence(r), size=7.5)


def _weak_sentence(r: dict) -> str:
    """Why a surface (a `surface_support` row) is weak, and what the calibration rests on
    instead: its verification runs, their number and spread in the reading's unit."""
    why = []
    if r["model_p"] is not None and r["model_p"] > r["alpha"]:
        why.append(f"model p {_p_text(r['model_p'])} > {r['alpha']:g}: its factors' effects are not told from "
                   "the seed noise")
    if r["pred_r2"] is not None and r["pred_r2"] < 0:
        why.append(f"predicted R2 {r['pred_r2']:.2f} < 0: it predicts a new run worse than the runs' mean does")
    text = f"The {r['case']} {r['response']} surface ({r['stage']}) is weak ({'; '.join(why)}), so the " \
           "calibration rests on its verification runs"
    v, unit = r["check"], r["unit"]
    if v is None or missing(v.get("simulated_mean")):
        return text + ", and none ran for this reading: nothing supports the calibrated values for it."
    n, sd, tol = int(v.get("n") or 0), v.get("simulated_std"), v.get("tolerance")
    seeds = [s for s in v.get("simulated") or [] if not missing(s)]
    spread = f"{fmt(min(seeds), unit)} to {fmt(max(seeds), unit, True)}, " if len(seeds) > 1 else ""
    text += (f": {n} seed{'s' if n != 1 else ''} at the calibrated values read {spread}mean "
             f"{fmt(v['simulated_mean'], unit, True)}"
             + ("" if missing(sd) or n < 2 else f", sd {fmt_difference(sd, unit, True)}")
             + f", against {fmt_pm(v['measured'], v.get('measured_std'), unit, True)} measured")
    if n < 2:
        return text + "; one run shows no seed spread."
    if missing(sd):
        return text + "."
    se = float(sd) / np.sqrt(n)
    text += f". The mean's standard error is {fmt_difference(se, unit, True)}"
    if missing(tol):
        return text + "."
    tol_text = fmt_difference(tol, unit, True)
    return text + (f", wider than the {tol_text} tolerance: these runs alone cannot show the calibration "
                   "within it; more replicates would." if se > float(tol) else f", within the {tol_text} tolerance.")


def _cut(p: dict) -> str:
    """', cut by the upper bound: widen the range' for an interval its range ends."""
    bound = {"high": "upper", "low": "lower"}.get(p.get("cut_by_bound"))
    return f", cut by the {bound} bound: widen the range" if bound else ""


#: how page 1 words a parameter the measurements do not inform (calibration.json "informed": false)
DECLARED = "declared value, not informed by the measurements"


def _status(p: dict) -> str:
    """A parameter entry's standing: held, declared (not informed), identified or not."""
    if p.get("informed") is False:
        return DECLARED
    if p.get("screened_out") or p.get("held"):
        return "held (screened out)" if p.get("screened_out") else "held: no interval"
    return ("identified" if p.get("identified", True) else "NOT identified") + _cut(p)


def _parameter_table(sheet: Sheet, c, cal: dict, edem: bool) -> None:
    """The parameters: calibrated value (or the declared one where the measurements do not
    inform it, with why), 95 % interval, range searched, and whether identified."""
    declared = {n: p for n, p in cal["parameters"].items() if p.get("informed") is False}
    sheet.heading("Calibrated and declared parameters" if declared else "Calibrated parameters")
    factors = cal.get("space", {}).get("factors", {})
    header = ["pair", "property", "unit", "value"] + (["LIGGGHTS"] if edem else []) + \
             ["95 % interval", "range searched", "identified by the measurements"]
    rows = []
    for n, p in cal["parameters"].items():
        pair, _, prop = n.rpartition(".")
        unit = unit_of(n)
        value = p.get("declared", p["value"]) if n in declared else p["value"]
        row = [pair, prop.replace("_", " "), "-" if unit == "1" else unit, fmt(value, unit)]
        if edem:
            row.append(fmt(p.get("value_liggghts"), unit) if "value_liggghts" in p else "same")
        row += [fmt_interval(p.get("interval_95"), unit), fmt_interval(factors.get(n), unit), _status(p)]
        rows.append(row)
    widths = [0.1, 0.13, 0.05, 0.07] + ([0.09] if edem else []) + [0.14, 0.13, 0.27]
    sheet.table(header, rows, widths, align=["left", "left", "left"] + ["right"] * (len(header) - 4) + ["left"])
    for n, p in declared.items():
        why = p.get("not_informed_why")
        sheet.para(f"{n} keeps its declared value, {fmt(p.get('declared', p['value']), unit_of(n), True)}, as no "
                   "measured reading answers to it" + (f": {why}" if why else "") + ".", size=7.5)
    diagnostics = (cal.get("family") or {}).get("diagnostics") or {}
    noise, error = diagnostics.get("noise_std") or {}, diagnostics.get("model_std") or {}
    if noise or error:
        def unit(label):
            case, _, response = label.rpartition(".")
            return response_unit(c, case.split("[")[0], response)
        said = [label + " " + ", ".join(
                    ([f"seed noise {fmt(noise[label], unit(label), True)}"] if label in noise else [])
                    + ([f"surface error {fmt_difference(error[label], unit(label), True)}"] if label in error else []))
                for label in dict.fromkeys([*noise, *error])]
        sheet.para("The intervals take each reading's seed noise as measured (the verification's replicates "
                   "and the design's replicated points, pooled) where its fit's residual is smaller, and its "
                   "surface's own error (its miss at the verified points beyond noise, and its leave-one-out "
                   "error): " + "; ".join(said) + ".", size=7.5)
    if edem and any("interval_95_liggghts" in p for p in cal["parameters"].values()):
        sheet.para("Rolling-friction intervals in LIGGGHTS' convention: " + "; ".join(
            f"{n} {fmt_interval(p['interval_95_liggghts'])}" for n, p in cal["parameters"].items()
            if p.get("interval_95_liggghts")), size=7.5)


def _fixed_table(sheet: Sheet, c, cal: dict, edem: bool) -> None:
    sheet.heading("Fixed contact values")
    calibrated = {n for n, p in ((cal or {}).get("parameters") or {}).items() if p.get("informed") is not False}
    props = ["restitution", "static_friction", "rolling_friction", "cohesion"]
    header = ["pair", "restitution", "static friction", "rolling friction"] + \
             (["rolling friction (LIGGGHTS)"] if edem else []) + ["cohesion (J/m3)"]
    rows = []
    for pair, inter in c.interactions.items():
        vals = inter.values()
        row = [pair]
        for prop in props:
            cell = "calibrated" if f"{pair}.{prop}" in calibrated else fmt(vals[prop], unit_of(prop))
            row.append(cell)
            if prop == "rolling_friction" and edem:
                row.append(cell if cell == "calibrated" else fmt(c.to_liggghts_rolling(pair, vals[prop])))
        rows.append(row)
    sheet.table(header, rows, [0.18, 0.13, 0.13, 0.13] + ([0.16] if edem else []) + [0.14])
    taken = [f"{pair} from {inter.calibration}" for pair, inter in c.interactions.items() if inter.calibration]
    if taken:
        sheet.para("Taken from other campaigns' calibrations: " + "; ".join(taken) + ".", size=7.5)
    mats = ", ".join(f"{name} (G {fmt(m.shear_modulus, 'Pa', True)}, nu {fmt(m.poisson)}, "
                     f"{fmt(m.density, 'kg/m3', True)})" for name, m in c.materials.items())
    sheet.para(f"Materials: {mats}.", size=7.5)


def _verification_table(sheet: Sheet, c, cal: dict) -> None:
    sheet.heading("Verification: simulated at the calibrated values with fresh seeds")
    header = ["measurement", "measured", "simulated mean +- std", "n", "error", "tolerance", "met"]
    rows = []
    for v in cal["verification"]:
        unit = response_unit(c, v["test"], v["response"])
        name = f"{v['test']} {v['response']}" + (f" ({_conditions(v['conditions'])})" if v["conditions"] else "")
        if v.get("held_out"):
            name += " [held out]"
        elif v.get("target") is False:
            name += " [checked]"
        err = "" if missing(v.get("error")) else f"{fmt_difference(v['error'], unit)} ({v['error_percent']:+.1f} %)"
        met = {True: "yes", False: "NO", None: "-"}[v.get("met")]
        rows.append([name, fmt_pm(v["measured"], v.get("measured_std"), unit, True),
                     fmt_pm(v.get("simulated_mean"), v.get("simulated_std"), unit, True), str(v["n"]), err,
                     fmt_difference(v.get("tolerance"), unit, True), met])
    sheet.table(header, rows, [0.23, 0.12, 0.16, 0.04, 0.15, 0.11, 0.06],
                align=["left", "right", "right", "right", "right", "right", "right"])
    if any(v.get("target") is False and not v.get("held_out") for v in cal["verification"]):
        sheet.para("[checked]: simulated at the calibrated values, not solved for (target: false).", size=7.5)


def _met(sheet: Sheet, c, cal: dict) -> None:
    """What `met` says, in sentences: every target verified within its tolerance, or why not;
    values on a bound of their range."""
    said = met_findings(c, cal)
    why = [sentence for breaks, sentence in said if breaks]
    if cal.get("met"):
        sheet.para("Met: every target and checked reading verified within its tolerance.", size=7.5)
    else:
        sheet.para("NOT met" + (": " + "; ".join(why) if why else "") + ".", size=7.5)
    for sentence in (sentence for breaks, sentence in said if not breaks):
        sheet.para(f"On a bound: {sentence}.", size=7.5)


def _solution_sentences(sheet: Sheet, c, cal: dict) -> None:
    first = next((v for v in cal["verification"] if v.get("target")), None)
    unit = response_unit(c, first["test"], first["response"]) if first else "1"
    lines = []
    if cal.get("predicted") is not None:
        model = "Gaussian-process surrogate" if cal.get("rule") == "most_probable" else "response surface"
        lines.append(f"The {model} predicts {fmt(cal['predicted'], unit, True)} at the calibrated values "
                     f"(95 % prediction interval {fmt_interval(cal.get('prediction_interval'), unit)}); the target is "
                     + ("reachable" if cal.get("reachable") else "NOT reachable") + " within the ranges searched.")
    lines.append(f"How the point was chosen: {cal['rule_description']}")
    sol, factors = cal.get("solution_set") or {}, cal.get("space", {}).get("factors", {})
    extent = sol.get("extent_coded") or {}
    spans = []
    for n, (a, b) in extent.items():
        if n in factors and b - a > 1e-3:          # one factor's solution set is a point
            lo, hi = factors[n]
            mid, half = (lo + hi) / 2, (hi - lo) / 2
            spans.append(f"{n} {fmt(mid + a * half, unit_of(n))} to {fmt(mid + b * half, unit_of(n))}")
    if spans:
        lines.append("Many parameter sets predict the target, not one: over that set " + "; ".join(spans)
                     + " (calibration.json, solution_set).")
    lines += advice_sentences(cal.get("advice_check") or [])
    for line in lines:
        sheet.para(line, size=7.5)


def _runs_summary(sheet: Sheet, runs, failed: int) -> None:
    sheet.heading("Runs")
    if not len(runs):
        sheet.para("No runs.")
        return
    per_stage = ", ".join(f"{n} {stage}" for stage, n in runs.stage.value_counts(sort=False).items())
    unique = runs.key.nunique() if "key" in runs else len(runs)
    shared = f"; {len(runs) - unique} of them counted by two stages (one run, reused)" if unique < len(runs) else ""
    text = f"{unique} LIGGGHTS runs ({per_stage}{shared}); {len(runs) - failed} used, {failed} failed."
    retried = runs[runs.retried_after.notna()] if "retried_after" in runs else runs.iloc[0:0]
    if len(retried):
        text += (f" Run again with a new seed after a failure: {len(retried)} ("
                 + ", ".join(f"{k} x{n}" for k, n in retried.retried_after.value_counts().items()) + ").")
    sheet.para(text)
    bad = runs[runs.status != "done"]
    for r in list(bad.itertuples())[:8]:
        sheet.para(f"{r.stage} point {fmt(r.point, 'count')}: {r.failure}: {r.reason} (runs/{r.key})", size=7.5,
                   bullet="-")
    if len(bad) > 8:
        sheet.para(f"and {len(bad) - 8} more failed runs: runs.csv and `dem-calib status` list them all.", size=7.5)


def _runs_table(book: Book, result) -> None:
    """Every run: the calibrated readings first, then the other responses; blank where a
    value does not apply; continued over as many pages as needed."""
    c, runs = result.campaign, result.runs
    names = [n for n in c.parameters if n in runs.columns]
    measured = [r for r in measured_responses(c) if f"resp_{r}" in runs.columns]
    others = [k[5:] for k in runs.columns if k.startswith("resp_") and k[5:] not in measured]
    responses = (measured + others)[:max(len(measured), 5)]
    tests = list(runs.test.unique()) if "test" in runs else []
    units = {r: response_unit(c, tests[0], r) if tests else "1" for r in responses}
    header = ["stage", "point", "rep", "run order"] + [_short(n).replace(" ", "\n", 1) for n in names] + \
             [r.replace("_", " ") + (f" ({units[r]})" if units[r] not in ("1", "count") else "")
              + (" *" if r in measured else "") for r in responses] + ["status", "wall s"]
    if len(tests) > 1:
        header.insert(1, "test")
    rows = []
    for r in runs.to_dict("records"):
        row = [r["stage"], fmt(r.get("point"), "count"), fmt(r.get("replicate"), "count"), fmt(r.get("run_order"), "count")]
        if len(tests) > 1:
            row.insert(1, str(r["test"]))
        row += [fmt(r[n], unit_of(n)) for n in names]
        row += [fmt(r.get(f"resp_{x}"), units[x]) for x in responses]
        row += [r["status"] if r["status"] == "done" else str(r.get("failure") or r["status"]),
                "" if missing(r.get("wall_s")) else f"{float(r['wall_s']):.1f}"]
        rows.append(row)
    widths = [0.1, 0.04, 0.03, 0.04] + ([0.07] if len(tests) > 1 else []) + [0.068] * len(names) + \
             [0.068] * len(responses) + [0.1, 0.035]
    sheet = Sheet(book, "Runs", "runs")
    sheet.para("* the responses the campaign measures (calibrated readings). Factors in actual units, the "
               "campaign's rolling convention; blank: not applicable (verification runs have no design order).",
               size=7)
    align = ["left"] + (["left"] if len(tests) > 1 else []) + ["right"] * (len(header) - 3 - (len(tests) > 1)) + \
            ["left", "right"]
    sheet.table(header, rows, widths, size=6.5, align=align)
    sheet.close()


def _sequence_pages(book: Book, result) -> None:
    """Per sequential stage: its batches (what ran, why, what the surrogates said at the
    point most likely to verify, the 95 % intervals) and the figure of the run sequence."""
    from ..measurements import calibration_targets
    from ..stages.common import target_label, target_tolerance
    campaign = result.campaign
    for stage, history in ((r.name, r.history) for r in result.of(SequentialResult) if r.history is not None):
        config = next(s for i, s in enumerate(campaign.stages) if f"{i + 1}-{s.kind}" == stage)
        targets = [(target_label(m), f"resp_{m.response}", m.value, target_tolerance(m, config),
                    response_unit(campaign, m.test, m.response)) for m in calibration_targets(campaign)]
        space = next(r.space for r in result.stages if r.name == stage)
        sheet = Sheet(book, f"Sequential design {stage}: the run sequence", f"sequence_{stage}")
        for _, h in history.iterrows():
            sheet.para(f"batch {h['batch']}: {h['action']}, {h['runs']} runs so far: {h['why']}", size=7.5,
                       bullet="-")
            said = ", ".join(f"{label.rpartition('.')[2]} {fmt_pm(h[f'{label}.mean'], h[f'{label}.sd'])}"
                             for label, *_ in targets if f"{label}.mean" in h and not missing(h[f"{label}.mean"]))
            if said:
                sheet.para(f"then at the candidate: {said} (surrogate sd), probability to verify "
                           f"{h['p_verify']:.2f}{', verified' if h['verified'] else ''}; 95 %: " + "; ".join(
                               f"{_short(n)} {fmt_interval((h[n + '.low'], h[n + '.high']))}" for n in space.names),
                           size=7, indent=0.03)
            if isinstance(h.get("stop"), str):
                sheet.para(f"stopped: {h['stop']}", size=7.5, indent=0.03)
        sheet.close()
        runs = result.runs[result.runs.stage.str.split(" retry").str[0] == stage]
        book.save(sequence_plot(history, runs, targets, list(space.names), space.lows, space.highs),
                  f"sequence_{stage}")


def _frame_page(book: Book, title: str, frame) -> None:
    """A data frame as a table, numbers to 4 significant digits, blank for missing."""
    sheet = Sheet(book, title, title)
    rows = [[fmt_stat(v) if isinstance(v, float) else ("" if v is None else str(v)) for v in row]
            for row in frame.to_numpy()]
    cols = [str(k).replace("_", " ") for k in frame.columns]
    sheet.table(cols, rows, [min(0.15, 0.88 / max(1, len(cols)))] * len(cols), size=7)
    sheet.close()


def _anova_page(book: Book, title: str, surface, unit: str) -> None:
    """ANOVA as Design-Expert prints it: Model first, the terms, Residual, Lack of Fit,
    Pure Error and Cor Total; p '< 0.0001'; the model's and lack of fit's significance;
    the fit statistics beneath."""
    a = surface.anova.set_index("term")
    model_label = {"linear": "Linear", "2fi": "2FI", "quadratic": "Quadratic"}.get(surface.model, surface.model)
    sheet = Sheet(book, title, title)
    sheet.para(f"ANOVA for the {model_label} model (coded factors: "
               + ", ".join(f"{k} = {v}" for k, v in surface.factors.items()) + ").", size=8)
    order = ["Model"] + [t for t in a.index if t not in _NOT_TERMS] + list(_NOT_TERMS[1:])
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
            label = f"  {t}-{_short(surface.factors[t])}"
        elif t not in _NOT_TERMS:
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


def _loop_pages(book: Book, loop: dict) -> None:
    """The loop's verdict, every candidate's score and the residuals before and after."""
    m = loop["misfit"]
    lines = [f"misfit of the calibrated model: chi2 = {significant(m['statistic'])} on {m['df']} df, p = {m['p']:.3g} "
             f"(alpha {loop['alpha']})", f"conclusion: {loop.get('conclusion', '')}", "",
             "candidate effects (score = misfit explained - 2 per added parameter):"]
    lines += [f"  {c['name']:14s} {c['parameter']:28s} explains {c['explained']:8.2f} of {c['chi2_declared_only']:.2f}"
              f"  p = {c['p']:.3g}  score {c['score']:8.2f}" for c in loop["candidates"]]
    recal = loop.get("recalibration")
    if recal:
        lines += ["", f"recalibrated with {loop['chosen']} among the factors: "
                  + ", ".join(f"{n} {lo:g}..{hi:g}" for n, (lo, hi) in recal["factors"].items())
                  + f"; {recal.get('design_points', 0)} design points"]
        lines += [f"  surface {k}: {v['runs']} runs, " + (f"R2 {v['r2']:.3f}" if v.get("r2") is not None else
                                                       f"Gaussian process, noise sd {v['noise_std']:.3g}")
              for k, v in recal.get("surfaces", {}).items()]
        lines += [f"  check {h['step']}: chi2 = {significant(h['misfit']['statistic'])} on {h['misfit']['df']} df, "
                  f"p = {h['misfit']['p']:.3g}" for h in loop["steps"]]
    lines += ["", "parameters before -> after:"]
    def value(k, v):
        return fmt(v, unit_of(k), True) if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)
    lines += [f"  {k:30s} {value(k, loop['parameters_before'][k]) if k in loop['parameters_before'] else '-'} -> "
              f"{value(k, v)}" for k, v in loop["parameters_after"].items()]
    intervals = (recal or {}).get("intervals") or {}
    if intervals:
        lines += ["", "95 % intervals after (the extended model's family):"]
        lines += [f"  {k:30s} {fmt_interval(p['interval_95'], unit_of(k))}  "
                  + _status(p) for k, p in intervals.items()]
    for when in ("before", "after"):
        e = loop[f"error_{when}"]
        lines += ["", f"error {when}: RMS {e['rms_percent']:.2f}% (scaled {e['rms_z']:.2f}) on the calibration set"
                  + (f", RMS {e['rms_percent_held_out']:.2f}% held out" if e["rms_percent_held_out"] is not None else "")]
        lines += [f"  {p['test']}.{p['response']}" + (f" ({_conditions(p['conditions'])})" if p['conditions'] else "")
                  + f": measured {p['measured']:.4g}, simulated "
                  + ("-" if p["simulated"] is None else f"{p['simulated']:.4g}, error {p['error_percent']:+.2f}%")
                  for p in e["per_measurement"]]
    _lines_page(book, "Closing the loop", lines)
    book.save(residual_plot(loop), "loop_residuals")


def _advice_page(book: Book, advice: dict) -> None:
    """What to measure next, and for the leading candidates their span along the family
    and the 95 % interval widths they would leave (now -> after)."""
    cands = advice["candidates"]
    names = list(cands[0]["width_before"]) if cands else []
    sheet = Sheet(book, "What to measure next", "advice")
    sheet.para(advice["advice"])
    sheet.para("Unidentified now: " + (", ".join(advice["unidentified"]) or "none") + ".")
    sheet.para("z_span: the reading's span along the family over its seed standard deviation; widths: the "
               "95 % interval now -> if the lab measured the reading.", size=7.5)
    header = ["", "test", "conditions", "reading", "z_span"] + [f"{_short(n).split(' ')[-1]} width" for n in names]
    rows = [[str(c["rank"]), c["test"].removeprefix("advise_"),
             ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in c["conditions"].items()),
             c["response"], f"{c['z_span']:.1f}"]
            + [f"{c['width_before'][n]:.3g} -> {c['width_after'][n]:.3g}" for n in names] for c in cands[:40]]
    sheet.table(header, rows, [0.04, 0.17, 0.19, 0.16, 0.06] + [0.12] * len(names), size=7,
                align=["right", "left", "left", "left", "right"] + ["right"] * len(names))
    if len(cands) > 40:
        sheet.para(f"... {len(cands) - 40} more in advise.json", size=7.5)
    sheet.close()


def heap_runs(runs, tests, n: int = 4):
    """The finished runs whose heaps the report shows: the first `n` of the verification
    stage, else of the first stage; only the campaign's own `tests` (not the advisor's
    library tests, which a later stage adds)."""
    if not len(runs):
        return runs
    done = runs[(runs.status == "done") & runs.test.isin(list(tests))]
    verified = done[done.stage.astype(str).str.endswith("-verify")]
    return (verified if len(verified) else done[done.stage == done.stage.iloc[0]] if len(done) else done).head(n)


def _heap_pages(book: Book, result) -> None:
    """Heap profiles of the verification runs (or the first design runs)."""
    for row in heap_runs(result.runs, result.campaign.tests).itertuples():
        settings = result.campaign.tests[row.test]
        try:
            heap = bench_test(settings.template).heap(Path(result.out) / "runs" / row.key, settings)
        except (OSError, ValueError):
            continue
        if heap is None:
            continue
        lab = next(((m.response, m.value) for m in result.campaign.measurements
                    if m.test == row.test and m.response in ("angle_of_repose", "height_angle")), None)
        title = f"{row.stage} point {row.point} replicate {row.replicate} ({row.key})"
        fig, (side, profile) = plt.subplots(2, 1, figsize=(6.5, 6.5), height_ratios=[0.7, 1.3])
        try:
            plot_heap_side(heap, read_dump(Path(result.out) / "runs" / row.key / "final.dump").atoms, ax=side,
                           title=f"settled heap, side view: {title}", measured=lab)
        except (OSError, ValueError):
            side.set_axis_off()
        plot_heap_profile(heap, ax=profile, title="surface profile by sector", measured=lab)
        fig.tight_layout()
        book.save(fig, f"heap_{row.key}")
