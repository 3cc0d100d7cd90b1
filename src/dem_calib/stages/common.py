"""What the design stages share: design tables with seed replicates, the runs of a
target, target labels, scales and tolerances, the stage's surfaces (a deterministic reading's
Gaussian process where its polynomial does not fit) and their solution."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.gaussian_process import fit_gaussian_process
from ..analysis.response_surface import fit_response_surface, mark_deterministic
from ..analysis.target import solve_target, solve_targets
from ..benchtests import bench_test
from ..doe.table import design_table
from ..measurements import calibration_targets, case_label, case_of, target_scale
from ..space import FactorSpace


def replicated(table: pd.DataFrame, replicates: int) -> pd.DataFrame:
    return pd.concat([table.assign(replicate=r) for r in range(replicates)], ignore_index=True)


def design_runs(coded: np.ndarray, space: FactorSpace, replicates: int) -> pd.DataFrame:
    """The design's points (standard order, run order, coded and actual), one row per
    seed replicate."""
    table = design_table(coded, space.names, space.lows, space.highs, seed=0)
    table["point"] = table["std_order"]
    return replicated(table, replicates)


def target_runs(runs: pd.DataFrame, stage: str, m) -> pd.DataFrame:
    """The stage's finished runs of measurement m's test that report its response."""
    col = f"resp_{m.response}"
    ok = runs[(runs.stage == stage) & (runs.case == case_label(case_of(m))) & (runs.status == "done")]
    return ok[ok[col].notna()] if col in ok else ok.assign(**{col: np.nan}).iloc[0:0]


def target_label(m) -> str:
    """'funnel.height_angle' or 'funnel[plate_radius=0.015].height_angle'."""
    return f"{case_label(case_of(m))}.{m.response}"


def target_tolerance(m, stage) -> float:
    """Accepted |error| of a verified reading, in its units: the measurement's own
    tolerance (absolute, or in percent of its value), else the stage's; never under the
    measurement's std, and with nothing stated its scale (`target_scale`: the std, else 1 %
    of its value)."""
    def stated(x) -> float:
        return max(x.tolerance or 0.0, (x.tolerance_percent or 0.0) * abs(m.value) / 100)
    return max(stated(m) or stated(stage), target_scale(m))


def fit_stage(runs: pd.DataFrame, campaign, stage: str, space: FactorSpace, model: str = "quadratic") -> dict:
    """Quadratic (or `model`) surface per measured (case, response) on the stage's finished
    runs; a ValueError when the runs cannot estimate its terms."""
    names = list(space.names)
    surfaces = {}
    for m in calibration_targets(campaign):
        ok = target_runs(runs, stage, m)
        if len(ok) < 2 * len(names) + 2:
            continue
        coded = ok[[f"{n}_coded" for n in names]].rename(columns=lambda c: c[:-6])
        surface = fit_response_surface(coded, ok[f"resp_{m.response}"].to_numpy(), model=model, names=names)
        if bench_test(campaign.tests[m.test].template).deterministic:
            mark_deterministic(surface, m.test)
        surfaces[(stage, case_label(case_of(m)), m.response)] = surface
    return surfaces


def interpolate_deterministic(surfaces: dict, runs: pd.DataFrame, campaign, stage: str, space: FactorSpace,
                              progress) -> tuple[dict, dict]:
    """(surfaces to solve on, polynomials kept for their ANOVA): a deterministic reading
    (every seed the same run) whose polynomial misses its own runs by more than the
    reading's scale is solved on a Gaussian process of the same runs, which interpolates
    them; a quadratic's bias would otherwise be solved for as if it were the reading."""
    out, polynomials = dict(surfaces), {}
    for m in calibration_targets(campaign):
        key = (stage, case_label(case_of(m)), m.response)
        poly = surfaces.get(key)
        if poly is None or not bench_test(campaign.tests[m.test].template).deterministic \
                or poly.std_dev <= target_scale(m):
            continue
        cols = [f"{n}_coded" for n in space.names]
        ok = target_runs(runs, stage, m).groupby(cols, as_index=False)[f"resp_{m.response}"].mean()  # seeds: one run
        said = (f"{m.test} is deterministic (every seed gives the same run) and the {poly.model} surface of "
                f"{target_label(m)} misses its own runs by {poly.std_dev:.3g} (residual sd), more than the "
                f"reading's scale {target_scale(m):.3g}: solved on a Gaussian process of the same runs, which "
                "passes through them")
        out[key] = fit_gaussian_process(ok[cols].to_numpy(),
                                        ok[f"resp_{m.response}"].to_numpy(), list(space.names), deterministic=True)
        out[key].warnings.append(said)
        polynomials[key] = poly
        progress.log(f"{stage}: {said}")
    return out, polynomials


def solve(surfaces: dict, campaign, stage: str, space: FactorSpace, progress):
    """Solve the measured targets on their surfaces: one target by its whole solution set,
    several jointly (least squares in standardised errors, see `target_scale`)."""
    targets = [m for m in calibration_targets(campaign) if _latest(surfaces, m, stage) is not None]
    if not targets:
        progress.log(f"{stage}: too few finished runs to fit any measured response")
        return None
    if len(targets) > 1:
        sol = solve_targets({target_label(m): _latest(surfaces, m, stage) for m in targets},
                            {target_label(m): m.value for m in targets},
                            scales={target_label(m): target_scale(m) for m in targets})
        progress.log(f"{stage}: {len(targets)} targets solved jointly"
                     + ("" if sol.reachable else " (NOT all within their scale: a compromise)") + "; "
                     + ", ".join(f"{k} {sol.predicted[k]:.4g} for {v:.4g}" for k, v in sol.targets.items()))
        return sol
    m = targets[0]
    sol = solve_target(_latest(surfaces, m, stage), m.value, label=target_label(m))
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


def surface_of(result, m, stage: str | None = None):
    """The latest surface fitted to measurement m's response (in `stage`), or None."""
    return _latest(result.surfaces, m, stage)


def _latest(surfaces: dict, m, stage: str | None = None):
    want = (case_label(case_of(m)), m.response)
    return next((s for k, s in reversed(surfaces.items()) if k[1:] == want and stage in (None, k[0])), None)
