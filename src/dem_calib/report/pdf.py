"""report.pdf: the human review of a campaign (design, ANOVA, surfaces, heaps, verification)."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from ..analysis.identification import pair_plot  # noqa: E402
from ..benchtests import bench_test, response_unit  # noqa: E402
from ..manifest import atomic  # noqa: E402
from ..measurements import case_label  # noqa: E402
from ..numbers import fmt, fmt_difference, fmt_interval, fmt_pm, missing, significant, unit_of  # noqa: E402
from ..responses.dump import read_dump  # noqa: E402
from .closing import advice_sentences, met_findings  # noqa: E402
from .heap_plot import plot_heap_profile, plot_heap_side  # noqa: E402
from .layout import A4, Book, Sheet  # noqa: E402
from .pages import NOT_TERMS, conditions_text, measured_value, short, status  # noqa: E402
from .verification_plot import verification_plot  # noqa: E402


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


def measured_responses(campaign) -> list[str]:
    """The responses the campaign measures, in the order they first appear."""
    out = []
    for m in campaign.measurements:
        if m.response not in out:
            out.append(m.response)
    return out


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
        for r in result.stages:
            r.pages(book, result)
        _heap_pages(book, result)
    return path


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


def _p_text(p) -> str:
    """A p value rounded to what it means: '< 0.0001', else two significant digits (0.00085,
    0.054, 0.60)."""
    if missing(p):
        return "-"
    return "< 0.0001" if p < 1e-4 else (f"{p:.5f}" if p < 1e-3 else significant(float(p), 2))


def _term_text(term: str, factors: dict) -> str:
    """'B (soil-soil mu_s)', 'BC (mu_s x mu_r)', 'B^2 (soil-soil mu_s squared)'."""
    letters = term.replace("^2", "")
    names = [short(factors[k]) for k in letters if k in factors]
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
        if measured_value(c, case, response) is None:
            continue
        poly = surface if hasattr(surface, "anova") else result.polynomials.get((stage, case, response))
        row = {"stage": stage, "case": case, "response": response, "polynomial": poly is surface,
               "unit": response_unit(c, case.partition("[")[0], response), "model_p": None, "pred_r2": None,
               "alpha": getattr(poly, "alpha", 0.05), "terms": [], "nearest": None, "silent": [], "factors": {},
               "weak": False, "check": checks.get((case, response))}
        if poly is not None:
            a = poly.anova.set_index("term")
            p = a["p"].get("Model")
            terms = sorted(((t, float(q)) for t, q in a["p"].items() if t not in NOT_TERMS and not missing(q)),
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
        row = [pair, prop.replace("_", " "), "-" if unit == "1" else unit, fmt(p["value"], unit)]
        if edem:
            row.append(fmt(p.get("value_liggghts"), unit) if "value_liggghts" in p else "same")
        row += [fmt_interval(p.get("interval_95"), unit), fmt_interval(factors.get(n), unit), status(p)]
        rows.append(row)
    widths = [0.1, 0.13, 0.05, 0.07] + ([0.09] if edem else []) + [0.14, 0.13, 0.27]
    sheet.table(header, rows, widths, align=["left", "left", "left"] + ["right"] * (len(header) - 4) + ["left"])
    for n, p in declared.items():
        why, unit = p.get("not_informed_why"), unit_of(n)
        at = (f"keeps its declared value, {fmt(p['value'], unit, True)}" if np.isclose(p["value"], p["declared"])
              else f"stays at {fmt(p['value'], unit, True)}, where the verified point has it (declared "
                   f"{fmt(p['declared'], unit, True)})")
        sheet.para(f"{n} {at}, as no measured reading answers to it" + (f": {why}" if why else "") + ".", size=7.5)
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
        name = f"{v['test']} {v['response']}" + (f" ({conditions_text(v['conditions'])})" if v["conditions"] else "")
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
    header = ["stage", "point", "rep", "run order"] + [short(n).replace(" ", "\n", 1) for n in names] + \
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
