"""report.pdf: the human review of a campaign (design, ANOVA, surfaces, heaps, verification)."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from ..analysis.identification import pair_plot  # noqa: E402
from ..benchtests import bench_test  # noqa: E402
from .heap_plot import plot_heap_profile  # noqa: E402
from .loop_plot import residual_plot  # noqa: E402
from .surface_plots import (contour_plot, normal_probability_plot, pareto_chart,  # noqa: E402
                            predicted_vs_actual, residuals_vs_run_order, surface_3d_plot)

_SHORT = {"restitution": "e", "static_friction": "mu_s", "rolling_friction": "mu_r", "cohesion": "coh"}


def _short(column: str) -> str:
    """'soil-soil.static_friction_coded' -> 'soil-soil mu_s_coded' (table headers)."""
    pair, dot, rest = column.partition(".")
    for prop, short in _SHORT.items():
        if dot and rest.startswith(prop):
            return f"{pair} {short}{rest[len(prop):]}"
    return column

A4 = (8.27, 11.69)


def _text_page(pdf: PdfPages, title: str, lines: list[str]) -> None:
    fig = plt.figure(figsize=A4)
    fig.text(0.06, 0.96, title, fontsize=15, weight="bold", va="top")
    fig.text(0.06, 0.92, "\n".join(lines), fontsize=8.5, va="top", family="monospace")
    pdf.savefig(fig)
    plt.close(fig)


def _table_page(pdf: PdfPages, title: str, frame, max_rows: int = 45, col_widths=None) -> None:
    """The first `max_rows` rows of `frame` as a table; `col_widths` in fractions of the page."""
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


def write_report(result) -> Path:
    """Write report.pdf into the campaign's output folder and return its path."""
    out = Path(result.out)
    path = out / "report.pdf"
    c, runs, cal = result.campaign, result.runs, result.calibration
    names = list(c.parameters)
    with PdfPages(path) as pdf:
        lines = [f"campaign: {c.name}", c.description, "",
                 f"runs: {len(runs)}  failed: {result.failed}",
                 f"rolling friction convention of the campaign: {c.rolling_friction_convention}", ""]
        if cal:
            lines += ["calibrated parameters (95 % interval of the family consistent with the measurements):"] + [
                f"  {n:34s} {p['value']:.4g}" + (f"  (LIGGGHTS {p['value_liggghts']:.4g})" if "value_liggghts" in p else "")
                + (f"  [{p['interval_95'][0]:.3g}, {p['interval_95'][1]:.3g}]" if p.get("interval_95") else "")
                + ("" if p.get("identified", True) else ("  held" if p.get("held") else "  NOT identified"))
                for n, p in cal["parameters"].items()]
            lines += ["", f"rule: {cal['rule_description']}", f"target reachable in the ranges: {cal['reachable']}",
                      f"predicted at the point: {cal['predicted']:.3f}  95% PI {cal['prediction_interval']}", ""]
            for v in cal["verification"]:
                lines.append(f"verification {v['test']}.{v['response']}: measured {v['measured']}, simulated "
                             f"{v['simulated_mean']} +- {v['simulated_std']} (n={v['n']}), met={v['met']}")
            lines += ["", "solution set:", *json.dumps(cal["solution_set"], indent=1, default=str).splitlines()[:25]]
            if cal["surface_warnings"]:
                lines += ["", "warnings:", *cal["surface_warnings"]]
        retried = runs[runs.retried_after.notna()] if "retried_after" in runs else runs.iloc[0:0]
        if len(retried):
            lines += ["", f"runs again with a new seed after a failure: {len(retried)} "
                      f"({', '.join(f'{k} x{n}' for k, n in retried.retried_after.value_counts().items())})"]
        failed = runs[runs.status != "done"] if len(runs) else runs
        if len(failed):
            lines += ["", "failed runs:"] + [f"  {r.key} {r.stage} point {r.point}: {r.failure}: {r.reason}"
                                              for r in failed.itertuples()]
        _text_page(pdf, "dem-calib calibration report", lines)
        if result.family is not None:
            chosen = {n: cal["parameters"][n]["value"] for n in result.family.names}
            pdf.savefig(pair_plot(result.family, chosen=chosen))
        if len(runs):
            cols = ["stage", "point", "run_order", "replicate", "seed", *names] + \
                   [k for k in runs.columns if k.startswith("resp_angle_of_repose")] + ["status", "wall_s"]
            _table_page(pdf, "Runs", runs[[k for k in cols if k in runs.columns]]
                        .rename(columns=_short))
        for stage, effects in result.screening.items():
            _table_page(pdf, f"Screening {stage}: main effects on {effects.attrs['response']} "
                        f"(error df {effects.attrs['df_error']})", effects.round(4))
            fig = pareto_chart(effects, alpha=effects.attrs["alpha"])
            pdf.savefig(fig)
            plt.close(fig)
        for stage, steps in result.ascent.items():
            _table_page(pdf, f"Steepest ascent {stage}", steps.round(4)
                        .rename(columns=_short))
        for (stage, case, response), surface in result.surfaces.items():
            _table_page(pdf, f"ANOVA {stage} {case}.{response}  R2={surface.r2:.3f} "
                        f"adj R2={surface.adj_r2:.3f} pred R2={surface.pred_r2}", surface.anova)
            pairs = itertools.combinations(surface.names, 2)
            for fig in (*(plot(surface, x, y) for x, y in pairs for plot in (contour_plot, surface_3d_plot)),
                        predicted_vs_actual(surface, response), normal_probability_plot(surface),
                        residuals_vs_run_order(surface)):
                pdf.savefig(fig)
                plt.close(fig)
        if result.loop:
            _loop_pages(pdf, result.loop)
        if result.advice:
            _advice_page(pdf, result.advice)
        _heap_pages(pdf, result)
    return path


def _loop_pages(pdf: PdfPages, loop: dict) -> None:
    """The loop's verdict, every candidate's score and the residuals before and after."""
    m = loop["misfit"]
    lines = [f"misfit of the calibrated model: chi2 = {m['statistic']:.2f} on {m['df']} df, p = {m['p']:.3g} "
             f"(alpha {loop['alpha']})", f"conclusion: {loop.get('conclusion', '')}", "",
             "candidate effects (score = misfit explained - 2 per added parameter):"]
    lines += [f"  {c['name']:14s} {c['parameter']:28s} explains {c['explained']:8.2f} of {c['chi2_declared_only']:.2f}"
              f"  p = {c['p']:.3g}  score {c['score']:8.2f}" for c in loop["candidates"]]
    recal = loop.get("recalibration")
    if recal:
        lines += ["", f"recalibrated with {loop['chosen']} among the factors: "
                  + ", ".join(f"{n} {lo:g}..{hi:g}" for n, (lo, hi) in recal["factors"].items())
                  + f"; {recal.get('design_points', 0)} design points"]
        lines += [f"  surface {k}: {v['runs']} runs, R2 {v['r2']:.3f}" for k, v in recal.get("surfaces", {}).items()]
        lines += [f"  check {h['step']}: chi2 = {h['misfit']['statistic']:.2f} on {h['misfit']['df']} df, "
                  f"p = {h['misfit']['p']:.3g}" for h in loop["steps"]]
    lines += ["", "parameters before -> after:"]
    lines += [f"  {k:30s} {loop['parameters_before'].get(k, '-')} -> {v}" for k, v in loop["parameters_after"].items()]
    for when in ("before", "after"):
        e = loop[f"error_{when}"]
        lines += ["", f"error {when}: RMS {e['rms_percent']:.2f}% (scaled {e['rms_z']:.2f}) on the calibration set"
                  + (f", RMS {e['rms_percent_held_out']:.2f}% held out" if e["rms_percent_held_out"] is not None else "")]
        lines += [f"  {p['test']}.{p['response']} {p['conditions']}: measured {p['measured']:.4g}, simulated "
                  + ("-" if p["simulated"] is None else f"{p['simulated']:.4g}, error {p['error_percent']:+.2f}%")
                  for p in e["per_measurement"]]
    _text_page(pdf, "Closing the loop", lines)
    fig = residual_plot(loop)
    pdf.savefig(fig)


def _advice_page(pdf: PdfPages, advice: dict) -> None:
    """What to measure next, and for the leading candidates their span along the family
    and the 95 % interval widths they would leave (now -> after)."""
    import textwrap
    cands = advice["candidates"]
    names = list(cands[0]["width_before"]) if cands else []
    lines = textwrap.wrap(advice["advice"], 95) + [
        "", "unidentified now: " + (", ".join(advice["unidentified"]) or "none"), "",
        "z_span: the reading's span along the family over its seed std; widths: 95 % interval now -> if measured", "",
        f"{'':4s}{'reading':36s}{'z_span':>7s}" + "".join(f"{_short(n).split(' ')[-1]:>16s}" for n in names)]
    for c in cands[:40]:
        where = "[" + ",".join(f"{k}={v}" for k, v in c["conditions"].items()) + "]" if c["conditions"] else ""
        widths = "".join(f"{c['width_before'][n]:.3g} -> {c['width_after'][n]:.3g}".rjust(16) for n in names)
        lines.append(f"{c['rank']:3d} {(c['test'] + where + '.' + c['response'])[:35]:36s}{c['z_span']:7.1f}{widths}")
    if len(cands) > 40:
        lines.append(f"    ... {len(cands) - 40} more in advise.json")
    _text_page(pdf, "What to measure next", lines)


def _heap_pages(pdf: PdfPages, result) -> None:
    """Heap profiles of the verification runs (or the first design runs)."""
    runs = result.runs
    if not len(runs):
        return
    done = runs[runs.status == "done"]
    pick = done[done.stage == done.stage.iloc[-1]].head(4) if len(done) else done
    for row in pick.itertuples():
        settings = result.campaign.tests[row.test]
        try:
            heap = bench_test(settings.template).heap(Path(result.out) / "runs" / row.key, settings)
        except (OSError, ValueError):
            continue
        if heap is None:
            continue
        fig = plot_heap_profile(heap, title=f"{row.stage} point {row.point} replicate {row.replicate} ({row.key})")
        pdf.savefig(fig)
        plt.close(fig)
