"""Verification: the solution simulated with fresh seeds, corrective steps while it
misses, and the calibration that results (calibration.json)."""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
import pandas as pd
from pydantic import Field

from ..analysis.correction import Check, correct
from ..analysis.identification import family, surrogate_noise
from ..analysis.response_surface import ResponseSurface
from ..benchtests import bench_test, response_unit
from ..materials import rolling_in
from ..numbers import fmt_difference
from ..measurements import calibration_targets, case_label, case_of, family_measurement, measurement_cases
from ..space import on_bound
from .ascent import AscentResult
from .base import CampaignResult, Stage, StageConfig, VerifyResult
from .screening import ScreeningResult
from .common import replicated, surface_of, target_label, target_runs, target_scale, target_tolerance

#: seed indices of verification runs start here, apart from design runs
VERIFY_SEED_BASE = 100_000


class VerifyStage(StageConfig):
    kind: Literal["verify"]
    solves: ClassVar[bool] = True
    needs: ClassVar[tuple[str, ...]] = ("design",)
    needs_why: ClassVar[str] = "its surrogate gives the point"
    example: ClassVar[dict] = {"replicates": 2}
    replicates: int = Field(default=3, ge=1)
    tolerance: float | None = Field(default=None, gt=0,
                                    description="accepted |error| in the response's units; "
                                                "the measurement's std if larger")
    tolerance_percent: float | None = Field(default=None, gt=0, le=100,
                                            description="accepted |error| in percent of the measured "
                                                        "value (targets in different units)")
    refine: int = Field(default=0, ge=0, le=5,
                        description="corrective steps along the surface gradient while the "
                                    "verification misses the measurement")


class Verify(Stage):
    Config = VerifyStage

    def not_ready(self, before: CampaignResult) -> str | None:
        return None if before.solution is not None else "no fitted design stage before it; nothing to verify"

    def run(self, runner, before: CampaignResult) -> VerifyResult:
        held = uninformed(runner.campaign, before, self.config)
        # a point the stage before already verified by simulation is kept as it is: its
        # uninformed factors are reported as such, not moved (its runs are the verification)
        kept = bool(before.stages) and getattr(before.stages[-1], "point_verified", False)
        for n, why in held.items():
            runner.progress.log(f"{self.name}: {n} is not informed by the measurements ({why})"
                                + ("; kept where the verified point has it" if kept else ""))
        runs, calibration_json = verify(runner, before, self.name, self.config, held, move_held=not kept)
        fam = identify(runner.campaign, before, runner.progress, self.name, runs, held)
        return VerifyResult(self.name, runs, before.space_now,
                            with_family(calibration_json, fam, runner.campaign, held), fam)


def rolling_conventions(campaign, name: str, entry: dict) -> dict:
    """A rolling friction's calibration.json entry with its value and interval under both
    conventions' keys (value_liggghts, value_edem, interval_95_liggghts, interval_95_edem);
    `value` and `interval_95` stay in the campaign's convention. Other entries as given."""
    if not name.endswith("rolling_friction"):
        return entry
    pair, given = name.rpartition(".")[0], campaign.rolling_friction_convention
    lig = lambda v: rolling_in(pair, v, given, "liggghts")                                # noqa: E731
    edem = lambda v: rolling_in(pair, v, given, "edem")                                   # noqa: E731
    iv = entry.get("interval_95")
    return entry | {"value_liggghts": lig(entry["value"]), "value_edem": edem(entry["value"]),
                    "interval_95_liggghts": [lig(v) for v in iv] if iv else None,
                    "interval_95_edem": [edem(v) for v in iv] if iv else None}


def fixed_values(campaign) -> dict[str, dict[str, float]]:
    """calibration.json's `fixed`: the declared contact values by pair, rolling friction
    under both conventions' keys (rolling_friction_liggghts, rolling_friction_edem)."""
    out = {}
    for pair, values in campaign.pair_values().items():
        rolling = values.pop("rolling_friction")
        out[pair] = values | {"rolling_friction_liggghts": rolling,
                              "rolling_friction_edem": rolling_in(pair, rolling, "liggghts", "edem")}
    return out


def declared_value(campaign, name: str) -> float:
    """A calibrated parameter's value as the campaign declares it under `interactions`
    (the campaign's rolling convention)."""
    pair, _, prop = name.rpartition(".")
    return float(campaign.interactions[pair].values()[prop])


def uninformed(campaign, result: CampaignResult, stage, steps: int = 11) -> dict[str, str]:
    """Calibrated factors that no measured target answers to at the solution: moved over
    its whole range (the others at the solution), the factor changes no target's surface
    by its tolerance (`target_tolerance`). The verification holds each at its declared
    value (or, after a stage that verified its point, reports it as not informed there),
    so the calibration does not report the middle of a range as calibrated: {name: why}."""
    targets = [m for m in calibration_targets(campaign) if surface_of(result, m) is not None]
    if result.solution is None or not targets:
        return {}
    space, point = result.space, np.asarray(result.solution.point, dtype=float)
    out = {}
    for i, n in enumerate(space.names):
        grid = np.repeat(point[None, :], steps, axis=0)
        grid[:, i] = np.linspace(-1.0, 1.0, steps)
        effects = {target_label(m): float(np.ptp(surface_of(result, m).predict(grid))) for m in targets}
        if all(effects[target_label(m)] < target_tolerance(m, stage) for m in targets):
            out[n] = "over its range " + ", ".join(_moves(label, e, target_tolerance(m, stage), m, campaign)
                                                   for m, (label, e) in zip(targets, effects.items()))
    return out


def _moves(label: str, effect: float, tolerance: float, m, campaign) -> str:
    """'slip.slip_angle moves 0.2 deg (tolerance 0.5 deg)', as errors are printed
    (`numbers.fmt_difference`); under a hundredth of the tolerance, said so."""
    unit = response_unit(campaign, m.test, m.response)
    tol = fmt_difference(tolerance, unit, True)
    if effect < 0.01 * tolerance:
        return f"{label} moves less than a hundredth of its tolerance ({tol})"
    return f"{label} moves {fmt_difference(effect, unit, True)} (tolerance {tol})"


def held_point(campaign, space, coded: np.ndarray, held: dict[str, str]) -> np.ndarray:
    """The coded point with each uninformed factor at its declared value (where that lies
    in the range searched; else it stays where the solver put it)."""
    out = coded.copy()
    for n in held:
        i = space.names.index(n)
        c = 2.0 * (declared_value(campaign, n) - space.lows[i]) / (space.highs[i] - space.lows[i]) - 1.0
        if -1.0 <= c <= 1.0:
            out[i] = c
    return out


def identify(campaign, result: CampaignResult, progress, name: str, runs: pd.DataFrame | None = None,
             held: dict[str, str] | None = None):
    """The family of parameter sets consistent with every calibration target on its
    latest surface (`analysis.identification.family`, the readings by `family_measurement`),
    or None when no target has one. With the verification's `runs` the family takes the
    seed noise as they and the design's replicates measure it, and each polynomial
    surface's own error as its misses at the verified points and its leave-one-out show."""
    targets = [m for m in calibration_targets(campaign) if surface_of(result, m) is not None]
    if not targets:
        return None
    space = result.space
    noise, error = {}, {}
    for m in targets:
        surface, label = surface_of(result, m), target_label(m)
        if not isinstance(surface, ResponseSurface):
            continue
        points = []
        if runs is not None:
            got = target_runs(runs, name, m)
            points = [(group[[f"{n}_coded" for n in space.names]].iloc[[0]].set_axis(space.names, axis=1),
                       group[f"resp_{m.response}"].to_numpy(dtype=float)) for _, group in got.groupby("point")]
        seed, error[label] = surrogate_noise(surface, points)
        if seed is not None:
            noise[label] = seed
    try:
        fam = family({target_label(m): surface_of(result, m) for m in targets},
                     {target_label(m): family_measurement(m) for m in targets},
                     space.names, space.lows, space.highs, noise_std=noise, model_std=error)
    except ValueError as exc:              # a saturated surface and an exact measurement
        progress.log(f"{name}: no parameter intervals: {exc}")
        return None
    held = held or {}
    progress.log(f"{name}: 95 % intervals " + "; ".join(
        f"{n} not informed (declared {declared_value(campaign, n):.3g})" if n in held else
        f"{n} {lo:.3g}..{hi:.3g}" + ("" if fam.identified[n] else " (NOT identified)")
        + (f" (cut by its {fam.cut_by_bound[n]} bound)" if fam.cut_by_bound.get(n) else "")
        for n, (lo, hi) in fam.interval_95.items()))
    return fam


def with_family(cal: dict, fam, campaign, held: dict[str, str] | None = None) -> dict:
    """calibration.json with each calibrated parameter's 95 % interval (in the campaign's
    rolling convention, and LIGGGHTS' beside it), its width as a fraction of the range
    searched and whether it is identified; screened-out parameters are held, not
    identified by the measurements; a factor no measurement answers to (`uninformed`)
    is not informed: its interval is the range searched."""
    held = held or {}
    if fam is None and not held:
        return cal
    ranges = cal["space"]["factors"]
    params = {}
    for n, entry in cal["parameters"].items():
        if n in held:
            entry = entry | {"interval_95": ranges[n], "width_fraction": 1.0, "identified": False,
                             "cut_by_bound": None}
        elif fam is not None and n in fam.interval_95:
            lo, hi = fam.interval_95[n]
            entry = entry | {"interval_95": [float(lo), float(hi)], "median": float(fam.median[n]),
                             "width_fraction": float(fam.width_fraction[n]), "identified": bool(fam.identified[n]),
                             "cut_by_bound": fam.cut_by_bound.get(n)}
        else:
            entry = entry | {"interval_95": None, "identified": False, "held": True}
        params[n] = rolling_conventions(campaign, n, entry)
    out = cal | {"parameters": params, "unidentified": [n for n, p in params.items() if not p["identified"]]}
    if fam is not None:
        out["family"] = {k: v for k, v in fam.to_dict().items() if k != "parameters"}    # those are above
    return out


def verify(runner, result: CampaignResult, name: str, stage,
           held: dict[str, str] | None = None, move_held: bool = True) -> tuple[pd.DataFrame, dict]:
    """Simulate the solution with seed replicates; while a target's mean misses its
    measurement by more than its tolerance, take up to `stage.refine` corrective steps
    (`analysis.correction.correct`, the loop's too: a Gauss-Newton step on the simulator,
    the surfaces giving the slopes), each verified with fresh seeds. The `held` factors
    (`uninformed`) take no step; with `move_held` they start at their declared values. The
    attempt nearest the measurements is the calibration: (every run of the stage,
    calibration.json)."""
    held = held or {}
    campaign, progress = runner.campaign, runner.progress
    targets = [m for m in calibration_targets(campaign) if surface_of(result, m) is not None]
    surfaces, space = [surface_of(result, m) for m in targets], result.space
    scales = np.array([target_scale(m) for m in targets])
    tolerances = np.array([target_tolerance(m, stage) for m in targets])
    coded = np.asarray(result.solution.point, dtype=float)
    coded = held_point(campaign, space, coded, held) if move_held else coded
    free = np.array([n not in held for n in space.names])
    frames, history = [], []

    def run_at(coded, attempt: int, cases=None) -> pd.DataFrame:
        """The attempt's seed replicates at a coded point (its number is the point id)."""
        seeds = [VERIFY_SEED_BASE + 1000 * attempt + r for r in range(stage.replicates)]
        point = pd.DataFrame([{f"{n}_coded": float(c) for n, c in zip(space.names, coded)} | {"point": attempt}])
        return runner.run(name, replicated(point, stage.replicates), seeds, space, cases=cases)

    def check(coded, attempt: int) -> Check:
        runs = run_at(coded, attempt)
        frames.append(runs)
        means = np.array([target_runs(runs, name, m)[f"resp_{m.response}"].mean() for m in targets])
        errors = means - np.array([m.value for m in targets])
        history.append({"attempt": attempt, "coded": [float(c) for c in coded], "values": space.values(coded),
                        "simulated_mean": {target_label(m): float(v) for m, v in zip(targets, means)},
                        "error": {target_label(m): float(e) for m, e in zip(targets, errors)},
                        "misfit": float(np.sum((errors / scales) ** 2))})
        done = not np.all(np.isfinite(errors)) or bool(np.all(np.abs(errors) <= tolerances))
        if not done and attempt < stage.refine:
            progress.log(f"{name}: " + ", ".join(f"{target_label(m)} {v:.4g} misses {m.value} by {e:+.3g}"
                                                 for m, v, e in zip(targets, means, errors)))
        return Check(history[-1]["misfit"], errors / scales, done)

    *_, chosen = correct(coded, check, lambda x: np.array([s.gradient(x) for s in surfaces]) / scales[:, None],
                         stage.refine + 1, free, lambda said: progress.log(f"{name}: {said}"))
    best = history[chosen]          # the attempt nearest the measurements
    checked = checked_cases(campaign)
    if checked:             # checked measurements of cases no target has: once, at the chosen attempt
        frames.append(run_at(best["coded"], best["attempt"], checked))
    all_runs = pd.concat(frames, ignore_index=True)
    chosen = calibration(campaign, result, all_runs[all_runs.point == best["attempt"]], np.asarray(best["coded"]),
                         stage, held) | {"refinement": history, "chosen_attempt": best["attempt"]}
    return all_runs, chosen


def checked_cases(campaign) -> list[tuple[str, tuple]]:
    """Cases of the checked measurements (`target: false`, not held out) that no
    calibration target shares: the design never runs them, the verification does, unless
    a loop stage follows (it simulates every case at the calibrated point itself)."""
    if any(s.kind == "loop" for s in campaign.stages):
        return []
    targets = set(measurement_cases(calibration_targets(campaign)))
    checked = [m for m in campaign.measurements if not m.target and not m.held_out]
    return [c for c in measurement_cases(checked) if c not in targets]


def calibration(campaign, result: CampaignResult, runs: pd.DataFrame, coded: np.ndarray, verify,
                held: dict[str, str] | None = None) -> dict:
    """calibration.json: parameters, predicted and simulated responses, errors, solution set."""
    held = held or {}
    sol, space = result.solution, result.space
    coded_of = dict(zip(space.names, (float(c) for c in coded)))
    params = {}
    for n, v in space.values(coded).items():
        entry = {"value": float(v), "coded": coded_of.get(n), "screened_out": n in space.fixed,
                 "convention": campaign.rolling_friction_convention if n.endswith("rolling_friction") else None}
        entry["on_bound"] = on_bound(coded_of.get(n))
        entry["informed"] = n not in held
        if n in held:
            entry |= {"declared": declared_value(campaign, n), "not_informed_why": held[n]}
        params[n] = rolling_conventions(campaign, n, entry)
    checks = []
    for m in campaign.measurements:
        got = runs[(runs.case == case_label(case_of(m))) & (runs.status == "done")]
        col = f"resp_{m.response}"
        vals = got[col].dropna().to_numpy() if col in got else np.array([])
        mean = float(vals.mean()) if len(vals) else None
        sd = float(vals.std(ddof=1)) if len(vals) > 1 else None
        tol = target_tolerance(m, verify) or None
        err = None if mean is None else mean - m.value
        surface = surface_of(result, m) if m.target and not m.held_out else None
        checks.append({
            "test": m.test, "response": m.response, "conditions": m.conditions, "measured": m.value,
            "unit": bench_test(campaign.tests[m.test].template).responses[m.response],
            "measured_std": m.std, "held_out": m.held_out, "target": m.target and not m.held_out,
            "predicted": None if surface is None else float(surface.predict(coded[None, :])[0]),
            "simulated_mean": mean, "simulated_std": sd, "n": int(len(vals)),
            "simulated": [float(v) for v in vals],
            "error": err, "error_percent": None if err is None else 100.0 * err / m.value,
            "tolerance": tol, "met": None if err is None or tol is None else bool(abs(err) <= tol)})
    surfaces = [s for s in (surface_of(result, m) for m in calibration_targets(campaign)) if s is not None]
    surface = surfaces[0] if surfaces else None    # the first target's, as a headline
    predicted = float(surface.predict(coded[None, :])[0]) if surface is not None else None
    interval = [float(b[0]) for b in surface.prediction_interval(coded[None, :])] if surface is not None else None
    return {"campaign": campaign.name, "parameters": params,
            "fixed": fixed_values(campaign), "space": space.describe(),
            "screening": {r.name: r.effects.to_dict("records") for r in result.of(ScreeningResult)
                          if r.effects is not None},
            "ascent": {r.name: r.path.to_dict("records") for r in result.of(AscentResult) if r.path is not None},
            "rolling_friction_convention": campaign.rolling_friction_convention,
            "rule": sol.rule, "rule_description": sol.rule_description,
            "reachable": sol.reachable, "predicted": predicted, "prediction_interval": interval,
            "solution_set": sol.summary(),
            "surface_warnings": [w for s in surfaces for w in s.warnings],
            "verification": checks,
            "verified": all(c["met"] is not False for c in checks if c["target"]),
            "findings": findings(checks, params, sol.misses),
            "met": all(c["met"] for c in checks if c["met"] is not None and not c["held_out"])
            and sol.reachable}


def findings(checks: list[dict], params: dict, misses: dict[str, str]) -> list[dict]:
    """What `met` rests on, each a finding: a target or a checked reading verified outside
    its tolerance (`missed`; either makes met false), a target the solution on the surfaces
    does not reach (`unreachable`, with why: met false), a chosen value on a bound of its
    range (`on_bound`: the range may be too narrow, and the value's interval is cut by it)."""
    out = [{"finding": "missed", "test": c["test"], "response": c["response"], "target": c["target"]}
           for c in checks if c["met"] is False and not c["held_out"]]
    out += [{"finding": "unreachable", "target": label, "reason": why} for label, why in misses.items()]
    out += [{"finding": "on_bound", "parameter": n, "bound": p["on_bound"], "value": p["value"]}
            for n, p in params.items() if p.get("on_bound") and not p["screened_out"] and p.get("informed", True)]
    return out
