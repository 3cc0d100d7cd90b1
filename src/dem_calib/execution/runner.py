"""Turns parameter points into finished runs: one row of runs.csv per (point, measurement
case, seed), through the run store and an executor, with a retry policy for failures that
a seed can cause. Its `campaign` is a validated `schema.Campaign` (not imported: the
schema builds its stage entries from the stages, which run through here)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from .build import build_run
from .launcher import Launcher
from .store import RunStore
from ..benchtests import response_unit
from ..measurements import calibration_targets, case_label, measurement_cases
from ..numbers import fmt
from ..progress import Progress
from ..space import FactorSpace

#: a retry of a failed run moves its seed index by this much
RETRY_SEED_STRIDE = 1_000_000
#: each `engine.seed_set` moves every seed index by this much (a prime: no stage's
#: indices, spaced in thousands, meet another seed set's)
SEED_SET_STRIDE = 7_919


@dataclass(frozen=True)
class Job:
    """One run to do: its row of runs.csv, parameter values, case, seed index and any
    setting it changes (the loop's model switches)."""
    row: dict
    values: dict
    case: tuple
    seed_index: int
    settings: dict = field(default_factory=dict)


class Runner:
    """Turns parameter points into finished run rows through the store and an executor."""

    def __init__(self, campaign, out: Path, executor, launcher: Launcher, progress: Progress):
        self.campaign, self.out, self.executor = campaign, Path(out), executor
        self.launcher, self.progress = launcher, progress
        self.version = launcher.version
        self.store = RunStore(self.out)
        #: every run key this invocation asked for (the runs that belong to the campaign)
        self.keys: set[str] = set()

    def run(self, stage: str, points: pd.DataFrame, seed_indices: list[int],
            space: FactorSpace, cases: list | None = None) -> pd.DataFrame:
        """Run every measurement case of the calibration targets (or `cases`) at every
        row of `points` (`<name>_coded` columns of the active factors of `space`), with the
        given seed index per row; one row per run, with every calibrated parameter's value."""
        cases = measurement_cases(calibration_targets(self.campaign)) if cases is None else cases
        jobs = []
        for (i, point), seed_index in zip(points.iterrows(), seed_indices):
            coded = [float(point[f"{n}_coded"]) for n in space.names]
            values = space.values(coded)
            row = {"stage": stage, "point": int(point.get("point", i)),
                   "replicate": int(point.get("replicate", 0))}
            row |= {k: int(point[k]) for k in ("std_order", "run_order") if k in point}
            row |= values | {f"{n}_coded": c for n, c in zip(space.names, coded)}
            jobs += [Job(row, values, case, seed_index) for case in cases]
        return self.run_jobs(stage, jobs)

    def run_jobs(self, stage: str, jobs: list["Job"]) -> pd.DataFrame:
        """Run the jobs (retrying seed-caused failures with new seeds); one row per job."""
        engine = self.campaign.engine
        results, first_failure, pending = {}, {}, list(range(len(jobs)))
        for attempt in range(engine.retries + 1):
            results |= self._attempt(stage if attempt == 0 else f"{stage} retry {attempt}", jobs, pending, attempt)
            pending = [i for i in pending if results[i][1]["state"] == "failed"
                       and results[i][1].get("kind") in engine.retry_on]
            for i in pending:
                first_failure.setdefault(i, results[i][1].get("kind"))
        out = []
        for i, job in enumerate(jobs):
            spec, record = results[i]
            out.append(job.row | {"test": job.case[0], "case": case_label(job.case), "seed": spec.seed}
                       | {f"resp_{k}": v for k, v in record["responses"].items()}
                       | {"status": record["state"], "failure": record.get("kind"),
                          "reason": record.get("reason"), "wall_s": record.get("wall_s"),
                          "key": spec.key, "reused": record.get("reused", False),
                          "retried_after": first_failure.get(i)})
        keys = ["stage", "point", "replicate", "case"]
        # completion order varies between invocations; the fit must not
        return pd.DataFrame(out).drop_duplicates(subset=keys).sort_values(keys, ignore_index=True)

    def _attempt(self, label: str, jobs: list, which: list[int], attempt: int) -> dict:
        """Run jobs[i] for i in `which` (seed index moved by RETRY_SEED_STRIDE per attempt);
        {i: (spec, record)}. Jobs with the same run key run once."""
        specs, by_key = {}, {}
        for i in which:
            job = jobs[i]
            test, conditions = job.case
            index = job.seed_index + RETRY_SEED_STRIDE * attempt + SEED_SET_STRIDE * self.campaign.engine.seed_set
            spec = build_run(self.campaign, test, job.values, index,
                             self.version, labels={"stage": job.row["stage"]},
                             settings_override=dict(conditions) | job.settings or None)
            specs.setdefault(spec.key, spec)
            by_key.setdefault(spec.key, []).append(i)
        done = {}
        if not specs:
            return done
        self.keys |= set(specs)
        journal = {"stage": label, "planned": len(specs), "done": 0, "failed": 0, "reused": 0, "launched": 0,
                   "launched_wall_s": 0.0, "jobs": getattr(self.executor, "jobs", None),
                   "started_at": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "keys": sorted(self.keys)}
        self.store.write_progress(journal)
        with self.progress.stage(label, len(specs)) as advance:
            for spec, record in self.executor.map(list(specs.values()), self.out, self.launcher,
                                                  self.campaign.engine.timeout_s):
                advance(describe_run(self.campaign, jobs[by_key[spec.key][0]], spec, record))
                done |= {i: (spec, record) for i in by_key[spec.key]}
                journal[record["state"]] += 1
                if record.get("reused"):
                    journal["reused"] += 1
                elif record.get("wall_s") is not None:
                    journal["launched"] += 1
                    journal["launched_wall_s"] += float(record["wall_s"])
                self.store.write_progress(journal)
        return done


def describe_run(campaign, job: Job, spec, record: dict) -> str:
    """A finished run, for the log: its case, point and replicate, state, and readings
    (the measured ones before a ';') or why it failed, the run key last and short:
    'funnel[plate_radius=0.025] point 3 replicate 0: done, height_angle=43.0 deg;
    angle_of_repose=40.4 deg, heap_height=0.0123 m (run 1a2b3c4d)'."""
    state = record["state"]
    if record.get("redone"):
        state += f" (run again: {record['redone']})"
    elif record.get("reused"):
        state += " (reused)"
    if record["state"] == "done":
        said = "; ".join(", ".join(group) for group in readings(campaign, spec.test, record.get("responses") or {})
                         if group)
    else:
        said = f"{record.get('kind')}: {record.get('reason')}"
    return (f"{case_label(job.case)} point {job.row.get('point')} replicate {job.row.get('replicate', 0)}: "
            f"{state}{', ' + said if said else ''} (run {spec.key[:8]})")


def readings(campaign, test: str, responses: dict) -> tuple[list[str], list[str]]:
    """A run's responses rounded by their units ('height_angle=43.0 deg'): those the
    campaign measures for `test` (its calibration targets first, then checked and held-out
    readings), and the others."""
    measured = [m.response for m in calibration_targets(campaign) + list(campaign.measurements) if m.test == test]
    first = [r for r in dict.fromkeys(measured) if r in responses]
    return tuple([f"{r}={fmt(responses[r], response_unit(campaign, test, r), True) or 'none'}" for r in names]
                 for names in (first, [r for r in responses if r not in first]))
