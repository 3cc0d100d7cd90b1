"""The stage conformance suite: every check a registered stage kind passes, derived from
the registry alone (each kind's `needs` and `example`), callable from a lab's own tests.

    @pytest.mark.parametrize("check", stage_checks("centre", launcher), ids=str)
    def test_centre_conforms(check, tmp_path):
        check(tmp_path)

The checks put the kind at the end of the shortest stage list that gives it what it
needs, on a small funnel campaign (`CAMPAIGN`). The one that runs the campaign runs it
through `launcher`: LIGGGHTS itself (`execution.launcher.Launcher()`) or a unit test's
fake.
"""

from __future__ import annotations

import json
import typing
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..campaign.loading import load_campaign
from ..campaign.schema import STAGE_KINDS, Stage as StageEntry
from ..execution.local import LocalExecutor
from ..progress import Progress
from ..space import FactorSpace
from ..stages import REGISTRY, CampaignResult, stages_of
from ..stages.base import StageResult
from .bench_tests import Check

#: a small valid campaign: one funnel heap, three parameters, a Box-Behnken and its verification
CAMPAIGN = """\
name: tiny
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-soil: {restitution: 0.5, static_friction: 0.75, rolling_friction: 0.5, cohesion: 50000}
parameters:
  soil-soil.restitution: {low: 0.4, high: 0.6}
  soil-soil.static_friction: {low: 0.5, high: 1.0}
  soil-soil.rolling_friction: {low: 0.2, high: 0.9}
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.02, n_particles: 1500}
measurements:
  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 2, tolerance: 1.0}
engine: {jobs: 2, timeout_s: 300}
"""


def chain(kind: str) -> list[str]:
    """The shortest stage list before `kind` that gives it what its config declares it
    needs (for each need the first kind that satisfies it)."""
    out = []
    for need in STAGE_KINDS[kind].needs:
        first = next(k for k, c in STAGE_KINDS.items() if c.satisfies(need))
        out += [k for k in [*chain(first), first] if k not in out]
    return out


def entry(kind: str) -> str:
    """The kind's small entry under `stages:`, one line of YAML."""
    return json.dumps({"kind": kind} | STAGE_KINDS[kind].example)


def campaign_text(kinds: list[str]) -> str:
    """CAMPAIGN with `kinds` as its stages (their examples)."""
    stages = "".join(f"  - {entry(k)}\n" for k in kinds)
    return CAMPAIGN.split("stages:\n")[0] + "stages:\n" + stages + "engine: {jobs: 2, timeout_s: 300}\n"


def campaign_ending_in(kind: str, folder: Path):
    path = Path(folder) / "campaign.yaml"
    path.write_text(campaign_text([*chain(kind), kind]))
    return load_campaign(path)


def registered_with_its_config(kind: str, folder: Path) -> None:
    """The schema's union of stage entries holds the kind's config, which names its stage."""
    members = typing.get_args(typing.get_args(StageEntry)[0])
    assert STAGE_KINDS[kind] in members and STAGE_KINDS[kind].kind_name() == kind
    assert REGISTRY[kind].Config is STAGE_KINDS[kind] and REGISTRY[kind].kind == kind


def refused_without_what_it_needs(kind: str, folder: Path) -> None:
    """Put first, a stage that needs another is refused by validation at its line with the
    reason its config declares, exit status 2 and no traceback."""
    from click.testing import CliRunner
    from ..cli import main
    path = Path(folder) / "campaign.yaml"
    path.write_text(campaign_text([kind]))
    line = campaign_text([kind]).splitlines().index(f"  - {entry(kind)}") + 1
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert f"campaign.yaml:{line}: stages.0: {kind}: needs a" in result.output, result.output
    assert STAGE_KINDS[kind].needs_why in result.output and "Traceback" not in result.output


def ready_only_after_what_it_needs(kind: str, folder: Path) -> None:
    """A stage that needs earlier results says why on an empty campaign result; a design
    stage previews a coded design in [-1, 1] over the active factors."""
    campaign = campaign_ending_in(kind, folder)
    stage = stages_of(campaign)[-1]
    space = FactorSpace.of(campaign)
    preview = stage.preview(space)
    reason = stage.not_ready(CampaignResult(campaign, folder))
    if chain(kind):
        assert isinstance(reason, str) and reason, reason
    else:
        assert reason is None, reason
        coded, what = preview
        assert coded.shape[1] == len(space.names) and np.all(np.abs(coded) <= 1.0) and what
    assert stage.name == f"{len(chain(kind)) + 1}-{kind}", stage.name


@dataclass(frozen=True)
class Counted:
    """A launcher that counts the runs it starts, then starts them with `launcher`."""
    launcher: object
    calls: list = field(default_factory=list)

    @property
    def version(self) -> str:
        return self.launcher.version

    @property
    def mpi_ranks(self) -> int:
        return self.launcher.mpi_ranks

    def run(self, run_dir: Path, timeout_s: float):
        self.calls.append(Path(run_dir).name)
        return self.launcher.run(run_dir, timeout_s)


def runs_labelled_and_resumes(kind: str, launcher, folder: Path) -> None:
    """The stage's runs come back finished and labelled with its name, the campaign's runs
    are its stages' runs, and a second run of the campaign reruns nothing."""
    from ..pipeline import run_campaign
    campaign = campaign_ending_in(kind, folder)
    first, again = Counted(launcher), Counted(launcher)
    result = run_campaign(campaign, Path(folder) / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                          launcher=first)
    last = result.stages[-1]
    assert isinstance(last, StageResult) and last.name == stages_of(campaign)[-1].name
    assert len(last.runs) > 0 and set(last.runs.stage.str.split(" retry").str[0]) == {last.name}
    assert (last.runs.status == "done").all(), last.runs[["key", "status"]]
    assert len(result.runs) == sum(len(r.runs) for r in result.stages)
    run_campaign(campaign, Path(folder) / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                 launcher=again)
    assert again.calls == [] and len(first.calls) > 0, again.calls


def stage_checks(kind: str, launcher) -> list[Check]:
    """Every check of the registered stage kind `kind`; `launcher` runs the campaign."""
    checks = [registered_with_its_config, *([refused_without_what_it_needs] if chain(kind) else []),
              ready_only_after_what_it_needs]
    return ([Check(f"{kind}-{f.__name__}", lambda folder, f=f: f(kind, folder)) for f in checks]
            + [Check(f"{kind}-{runs_labelled_and_resumes.__name__}",
                     lambda folder: runs_labelled_and_resumes(kind, launcher, folder))])


def check_stage(kind: str, folder: Path, launcher) -> None:
    """Run every check of `kind`, each in its own subfolder of `folder`."""
    for i, check in enumerate(stage_checks(kind, launcher)):
        sub = Path(folder) / f"check{i}"
        sub.mkdir(parents=True)
        check(sub)
