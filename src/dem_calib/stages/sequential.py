"""Sequential design: each batch of runs placed where it teaches most about the joint
solution of the measurements, on Gaussian-process surrogates that carry the seed noise
(`analysis.acquisition` has the maths).

The stage starts from every matching finished run already in the store (warm start: the
same test, settings, pair values and held parameters, whatever campaign or stage ran
it; the keys taken are recorded in `<stage>_warm_start.json` so a resumed stage starts
from the same runs) and a small Latin hypercube. Then, batch by batch:

1. fit one surrogate per measurement to every run so far;
2. the point most likely to verify (mean of `replicates` new runs within tolerance of
   every measurement) is the candidate solution; once that probability reaches
   `confidence` times the most the seed noise allows (the probability at a point the
   surrogates knew exactly), the surrogates no longer limit it and the noise does: it is
   replicated with verification seeds (a `verify` stage after this one finds those runs
   done); a candidate whose verification runs miss is dropped for the next best;
3. otherwise the batch goes where the plausibility-weighted surrogate variance is
   largest (runs where the family is and the surrogates are unsure);
4. stop when the candidate is verified and the 95 % intervals stopped shrinking, or at
   the budget. Shrinking is judged across the batches that explore (the start, then each
   batch placed by the surrogates): replicates at one point cannot narrow the intervals,
   so a batch of them leaves the verdict as it was, and a verified point is followed by
   at least one batch that explores.

Every decision depends only on finished runs and fixed seeds, so a killed stage resumes
by replaying them from the store and proposes the same next points.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
import pandas as pd
from pydantic import Field

from ..analysis import acquisition as seq
from ..analysis.gaussian_process import fit_gaussian_process
from ..analysis.identification import measurement_se
from ..benchtests import response_unit
from ..execution.build import build_run
from ..doe.latin_hypercube import latin_hypercube
from ..execution.store import RunStore, read_json, write_json
from ..materials import seed_index
from ..measurements import calibration_targets, case_label, case_of, measurement_cases
from ..numbers import fmt_interval, fmt_pm, missing
from ..report.layout import Sheet
from ..report.pages import short
from ..report.sequence_plot import sequence_plot
from .base import CampaignResult, DesignResult, Stage, StageConfig
from .common import fit_stage, solve, target_label, target_scale, target_tolerance
from .verify import VERIFY_SEED_BASE

#: seed indices of the stage's exploring runs
SEQUENTIAL_SEED_BASE = 60_000
#: fewest finished runs of a measurement to fit its surrogate
MIN_RUNS = 3


@dataclass(frozen=True)
class SequentialResult(DesignResult):
    history: pd.DataFrame | None = None    # one row per batch: what was run and why
    warm_start: int = 0                    # finished runs taken from the store

    def files(self):
        return super().files() | ({f"sequence_{self.name}.csv": self.history} if self.history is not None else {})

    def pages(self, book, result):
        """Its batches (what ran, why, what the surrogates said at the point most likely to
        verify, the 95 % intervals) and the figure of the run sequence, then its surfaces."""
        if self.history is not None:
            self._sequence_pages(book, result)
        super().pages(book, result)

    def _sequence_pages(self, book, result) -> None:
        campaign, stage, history, space = result.campaign, self.name, self.history, self.space
        config = next(s for i, s in enumerate(campaign.stages) if f"{i + 1}-{s.kind}" == stage)
        targets = [(target_label(m), f"resp_{m.response}", m.value, target_tolerance(m, config),
                    response_unit(campaign, m.test, m.response)) for m in calibration_targets(campaign)]
        sheet = Sheet(book, f"Sequential design {stage}: the run sequence", f"sequence_{stage}")
        for _, h in history.iterrows():
            sheet.para(f"batch {h['batch']}: {h['action']}, {h['runs']} runs so far: {h['why']}", size=7.5,
                       bullet="-")
            said = ", ".join(f"{label.rpartition('.')[2]} {fmt_pm(h[f'{label}.mean'], h[f'{label}.sd'], unit, True)}"
                             for label, _, _, _, unit in targets
                             if f"{label}.mean" in h and not missing(h[f"{label}.mean"]))
            if said:
                sheet.para(f"then at the candidate: {said} (surrogate sd), probability to verify "
                           f"{h['p_verify']:.2f}{', verified' if h['verified'] else ''}; 95 %: " + "; ".join(
                               f"{short(n)} {fmt_interval((h[n + '.low'], h[n + '.high']))}" for n in space.names),
                           size=7, indent=0.03)
            if isinstance(h.get("stop"), str):
                sheet.para(f"stopped: {h['stop']}", size=7.5, indent=0.03)
        sheet.close()
        runs = result.runs[result.runs.stage.str.split(" retry").str[0] == stage]
        book.save(sequence_plot(history, runs, targets, list(space.names), space.lows, space.highs),
                  f"sequence_{stage}")


class SequentialStage(StageConfig):
    """Sequential design on Gaussian-process surrogates that carry the seed noise: a small
    Latin hypercube (after every matching finished run already in the output folder's
    store), then batches of `jobs` runs each placed where the surrogates are most unsure
    of the measurements' joint solution; the point most likely to verify is replicated
    once the surrogates, not the noise, stop limiting it. Stops when that point is
    verified and the parameter intervals no longer shrink, or at `budget` runs."""
    kind: Literal["sequential"]
    solves: ClassVar[bool] = True
    gives_point: ClassVar[bool] = True
    example: ClassVar[dict] = {"budget": 10}
    initial: int | None = Field(default=None, ge=2, description="Latin-hypercube runs to start from "
                                "(default 2 per active factor, fewer when the store already has runs)")
    budget: int = Field(default=30, ge=2, description="most runs the stage makes, replicates included")
    replicates: int = Field(default=3, ge=1, description="runs at the chosen point that verify it")
    tolerance: float | None = Field(default=None, gt=0, description="accepted |error| in the response's "
                                    "units; the measurement's std if larger")
    tolerance_percent: float | None = Field(default=None, gt=0, le=100,
                                            description="accepted |error| in percent of the measured value")
    confidence: float = Field(default=0.8, gt=0, lt=1, description="verification probability at which "
                              "the chosen point is replicated rather than the surrogates improved")
    shrink: float = Field(default=0.1, gt=0, lt=1, description="the intervals still shrink while a width "
                          "falls by more than this fraction from one batch to the next")
    warm_start: bool = Field(default=True, description="start from matching finished runs in the store")
    seed: int = Field(default=0, ge=0, description="seed of the Latin hypercube and the candidate points")

    def check(self, earlier, n_parameters, active):
        if self.initial is not None and self.initial > self.budget:
            raise ValueError(f"initial ({self.initial}) is more than the budget ({self.budget})")
        return active


class Sequential(Stage):
    Config = SequentialStage
    design_replicates = 1      # its `replicates` are the chosen point's verification runs

    def initial_design(self, space, warm_points: int = 0) -> np.ndarray:
        k = len(space.names)
        # 2k points (at least the surrogate's MIN_RUNS), the store's counted: none new when it
        # has them all, else never under 2
        n = self.config.initial if self.config.initial is not None else max(2 * k, MIN_RUNS) - warm_points
        n = max(n, 2) if n > 0 else 0
        return latin_hypercube(k, n, self.config.seed) if n > 0 else np.zeros((0, k))

    def preview(self, space):
        coded = self.initial_design(space)
        return coded, (f"sequential (then batches placed by Gaussian-process surrogates, at most "
                       f"{self.config.budget} runs in all): its start, a {len(coded)}-point Latin hypercube")

    def run(self, runner, before: CampaignResult) -> SequentialResult:
        return _Sequence(self, runner, before.space_now).run()


class _Sequence:
    """The state of one sequential stage while it runs."""

    def __init__(self, stage: Sequential, runner, space):
        self.stage, self.cfg, self.runner, self.space = stage, stage.config, runner, space
        self.name, self.campaign, self.progress = stage.name, runner.campaign, runner.progress
        self.targets = calibration_targets(self.campaign)
        self.labels = [target_label(m) for m in self.targets]
        self.measured = {target_label(m): (m.value, measurement_se((m.value, m.std, m.n))) for m in self.targets}
        self.tolerance = {target_label(m): target_tolerance(m, self.cfg) for m in self.targets}
        self.scale = {target_label(m): target_scale(m) for m in self.targets}
        self.cases = measurement_cases(self.targets)
        self.batch = max(1, self.campaign.engine.jobs // len(self.cases))
        self.cols = [f"{n}_coded" for n in space.names]
        self.frames, self.history, self.proposed = [], [], 0

    # -- runs ---------------------------------------------------------------------------
    def _run(self, coded: np.ndarray, seeds: list[int], points: list[int], replicates: list[int]):
        table = pd.DataFrame(coded, columns=self.cols).assign(point=points, replicate=replicates)
        self.frames.append(self.runner.run(self.name, table, seeds, self.space))

    def explore(self, coded: np.ndarray):
        n = len(coded)
        ids = list(range(self.proposed, self.proposed + n))
        self._run(coded, [SEQUENTIAL_SEED_BASE + i for i in ids], ids, [0] * n)
        self.proposed += n

    @property
    def runs(self) -> pd.DataFrame:
        return pd.concat(self.frames, ignore_index=True) if self.frames else pd.DataFrame()

    def used(self) -> int:
        runs = self.runs
        return int(runs["key"].nunique()) if len(runs) else 0

    # -- surrogates ---------------------------------------------------------------------
    def data(self) -> pd.DataFrame:
        frames = [f for f in (self.warm, self.runs) if len(f)]
        runs = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
        return runs[runs.status == "done"] if len(runs) else runs

    def surrogates(self, data: pd.DataFrame) -> dict:
        out = {}
        for m, label in zip(self.targets, self.labels):
            col = f"resp_{m.response}"
            rows = data[(data.case == case_label(case_of(m)))] if len(data) else data
            rows = rows[rows[col].notna()] if col in rows else rows.iloc[0:0]
            if len(rows) >= MIN_RUNS:
                out[label] = fit_gaussian_process(rows[self.cols].to_numpy(), rows[col].to_numpy(),
                                                  self.space.names, seed=self.cfg.seed)
        return out

    def at(self, coded) -> tuple[int, dict]:
        """The verification runs of this stage at a coded point (replicate >= 1, the seeds
        a verify stage uses): (count, mean per measurement)."""
        runs = self.runs
        if not len(runs):
            return 0, {}
        here = runs[np.all(np.isclose(runs[self.cols].to_numpy(), coded, atol=1e-9), axis=1)
                    & (runs.status == "done") & (runs.replicate >= 1)]
        means, counts = {}, []
        for m, label in zip(self.targets, self.labels):
            vals = here[here.case == case_label(case_of(m))].get(f"resp_{m.response}", pd.Series(dtype=float)).dropna()
            counts.append(len(vals))
            if len(vals):
                means[label] = float(vals.mean())
        return min(counts), means

    def verified(self, coded) -> bool:
        n, means = self.at(coded)
        return n >= self.cfg.replicates and len(means) == len(self.labels) and all(
            abs(means[label] - self.measured[label][0]) <= self.tolerance[label] for label in self.labels)

    # -- the sequence -------------------------------------------------------------------
    def run(self) -> SequentialResult:
        self.warm = warm_runs(self.runner, self.space, self.name, self.cases) if self.cfg.warm_start else pd.DataFrame()
        if len(self.warm):
            self.progress.log(f"{self.name}: starting from {len(self.warm)} finished runs in the store")
        warm_points = len(self.warm.drop_duplicates(self.cols)) if len(self.warm) else 0
        start = self.stage.initial_design(self.space, warm_points)
        if len(start):
            self.explore(start)
        self.record("start", (f"{len(start)}-point Latin hypercube" if len(start) else "no new runs")
                    + (f" after {len(self.warm)} runs from the store" if len(self.warm) else ""))
        k = len(self.space.names)
        cand = seq.candidates(k, self.cfg.seed)
        chosen, abandoned, widths, shrinking, stop = None, [], None, True, None
        while stop is None:
            data = self.data()
            surrogates = self.surrogates(data)
            if len(surrogates) < len(self.labels):
                stop = "too few finished runs to fit a surrogate of every measurement"
                break
            w = seq.weights(seq.log_plausibility(surrogates, self.measured, cand))
            lo, hi = seq.intervals(cand, w, self.space.lows, self.space.highs)
            points = np.unique(np.vstack([cand, data[self.cols].to_numpy()]), axis=0)
            # what the noise alone allows: the probability that r runs at the right point verify
            limit = seq.noise_limit(surrogates, self.tolerance, self.cfg.replicates)
            if chosen is not None:            # kept while its verification runs go on and look good
                n, _ = self.at(chosen)
                failed = n > 0 and ((n >= self.cfg.replicates and not self.verified(chosen))
                                    or self._p(surrogates, chosen) < self.cfg.confidence * limit / 2)
                if failed:
                    abandoned.append(chosen)
                if failed or n == 0:
                    chosen = None
            if chosen is None:
                p = self._p(surrogates, points)
                for bad in abandoned:
                    p[np.all(np.isclose(points, bad, atol=1e-9), axis=1)] = -1.0
                chosen = points[int(np.argmax(p))]
            p_chosen = self._p(surrogates, chosen)
            n, means = self.at(chosen)
            if self.history[-1]["action"] != "replicate":   # replicates at one point cannot narrow them
                shrinking = widths is None or bool(np.any(hi - lo < (1 - self.cfg.shrink) * widths))
                widths = hi - lo
            self.history[-1] |= self._state(surrogates, chosen, p_chosen, lo, hi)
            if self.verified(chosen) and not shrinking:
                stop = "verified, and the intervals stopped shrinking"
            elif self.used() + len(self.cases) > self.cfg.budget:
                stop = f"the budget of {self.cfg.budget} runs"
            elif not self.verified(chosen) and (p_chosen >= self.cfg.confidence * limit or n):
                r = min(self.batch, self.cfg.replicates - n)
                self._run(np.repeat(chosen[None, :], r, axis=0), [VERIFY_SEED_BASE + n + i for i in range(r)],
                          [self._point_id(chosen)] * r, list(range(n + 1, n + r + 1)))
                which = f"run {n + 1}" if r == 1 else f"runs {n + 1}-{n + r}"
                self.record("replicate", f"verification {which} at the point most likely to "
                            f"verify (probability {p_chosen:.2f}): the seed noise, not the surrogate, limits it")
            else:
                batch = seq.propose(surrogates, self.scale, cand, w, self.batch)
                self.explore(cand[[i for i, _ in batch]])
                self.record("explore", ("intervals still shrinking" if self.verified(chosen) else
                                        f"verification probability {p_chosen:.2f} < {self.cfg.confidence} x "
                                        f"{limit:.2f} (the most the noise allows)")
                            + ": where the family is and the surrogates are unsure")
        if stop != "too few finished runs to fit a surrogate of every measurement" and limit < 0.9:
            self.progress.log(f"{self.name}: with this seed noise {self.cfg.replicates} verification runs at the "
                              f"right point meet every tolerance only {100 * limit:.0f} % of the time; more "
                              "replicates would make the verification surer")
        self.progress.log(f"{self.name}: stopped after {self.used()} runs: {stop}")
        self.history[-1]["stop"] = stop
        return self.result(surrogates if len(surrogates) == len(self.labels) else {}, chosen)

    def _p(self, surrogates, coded) -> np.ndarray | float:
        x = np.atleast_2d(coded)
        p = seq.verification_probability(surrogates, self.tolerance, self.measured, x, self.cfg.replicates)
        return p if np.ndim(coded) == 2 else float(p[0])

    def _point_id(self, coded) -> int:
        runs = self.runs
        same = runs[np.all(np.isclose(runs[self.cols].to_numpy(), coded, atol=1e-9), axis=1)] if len(runs) else runs
        if len(same):
            return int(same.point.iloc[0])
        self.proposed += 1
        return self.proposed - 1

    def record(self, action: str, why: str):
        self.history.append({"batch": len(self.history), "action": action, "why": why, "runs": self.used()})

    def _state(self, surrogates, chosen, p, lo, hi) -> dict:
        """What the surrogates said after a batch: the candidate point, its probability to
        verify, the mean and sd of every measurement there, the 95 % intervals."""
        out = {"p_verify": p, "verified": self.verified(chosen)}
        out |= {f"{n}_coded": float(c) for n, c in zip(self.space.names, chosen)}
        for label, s in surrogates.items():
            mean, var = s.mean_and_latent_variance(chosen[None, :])
            out |= {f"{label}.mean": float(mean[0]), f"{label}.sd": float(np.sqrt(var[0])),
                    f"{label}.noise_sd": s.noise_std}
        out |= {f"{n}.low": float(a) for n, a in zip(self.space.names, lo)}
        out |= {f"{n}.high": float(b) for n, b in zip(self.space.names, hi)}
        return out

    def result(self, surrogates: dict, chosen) -> SequentialResult:
        surfaces = {(self.name, case_label(case_of(m)), m.response): surrogates[label]
                    for m, label in zip(self.targets, self.labels) if label in surrogates}
        solution = solve(surfaces, self.campaign, self.name, self.space, _Quiet()) if surfaces else None
        if solution is not None and chosen is not None:
            solution = at_point(solution, surfaces, chosen, self.scale)
            self.progress.log(f"{self.name}: chosen point (the most likely to verify) " + ", ".join(
                f"{n}={v:.4g}" for n, v in zip(self.space.names, self.space.actual(chosen))))
        data = self.data()
        polynomials = _anova_polynomials(data.assign(stage=self.name), self.campaign, self.name, self.space) \
            if len(data) else {}
        return SequentialResult(self.name, self.runs, self.space, surfaces, solution, polynomials=polynomials,
                                point_verified=chosen is not None and self.verified(chosen),
                                history=pd.DataFrame(self.history), warm_start=len(self.warm))


def _anova_polynomials(data: pd.DataFrame, campaign, name: str, space) -> dict:
    """Polynomials by OLS on the stage's runs, for Design-Expert's ANOVA of them (is the
    response significant over the box; lack of fit against the replicates' pure error):
    the model Design-Expert's fit summary suggests (`fit_response_surface(model="auto")`).
    The Gaussian processes stay the surrogates."""
    try:
        return fit_stage(data, campaign, name, space, "auto")
    except ValueError:          # too few distinct points for even a linear model
        return {}


class _Quiet:
    """A progress that keeps the solver's messages about its own point to itself."""
    def log(self, message: str):
        pass


RULE = ("The point most likely to verify: the largest probability, on the Gaussian-process "
        "surrogates, that the mean of the verification runs lies within tolerance of every measurement.")


def at_point(solution, surfaces: dict, coded, scales: dict):
    """The solver's solution (its solution set and reachability) with the point the
    sequence chose, and the predictions there; `scales` by target label."""
    coded = np.asarray(coded, dtype=float)
    if hasattr(solution, "targets"):          # several measurements, in the solver's order
        by_label = dict(zip(solution.targets, surfaces.values()))
        predicted = {r: float(s.predict(coded)[0]) for r, s in by_label.items()}
        intervals = {r: tuple(float(b[0]) for b in s.prediction_interval(coded)) for r, s in by_label.items()}
        z = {r: (predicted[r] - t) / scales[r] for r, t in solution.targets.items()}
        return dataclasses.replace(solution, point=coded, predicted=predicted, intervals=intervals,
                                   standardized_errors=z, objective=float(sum(v ** 2 for v in z.values())),
                                   rule="most_probable", rule_description=RULE)
    s = next(iter(surfaces.values()))
    lo, hi = s.prediction_interval(coded)
    return dataclasses.replace(solution, point=coded, predicted=float(s.predict(coded)[0]),
                               interval=(float(lo[0]), float(hi[0])), gradient=s.gradient(coded),
                               rule="most_probable", rule_description=RULE)


def warm_runs(runner, space, name: str, cases) -> pd.DataFrame:
    """Finished runs in the store that this stage could have made itself: a spec whose
    deck, rebuilt from its parameter values and seed for one of `cases`, has the same key
    (so the test, settings, materials, fixed pairs and held parameters all match) and
    whose active values lie inside the box. Taken once, at the stage's first start; the
    keys are kept in `<name>_warm_start.json` (with the campaign's name and its
    measurements) for a resume. Another campaign, or the same one with other measured
    values (a second batch of the material calibrated in the first one's folder), starts
    afresh from every run in the store."""
    path = runner.out / f"{name}_warm_start.json"
    kept = read_json(path)
    measured = [m.model_dump(mode="json") for m in runner.campaign.measurements]
    if kept and (kept.get("campaign"), kept.get("measurements", measured)) != (runner.campaign.name, measured):
        kept = None                                              # another calibration's start
    store = RunStore(runner.out)
    keys = kept["keys"] if kept else None
    rows = []
    for spec in store.specs() if keys is None else filter(None, (read_json(store.path(k) / "spec.json") for k in keys)):
        row = _warm_row(runner, space, spec, cases, store)
        if row is not None:
            rows.append(row)
    if kept is None:
        write_json(path, {"campaign": runner.campaign.name, "measurements": measured, "keys": [r["key"] for r in rows]})
    return pd.DataFrame(rows)


def _warm_row(runner, space, spec: dict, cases, store) -> dict | None:
    values = (spec.get("labels") or {}).get("values") or {}
    if set(values) != set(space.names) | set(space.fixed) or any(
            not np.isclose(values[n], v, rtol=1e-9) for n, v in space.fixed.items()):
        return None
    coded = [(values[n] - (lo + hi) / 2) / ((hi - lo) / 2) for n, lo, hi in zip(space.names, space.lows, space.highs)]
    if any(abs(c) > 1 + 1e-9 for c in coded):
        return None
    first = seed_index(int(spec["seed"]))      # a run's seed is the first of its index's three
    if first is None or first % 3:
        return None
    index = first // 3
    record = store.record(spec["key"])
    if record is None or record.get("state") != "done":
        return None
    for test, conditions in cases:
        if spec["test"] != test:
            continue
        rebuilt = build_run(runner.campaign, test, values, index, runner.version,
                            settings_override=dict(conditions) or None)
        if rebuilt.key == spec["key"]:
            return ({"stage": f"{spec.get('labels', {}).get('stage')} (store)", "test": test,
                     "case": case_label((test, conditions)), "status": "done", "key": spec["key"],
                     "reused": True} | {f"{n}_coded": c for n, c in zip(space.names, coded)}
                    | {f"resp_{k}": v for k, v in record["responses"].items()})
    return None
