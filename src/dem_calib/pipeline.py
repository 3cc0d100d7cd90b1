"""Runs the stages of a campaign: design -> runs -> responses -> surface -> target -> verify.

Data flows one way: a stage reads what earlier stages produced (the Box-Behnken fit
decides the point that `verify` simulates), never the other way. Every run goes through
the run store, so a second invocation reuses every finished run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from .analysis.response_surface import fit_response_surface
from .analysis.target import solve_target, solve_targets
from .schema import (BoxBehnkenStage, Campaign, LoopStage, PlackettBurmanStage,
                     SteepestAscentStage, VerifyStage)
from .doe.box_behnken import box_behnken
from .doe.plackett_burman import plackett_burman, screening_effects
from .doe.steepest_ascent import ascent_path, best_step
from .doe.table import design_table
from .execution.launcher import Launcher
from .execution.local import LocalExecutor
from .loop.stage import close_loop
from .progress import Progress
from .measurements import calibration_targets, case_label, case_of
from .runner import Runner
from .space import FactorSpace

#: seed indices of verification runs start here, apart from design runs
VERIFY_SEED_BASE = 100_000
#: seed indices of screening and ascent runs (Box-Behnken runs count from 0)
SCREENING_SEED_BASE, ASCENT_SEED_BASE = 20_000, 40_000


@dataclass
class CampaignResult:
    """Everything the report writers need."""
    campaign: Campaign
    out: Path
    runs: pd.DataFrame
    surfaces: dict = field(default_factory=dict)      # (stage, test, response) -> ResponseSurface
    solution: object = None                           # TargetSolution of the design stage
    space: FactorSpace | None = None                  # the factor space of `solution`
    screening: dict = field(default_factory=dict)     # stage -> effects table (Pareto order)
    ascent: dict = field(default_factory=dict)        # stage -> path table with mean responses
    loop: dict = field(default_factory=dict)          # loop.json of the loop stage
    calibration: dict = field(default_factory=dict)

    @property
    def failed(self) -> int:
        return int((self.runs["status"] != "done").sum()) if len(self.runs) else 0


def _replicated(table: pd.DataFrame, replicates: int) -> pd.DataFrame:
    return pd.concat([table.assign(replicate=r) for r in range(replicates)], ignore_index=True)


def design_runs(coded: np.ndarray, space: FactorSpace, replicates: int) -> pd.DataFrame:
    """The design's points (standard order, run order, coded and actual), one row per
    seed replicate."""
    table = design_table(coded, space.names, space.lows, space.highs, seed=0)
    table["point"] = table["std_order"]
    return _replicated(table, replicates)


def _target_runs(runs: pd.DataFrame, stage: str, m) -> pd.DataFrame:
    """The stage's finished runs of measurement m's test that report its response."""
    col = f"resp_{m.response}"
    ok = runs[(runs.stage == stage) & (runs.case == case_label(case_of(m))) & (runs.status == "done")]
    return ok[ok[col].notna()] if col in ok else ok.assign(**{col: np.nan}).iloc[0:0]


def target_label(m) -> str:
    """'funnel.height_angle' or 'funnel[plate_radius=0.015].height_angle'."""
    return f"{case_label(case_of(m))}.{m.response}"


def target_scale(m) -> float:
    """What one unit of a target's standardised error is: its measurement std, else 1 %
    of its value (targets in different units must be weighed against each other)."""
    return float(m.std or 0.01 * abs(m.value) or 1.0)


def target_tolerance(m, stage: VerifyStage) -> float:
    """Accepted |error| of a verified target, in its units (0: none stated)."""
    return max(stage.tolerance or 0.0, m.std or 0.0, (stage.tolerance_percent or 0.0) * abs(m.value) / 100)


def fit_stage(runs: pd.DataFrame, campaign: Campaign, stage: str, space: FactorSpace) -> dict:
    """Quadratic surface per measured (case, response) on the stage's finished runs."""
    names = list(space.names)
    surfaces = {}
    for m in calibration_targets(campaign):
        ok = _target_runs(runs, stage, m)
        if len(ok) < 2 * len(names) + 2:
            continue
        coded = ok[[f"{n}_coded" for n in names]].rename(columns=lambda c: c[:-6])
        surfaces[(stage, case_label(case_of(m)), m.response)] = fit_response_surface(
            coded, ok[f"resp_{m.response}"].to_numpy(), model="quadratic", names=names)
    return surfaces


def screen(runner: Runner, campaign: Campaign, result: CampaignResult, name: str,
           stage: PlackettBurmanStage, space: FactorSpace, keep_at_least: int,
           progress: Progress) -> tuple[pd.DataFrame, FactorSpace]:
    """Plackett-Burman runs and the main effects on the first calibrated response. Kept:
    the factors with p < alpha, topped up in Pareto order to `keep_at_least` and cut to
    `max_factors`; the others are held at their centre."""
    k = len(space.names)
    points = design_runs(plackett_burman(k)[:, :k], space, stage.replicates)
    runs = runner.run(name, points, [SCREENING_SEED_BASE + i for i in range(len(points))], space)
    m = calibration_targets(campaign)[0]
    ok = _target_runs(runs, name, m)
    if len(ok) < k + 2:
        progress.log(f"{name}: only {len(ok)} finished runs; keeping every factor")
        return runs, space
    effects = screening_effects(ok[[f"{n}_coded" for n in space.names]].to_numpy(),
                                ok[f"resp_{m.response}"].to_numpy(), space.names)
    n_keep = int((effects.p < stage.alpha).sum())
    n_keep = min(max(n_keep, keep_at_least), stage.max_factors or k, k)
    effects["kept"] = [i < n_keep for i in range(len(effects))]
    effects.attrs |= {"alpha": stage.alpha, "mean": float(ok[f"resp_{m.response}"].mean()),
                      "response": m.response}
    result.screening[name] = effects
    keep = [n for n in space.names if n in set(effects.factor[:n_keep])]
    progress.log(f"{name}: kept {', '.join(keep)}; held at their centre: "
                 + (", ".join(n for n in space.names if n not in keep) or "none"))
    return runs, space.reduced(keep)


def ascend(runner: Runner, campaign: Campaign, result: CampaignResult, name: str,
           stage: SteepestAscentStage, space: FactorSpace, effects: pd.DataFrame,
           progress: Progress) -> tuple[pd.DataFrame, FactorSpace]:
    """Steps along the screening's first-order model toward the measured value (up when
    the design's mean is below it); the step whose mean is nearest it centres the next
    region, `base_step` coded units wide each side. The path stops at physical limits."""
    m = calibration_targets(campaign)[0]
    slopes = effects.set_index("factor")["effect"] / 2.0           # coded coefficients
    direction = 1 if effects.attrs["mean"] < m.value else -1
    path = ascent_path({n: float(slopes[n]) for n in space.names}, stage.base_step, stage.steps, direction)
    valid = [space.inside_limits(p) for p in path]
    path = path[: valid.index(False)] if False in valid else path
    table = pd.DataFrame(path, columns=[f"{n}_coded" for n in space.names]).assign(point=range(len(path)))
    points = _replicated(table, stage.replicates)
    runs = runner.run(name, points, [ASCENT_SEED_BASE + i for i in range(len(points))], space)
    col = f"resp_{m.response}"
    means = _target_runs(runs, name, m).groupby("point")[col].mean().reindex(range(len(path)))
    if means.isna().all():
        progress.log(f"{name}: no step finished; the region stays where it was")
        return runs, space
    best = best_step(path, means.to_numpy(), m.value)
    result.ascent[name] = table.assign(**{n: [space.actual(p)[i] for p in path] for i, n in enumerate(space.names)},
                                       mean=means.to_numpy(), error=means.to_numpy() - m.value,
                                       best=[i == best for i in range(len(path))])
    progress.log(f"{name}: step {best} is nearest {m.value} (mean {means[best]:.3g})"
                 + ("; it is the path's last: the target may lie further" if best == len(path) - 1 else ""))
    return runs, space.recentred(path[best], stage.base_step)


def run_campaign(campaign: Campaign, out: Path, jobs: int | None = None, progress: Progress | None = None,
                 executor=None, run_process=None) -> CampaignResult:
    """Run every stage of `campaign` into `out` and return what the report needs."""
    out = Path(out)
    progress = progress or Progress()
    launcher = Launcher(campaign.engine.executable, campaign.engine.mpi_ranks)
    executor = executor or LocalExecutor(jobs or campaign.engine.jobs)
    runner = Runner(campaign, out, executor, launcher, progress, run_process)
    result = CampaignResult(campaign, out, pd.DataFrame())
    space, frames, effects = FactorSpace.of(campaign), [], None
    for index, stage in enumerate(campaign.stages):
        name = f"{index + 1}-{stage.kind}"
        if isinstance(stage, PlackettBurmanStage):
            later_bb = any(isinstance(s, BoxBehnkenStage) for s in campaign.stages[index:])
            runs, space = screen(runner, campaign, result, name, stage, space,
                                 max(stage.min_factors, 3 if later_bb else 1), progress)
            effects = result.screening.get(name)
        elif isinstance(stage, SteepestAscentStage):
            if effects is None:
                progress.log(f"{name}: the screening found no first-order model; no ascent")
                continue
            runs, space = ascend(runner, campaign, result, name, stage, space, effects, progress)
        elif isinstance(stage, BoxBehnkenStage):
            points = design_runs(box_behnken(len(space.names), stage.centre_points), space, stage.replicates)
            runs = runner.run(name, points, list(range(len(points))), space)
            result.surfaces |= fit_stage(runs, campaign, name, space)
            result.solution, result.space = _solve(result, campaign, name, space, progress), space
        elif result.solution is None:
            progress.log(f"{name}: no fitted design stage before it; nothing to {stage.kind}")
            continue
        elif isinstance(stage, LoopStage):
            runs, result.loop = close_loop(runner, campaign, result, name, stage, progress)
        else:
            runs = verify(runner, campaign, result, name, stage, progress)
        frames.append(runs)
        result.runs = pd.concat(frames, ignore_index=True)
    return result


def _solve(result: CampaignResult, campaign: Campaign, stage: str, space: FactorSpace, progress: Progress):
    """Solve the measured targets on their surfaces: one target by its whole solution set,
    several jointly (least squares in standardised errors, see `target_scale`)."""
    targets = [m for m in calibration_targets(campaign) if _surface_of(result, m, stage) is not None]
    if not targets:
        progress.log(f"{stage}: too few finished runs to fit any measured response")
        return None
    if len(targets) > 1:
        sol = solve_targets({target_label(m): _surface_of(result, m, stage) for m in targets},
                            {target_label(m): m.value for m in targets},
                            scales={target_label(m): target_scale(m) for m in targets})
        progress.log(f"{stage}: {len(targets)} targets solved jointly"
                     + ("" if sol.reachable else " (NOT all within their scale: a compromise)") + "; "
                     + ", ".join(f"{k} {sol.predicted[k]:.4g} for {v:.4g}" for k, v in sol.targets.items()))
        return sol
    m = targets[0]
    sol = solve_target(_surface_of(result, m, stage), m.value)
    actual = space.actual(sol.point)
    if sol.reachable:
        progress.log(f"{stage}: {m.response} = {m.value} is reachable; chosen point "
                     + ", ".join(f"{n}={v:.4g}" for n, v in zip(sol.names, actual)))
    else:
        lo, hi = sol.box_range
        progress.log(f"{stage}: {m.response} = {m.value} is NOT reachable inside the ranges "
                     f"(surface spans {lo:.2f}..{hi:.2f}); verifying the best reachable point; "
                     f"move the ranges: {sol.direction}")
    return sol


def _surface_of(result: CampaignResult, m, stage: str | None = None):
    """The latest surface fitted to measurement m's response (in `stage`), or None."""
    want = (case_label(case_of(m)), m.response)
    return next((s for k, s in reversed(result.surfaces.items())
                 if k[1:] == want and stage in (None, k[0])), None)


def verify(runner: Runner, campaign: Campaign, result: CampaignResult, name: str,
           stage: VerifyStage, progress: Progress) -> pd.DataFrame:
    """Simulate the solution with seed replicates; while a target's mean misses its
    measurement by more than its tolerance, take up to `stage.refine` corrective steps (a
    Gauss-Newton step on the simulator, the surfaces giving the slopes), each verified with
    fresh seeds. The attempt nearest the measurements is the calibration."""
    targets = [m for m in calibration_targets(campaign) if _surface_of(result, m) is not None]
    surfaces, space = [_surface_of(result, m) for m in targets], result.space
    scales = np.array([target_scale(m) for m in targets])
    tolerances = np.array([target_tolerance(m, stage) for m in targets])
    coded = np.asarray(result.solution.point, dtype=float)
    frames, history = [], []
    for attempt in range(stage.refine + 1):
        seeds = [VERIFY_SEED_BASE + 1000 * attempt + r for r in range(stage.replicates)]
        point = pd.DataFrame([{f"{n}_coded": float(c) for n, c in zip(space.names, coded)} | {"point": attempt}])
        runs = runner.run(name, _replicated(point, stage.replicates), seeds, space)
        frames.append(runs)
        means = np.array([_target_runs(runs, name, m)[f"resp_{m.response}"].mean() for m in targets])
        errors = means - np.array([m.value for m in targets])
        history.append({"attempt": attempt, "coded": [float(c) for c in coded], "values": space.values(coded),
                        "simulated_mean": {target_label(m): float(v) for m, v in zip(targets, means)},
                        "error": {target_label(m): float(e) for m, e in zip(targets, errors)},
                        "misfit": float(np.sum((errors / scales) ** 2))})
        if not np.all(np.isfinite(errors)) or np.all(np.abs(errors) <= tolerances) or attempt == stage.refine:
            break
        jacobian = np.array([s.gradient(coded) for s in surfaces]) / scales[:, None]
        if not np.any(jacobian):
            break
        coded = np.clip(coded - np.linalg.lstsq(jacobian, errors / scales, rcond=None)[0], -1.0, 1.0)
        progress.log(f"{name}: " + ", ".join(f"{target_label(m)} {v:.4g} misses {m.value} by {e:+.3g}"
                                             for m, v, e in zip(targets, means, errors))
                     + f"; corrective step {attempt + 1} to coded {np.round(coded, 3).tolist()}")
    all_runs = pd.concat(frames, ignore_index=True)
    # seed noise can make a corrective step worse: the attempt nearest the measurements wins
    best = min(history, key=lambda h: h["misfit"] if np.isfinite(h["misfit"]) else np.inf)
    result.calibration = calibration(campaign, result, all_runs[all_runs.point == best["attempt"]],
                                     np.asarray(best["coded"]), stage) | {"refinement": history,
                                                                          "chosen_attempt": best["attempt"]}
    return all_runs


def calibration(campaign: Campaign, result: CampaignResult, runs: pd.DataFrame, coded: np.ndarray,
                verify: VerifyStage) -> dict:
    """calibration.json: parameters, predicted and simulated responses, errors, solution set."""
    sol, space = result.solution, result.space
    coded_of = dict(zip(space.names, (float(c) for c in coded)))
    params = {}
    for n, v in space.values(coded).items():
        pair = n.rpartition(".")[0]
        entry = {"value": float(v), "coded": coded_of.get(n), "screened_out": n in space.fixed,
                 "convention": campaign.rolling_friction_convention if n.endswith("rolling_friction") else None}
        if n.endswith("rolling_friction"):
            entry["value_liggghts"] = campaign.to_liggghts_rolling(pair, float(v))
        params[n] = entry
    checks = []
    for m in campaign.measurements:
        got = runs[(runs.case == case_label(case_of(m))) & (runs.status == "done")]
        col = f"resp_{m.response}"
        vals = got[col].dropna().to_numpy() if col in got else np.array([])
        mean = float(vals.mean()) if len(vals) else None
        sd = float(vals.std(ddof=1)) if len(vals) > 1 else None
        tol = target_tolerance(m, verify) or None
        err = None if mean is None else mean - m.value
        surface = _surface_of(result, m) if m.target and not m.held_out else None
        checks.append({
            "test": m.test, "response": m.response, "conditions": m.conditions, "measured": m.value,
            "measured_std": m.std, "held_out": m.held_out, "target": m.target and not m.held_out,
            "predicted": None if surface is None else float(surface.predict(coded[None, :])[0]),
            "simulated_mean": mean, "simulated_std": sd, "n": int(len(vals)),
            "simulated": [float(v) for v in vals],
            "error": err, "error_percent": None if err is None else 100.0 * err / m.value,
            "tolerance": tol, "met": None if err is None or tol is None else bool(abs(err) <= tol)})
    surfaces = [s for s in (_surface_of(result, m) for m in calibration_targets(campaign)) if s is not None]
    surface = surfaces[0] if surfaces else None    # the first target's, as a headline
    predicted = float(surface.predict(coded[None, :])[0]) if surface is not None else None
    interval = [float(b[0]) for b in surface.prediction_interval(coded[None, :])] if surface is not None else None
    return {"campaign": campaign.name, "parameters": params,
            "fixed": campaign.pair_values(), "space": space.describe(),
            "screening": {k: t.to_dict("records") for k, t in result.screening.items()},
            "ascent": {k: t.to_dict("records") for k, t in result.ascent.items()},
            "rolling_friction_convention": campaign.rolling_friction_convention,
            "rule": sol.rule, "rule_description": sol.rule_description,
            "reachable": sol.reachable, "predicted": predicted, "prediction_interval": interval,
            "solution_set": sol.summary(),
            "surface_warnings": [w for s in surfaces for w in s.warnings],
            "verification": checks,
            "met": all(c["met"] for c in checks if c["met"] is not None and not c["held_out"])
            and sol.reachable}
