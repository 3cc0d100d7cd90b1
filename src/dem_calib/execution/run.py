"""Execute one run: prepare its directory, launch, classify, parse, record.

`execute` is a plain function of picklable arguments so that any executor (threads
here, Dask workers on a cluster) can call it; the store, not the executor, decides what
is finished.
"""

from __future__ import annotations

from pathlib import Path

from ..benchtests import bench_test
from ..benchtests.common import RunFailed
from .launcher import Launcher, Outcome, classify_failure, for_want_of_space
from .runspec import RunSpec
from .store import RunStore


def execute(spec: RunSpec, root: Path, launcher: Launcher, timeout_s: float) -> dict:
    """Run `spec` unless the store already holds its finished record; return the record
    (`redone`: why a damaged earlier record was not trusted). `launcher` is the one
    boundary to the engine (`launcher.run(run_dir, timeout_s)`): unit tests pass a fake
    one. The machine's errors (a full disk while preparing, no permission) propagate: the
    driver stops, and nothing unfinished is recorded."""
    store = RunStore(root)
    done = store.record(spec.key)
    if done is not None:
        return done | {"reused": True}
    damage, tries = store.damage(spec.key), store.tries(spec.key) + 1
    run_dir = store.prepare(spec)
    outcome = launcher.run(run_dir, timeout_s)
    responses, failure = judge(spec, run_dir, outcome)
    state = "done" if failure is None else "failed"
    kind, reason = failure or (None, None)
    return store.finish(spec.key, state, responses, kind=kind, reason=reason,
                        wall_s=round(outcome.wall_s, 3), returncode=outcome.returncode,
                        tries=tries, timeout_s=timeout_s) \
        | {"reused": False} | ({"redone": damage} if damage else {})


def judge(spec: RunSpec, run_dir: Path, outcome: Outcome) -> tuple[dict, tuple[str, str] | None]:
    """(responses, None) of a launch that ended in `run_dir`, or ({}, (kind, reason)): the
    engine's failure (exit status, log, screen) or the bench test's declared one."""
    failure = classify_failure(run_dir, outcome)
    if failure is None:
        test = bench_test(spec.template)
        try:
            return test.read(run_dir, test.Settings.model_validate(spec.settings)), None
        except RunFailed as exc:
            failure = (exc.kind, exc.reason)
    return {}, for_want_of_space(run_dir, failure)
