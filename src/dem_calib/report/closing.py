"""Why a campaign ends with exit 1: its failed runs and its unmet measurements, each said
in a sentence, so a batch log's last lines explain the status; and whether the advisor's
promise held for a measurement it advised."""

from __future__ import annotations

from collections import Counter

from ..analysis.discrimination import PROMISE_FACTOR
from ..benchtests import response_unit
from ..execution.launcher import TRANSIENT_FAILURES
from ..numbers import fmt, fmt_difference, fmt_pm, unit_of
from .pages import settings_text

#: what a user can do about a failed run, by how its kind is retried
WHAT_TO_DO = {True: "the next `dem-calib run` tries it again",
              False: "`dem-calib run --retry-failed` runs it again once its cause is mended"}


def exit_reasons(result) -> list[str]:
    """Sentences saying why `result` is not a success (empty when it is one)."""
    runs, cal, out = result.runs, result.calibration or {}, []
    if len(runs) and "status" in runs:
        failed = runs[runs.status != "done"].drop_duplicates("key")
        for kind, n in sorted(Counter(failed.failure.fillna("unclassified")).items()):
            example = failed[failed.failure.fillna("unclassified") == kind].iloc[0]
            out.append(f"{n} run{'s' if n != 1 else ''} failed as {kind} (e.g. {example.key}: {example.reason}); "
                       + WHAT_TO_DO[kind in TRANSIENT_FAILURES])
    if not cal:
        out.append("no calibration: no design stage produced a surface to solve"
                   + (" (every run it needed failed)" if len(runs) and (runs.status != "done").all() else ""))
        return out
    said = met_findings(result.campaign, cal)
    if any(breaks for breaks, _ in said):
        out += [sentence for _, sentence in said]
    if not cal.get("verification"):
        out.append("nothing was verified by simulation (no verify stage ran)")
    return out


def met_findings(campaign, cal: dict) -> list[tuple[bool, str]]:
    """(whether it makes `met` false, a sentence) for each thing `met` rests on: readings
    verified outside their tolerance, targets out of the surfaces' reach, chosen values on
    a bound of their range: calibration.json's `findings`."""
    checks = {(c["test"], c["response"]): c for c in cal.get("verification", [])}
    found = cal.get("findings", [])
    out = []
    for f in found:
        if f["finding"] == "missed":
            c = checks[(f["test"], f["response"])]
            unit = c.get("unit") or response_unit(campaign, c["test"], c["response"])
            role = "target" if f["target"] else "checked reading"
            out.append((True, f"{c['test']}.{c['response']} ({role}) not met: simulated "
                              f"{fmt_pm(c['simulated_mean'], c.get('simulated_std'), unit, True)} (n={c['n']}) against "
                              f"{fmt(c['measured'], unit, True)} measured, outside its tolerance of "
                              f"{fmt_difference(c['tolerance'], unit, True)}"))
        elif f["finding"] == "unreachable":
            out.append((True, f"{f['target']} cannot be met on the surfaces inside the parameter ranges: "
                              f"{f['reason']}; the point verified is the best compromise (widen the ranges, "
                              "or check the measured values)"))
        elif f["finding"] == "on_bound":
            name = f["parameter"]
            out.append((False, f"{name} is on the {f['bound']} bound of its range ({fmt(f['value'], unit_of(name))}): "
                               "the range may be too narrow, and its interval is cut by it (widen the range)"))
    return out


def advice_sentences(checks: list[dict]) -> list[str]:
    """Per advised measurement now measured: per parameter the width the advisor predicted
    and the width achieved (calibration.json's `advice_check`)."""
    def word(ratio: float) -> str:
        return "as predicted" if 1 / PROMISE_FACTOR <= ratio <= PROMISE_FACTOR else \
            ("narrower than predicted" if ratio < 1 else "NOT as narrow as predicted")
    out = []
    for ch in checks:
        parts = [f"{n} {fmt(ch['width_before'][n], unit_of(n))} -> {fmt(ch['width_after'][n], unit_of(n))} "
                 f"predicted, {fmt(w, unit_of(n))} achieved ({word(ch['ratio'][n])})"
                 for n, w in ch["width_achieved"].items() if n in ch.get("width_before", {})]
        where = " at " + settings_text(ch["conditions"]) if ch.get("conditions") else ""
        out.append(f"The advised {ch['test']}.{ch['response']}{where} (rank {ch.get('rank')}), widths of the 95 % "
                   f"intervals: " + "; ".join(parts) + f" (within a factor {PROMISE_FACTOR:g} counts as predicted).")
    return out
