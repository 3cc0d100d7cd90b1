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
from .analysis.target import solve_target
from .config import BoxBehnkenStage, Campaign, VerifyStage
from .decks.build import build_run
from .doe.box_behnken import box_behnken
from .doe.coding import to_actual
from .doe.table import design_table
from .execution.launcher import Launcher
from .execution.local import LocalExecutor
from .progress import Progress

#: seed indices of verification runs start here, apart from design runs
VERIFY_SEED_BASE = 100_000


@dataclass
class CampaignResult:
    """Everything the report writers need."""
    campaign: Campaign
    out: Path
    runs: pd.DataFrame
    surfaces: dict = field(default_factory=dict)      # (stage, test, response) -> ResponseSurface
    solution: object = None                           # TargetSolution of the design stage
    calibration: dict = field(default_factory=dict)

    @property
    def failed(self) -> int:
        return int((self.runs["status"] != "done").sum()) if len(self.runs) else 0


def factor_names(campaign: Campaign) -> list[str]:
    return list(campaign.parameters)


def bounds(campaign: Campaign) -> tuple[np.ndarray, np.ndarray]:
    rngs = list(campaign.parameters.values())
    return np.array([r.low for r in rngs]), np.array([r.high for r in rngs])


def calibration_targets(campaign: Campaign) -> list:
    """The measurements a calibration fits (held-out ones only validate)."""
    return [m for m in campaign.measurements if not m.held_out]


class Runner:
    """Turns parameter points into finished run rows through the store and an executor."""

    def __init__(self, campaign: Campaign, out: Path, executor, launcher: Launcher,
                 progress: Progress, run_process=None):
        self.campaign, self.out, self.executor = campaign, Path(out), executor
        self.launcher, self.progress, self.run_process = launcher, progress, run_process
        self.version = launcher.version if run_process is None else "fake"

    def run(self, stage: str, points: pd.DataFrame, seed_indices: list[int]) -> pd.DataFrame:
        """Run every measured test at every row of `points` (factor columns, actual units
        and `<name>_coded`), with the given seed index per row; return one row per run."""
        names = factor_names(self.campaign)
        tests = sorted({m.test for m in calibration_targets(self.campaign)})
        specs, rows = [], {}
        for (i, point), seed_index in zip(points.iterrows(), seed_indices):
            values = {n: float(point[n]) for n in names}
            for test in tests:
                spec = build_run(self.campaign, test, values, seed_index, self.version,
                                 labels={"stage": stage})
                specs.append(spec)
                base = {"stage": stage, "point": int(point.get("point", i)),
                        "replicate": int(point.get("replicate", 0)), "seed": spec.seed, "test": test}
                base |= {n: values[n] for n in names} | {f"{n}_coded": float(point[f"{n}_coded"]) for n in names}
                rows.setdefault(spec.key, []).append(base)
        out = []
        with self.progress.stage(stage, len(specs)) as advance:
            for spec, record in self.executor.map(specs, self.out, self.launcher,
                                                  self.campaign.engine.timeout_s, self.run_process):
                advance(_describe(spec, record))
                for base in rows[spec.key]:
                    out.append(base | {f"resp_{k}": v for k, v in record["responses"].items()}
                               | {"status": record["state"], "failure": record.get("kind"),
                                  "reason": record.get("reason"), "wall_s": record.get("wall_s"),
                                  "key": spec.key, "reused": record.get("reused", False)})
        keys = ["stage", "point", "replicate", "test"]
        # completion order varies between invocations; the fit must not
        return pd.DataFrame(out).drop_duplicates(subset=keys).sort_values(keys, ignore_index=True)


def _describe(spec, record) -> str:
    resp = record.get("responses", {})
    what = ", ".join(f"{k}={v:.3g}" for k, v in list(resp.items())[:2]) if resp else record.get("reason")
    again = " (reused)" if record.get("reused") else ""
    return f"{spec.test} {spec.key} {record['state']}{again}: {what}"


def box_behnken_runs(campaign: Campaign, stage: BoxBehnkenStage) -> tuple[pd.DataFrame, list[int]]:
    """The design's points (standard order, run order, coded and actual), one row per
    seed replicate, and the seed index of every row (all distinct: pure error is real)."""
    names = factor_names(campaign)
    lows, highs = bounds(campaign)
    coded = box_behnken(len(names), stage.centre_points)
    table = design_table(coded, names, lows, highs, seed=0)
    table["point"] = table["std_order"]
    reps = pd.concat([table.assign(replicate=r) for r in range(stage.replicates)], ignore_index=True)
    return reps, list(range(len(reps)))


def fit_stage(runs: pd.DataFrame, campaign: Campaign, stage: str) -> dict:
    """Quadratic surface per measured (test, response) on the stage's finished runs."""
    names = factor_names(campaign)
    surfaces = {}
    for m in calibration_targets(campaign):
        col = f"resp_{m.response}"
        ok = runs[(runs.stage == stage) & (runs.test == m.test) & (runs.status == "done")]
        if col not in ok or len(ok) < 2 * len(names) + 2:
            continue
        coded = ok[[f"{n}_coded" for n in names]].rename(columns=lambda c: c[:-6])
        surfaces[(stage, m.test, m.response)] = fit_response_surface(coded, ok[col].to_numpy(),
                                                                     model="quadratic", names=names)
    return surfaces


def run_campaign(campaign: Campaign, out: Path, jobs: int | None = None, progress: Progress | None = None,
                 executor=None, run_process=None) -> CampaignResult:
    """Run every stage of `campaign` into `out` and return what the report needs."""
    out = Path(out)
    progress = progress or Progress()
    launcher = Launcher(campaign.engine.executable, campaign.engine.mpi_ranks)
    executor = executor or LocalExecutor(jobs or campaign.engine.jobs)
    runner = Runner(campaign, out, executor, launcher, progress, run_process)
    result = CampaignResult(campaign, out, pd.DataFrame())
    frames = []
    for index, stage in enumerate(campaign.stages):
        name = f"{index + 1}-{stage.kind}"
        if isinstance(stage, BoxBehnkenStage):
            points, seeds = box_behnken_runs(campaign, stage)
            frames.append(runner.run(name, points, seeds))
            result.runs = pd.concat(frames, ignore_index=True)
            result.surfaces |= fit_stage(result.runs, campaign, name)
            result.solution = _solve(result, campaign, name, progress)
        elif isinstance(stage, VerifyStage):
            if result.solution is None:
                progress.log(f"{name}: no fitted design stage before it; nothing to verify")
                continue
            frames.append(verify(runner, campaign, result, name, stage, progress))
            result.runs = pd.concat(frames, ignore_index=True)
    result.runs = pd.concat(frames, ignore_index=True) if frames else result.runs
    return result


def _solve(result: CampaignResult, campaign: Campaign, stage: str, progress: Progress):
    """Solve the (single) measured target on its surface; several targets come later."""
    targets = calibration_targets(campaign)
    m = targets[0]
    surface = result.surfaces.get((stage, m.test, m.response))
    if surface is None:
        progress.log(f"{stage}: too few finished runs to fit {m.test}.{m.response}")
        return None
    sol = solve_target(surface, m.value)
    actual = actual_values(campaign, sol.point)
    if sol.reachable:
        progress.log(f"{stage}: {m.response} = {m.value} is reachable; chosen point "
                     + ", ".join(f"{n}={v:.4g}" for n, v in zip(sol.names, actual)))
    else:
        lo, hi = sol.box_range
        progress.log(f"{stage}: {m.response} = {m.value} is NOT reachable inside the ranges "
                     f"(surface spans {lo:.2f}..{hi:.2f}); verifying the best reachable point; "
                     f"move the ranges: {sol.direction}")
    return sol


def actual_values(campaign: Campaign, coded: np.ndarray) -> np.ndarray:
    """A coded point in actual units, to 6 significant digits (so that a resumed campaign
    renders the very same decks)."""
    lows, highs = bounds(campaign)
    actual = to_actual(np.asarray(coded)[None, :], lows, highs)[0]
    return np.array([float(f"{v:.6g}") for v in actual])


def _points(campaign: Campaign, coded: np.ndarray, attempt: int, replicates: int) -> pd.DataFrame:
    names = factor_names(campaign)
    row = dict(zip(names, actual_values(campaign, coded))) | {f"{n}_coded": float(c) for n, c in zip(names, coded)}
    return pd.DataFrame([row | {"point": attempt, "replicate": r} for r in range(replicates)])


def verify(runner: Runner, campaign: Campaign, result: CampaignResult, name: str,
           stage: VerifyStage, progress: Progress) -> pd.DataFrame:
    """Simulate the solution with seed replicates; while the mean misses the measurement
    by more than the tolerance, take up to `stage.refine` corrective steps along the
    surface's gradient (a Newton step on the simulator, the surface giving the slope),
    each verified with fresh seeds. The last attempt is the calibration."""
    m = calibration_targets(campaign)[0]
    surface = result.surfaces[next(k for k in result.surfaces if k[1:] == (m.test, m.response))]
    coded = np.asarray(result.solution.point, dtype=float)
    frames, history = [], []
    for attempt in range(stage.refine + 1):
        seeds = [VERIFY_SEED_BASE + 1000 * attempt + r for r in range(stage.replicates)]
        runs = runner.run(name, _points(campaign, coded, attempt, stage.replicates), seeds)
        frames.append(runs)
        col = f"resp_{m.response}"
        got = runs[(runs.test == m.test) & (runs.status == "done")]
        mean = float(got[col].mean()) if col in got and len(got) else float("nan")
        error = mean - m.value
        history.append({"attempt": attempt, "coded": [float(c) for c in coded],
                        "values": dict(zip(factor_names(campaign), actual_values(campaign, coded).tolist())),
                        "simulated_mean": mean, "error": error})
        tol = max(stage.tolerance or 0.0, m.std or 0.0)
        if not np.isfinite(error) or abs(error) <= tol or attempt == stage.refine:
            break
        g = surface.gradient(coded)
        if not np.any(g):
            break
        coded = np.clip(coded - error * g / float(g @ g), -1.0, 1.0)
        progress.log(f"{name}: mean {mean:.2f} misses {m.value} by {error:+.2f}; "
                     f"corrective step {attempt + 1} to coded {np.round(coded, 3).tolist()}")
    all_runs = pd.concat(frames, ignore_index=True)
    result.calibration = calibration(campaign, result, all_runs[all_runs.point == history[-1]["attempt"]],
                                     coded, stage) | {"refinement": history}
    return all_runs


def calibration(campaign: Campaign, result: CampaignResult, runs: pd.DataFrame, coded: np.ndarray,
                verify: VerifyStage) -> dict:
    """calibration.json: parameters, predicted and simulated responses, errors, solution set."""
    sol = result.solution
    names = factor_names(campaign)
    actual = actual_values(campaign, coded)
    params = {}
    for n, v in zip(names, actual):
        pair = n.rpartition(".")[0]
        entry = {"value": float(v), "coded": float(coded[names.index(n)]),
                 "convention": campaign.rolling_friction_convention if n.endswith("rolling_friction") else None}
        if n.endswith("rolling_friction"):
            entry["value_liggghts"] = campaign.to_liggghts_rolling(pair, float(v))
        params[n] = entry
    checks = []
    for m in campaign.measurements:
        got = runs[(runs.test == m.test) & (runs.status == "done")]
        col = f"resp_{m.response}"
        vals = got[col].dropna().to_numpy() if col in got else np.array([])
        mean = float(vals.mean()) if len(vals) else None
        sd = float(vals.std(ddof=1)) if len(vals) > 1 else None
        tol = max(verify.tolerance or 0.0, m.std or 0.0) or None
        err = None if mean is None else mean - m.value
        checks.append({
            "test": m.test, "response": m.response, "measured": m.value, "measured_std": m.std,
            "held_out": m.held_out, "simulated_mean": mean, "simulated_std": sd, "n": int(len(vals)),
            "simulated": [float(v) for v in vals],
            "error": err, "error_percent": None if err is None else 100.0 * err / m.value,
            "tolerance": tol, "met": None if err is None or tol is None else bool(abs(err) <= tol)})
    first = calibration_targets(campaign)[0]
    surface = next((s for k, s in result.surfaces.items() if k[1:] == (first.test, first.response)), None)
    predicted = float(surface.predict(coded[None, :])[0]) if surface is not None else None
    interval = [float(b[0]) for b in surface.prediction_interval(coded[None, :])] if surface is not None else None
    return {"campaign": campaign.name, "parameters": params,
            "fixed": campaign.pair_values(),
            "rolling_friction_convention": campaign.rolling_friction_convention,
            "rule": sol.rule, "rule_description": sol.rule_description,
            "reachable": sol.reachable, "predicted": predicted, "prediction_interval": interval,
            "solution_set": {"extent_coded": sol.extent, "unidentified": sol.unidentified,
                             "gradient_coded": [float(g) for g in sol.gradient],
                             "samples": len(sol.samples), "direction_if_unreachable": sol.direction,
                             "surface_range": list(sol.box_range)},
            "surface_warnings": surface.warnings if surface is not None else [],
            "verification": checks,
            "met": all(c["met"] for c in checks if c["met"] is not None and not c["held_out"])
            and sol.reachable}
