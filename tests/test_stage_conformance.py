"""One conformance suite that every registered stage kind passes: a new stage gets these
checks by being registered (a Stage subclass with its `Config`, in its own module)."""

from __future__ import annotations

import functools
import typing

import numpy as np
import pytest

from dem_calib.config import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.schema import STAGE_KINDS, Stage as StageConfigUnion
from dem_calib.space import FactorSpace
from dem_calib.stages import REGISTRY, CampaignResult, stages_of
from dem_calib.stages.base import StageResult

from campaign_text import CAMPAIGN, write_campaign
from fake_liggghts import FakeLauncher, fake_liggghts_run

KINDS = sorted(REGISTRY)


def _chain(kind: str) -> list[str]:
    """The shortest stage list before `kind` that gives it what its config declares it
    needs (`StageConfig.needs`: for each need the first kind that satisfies it)."""
    out = []
    for need in STAGE_KINDS[kind].needs:
        first = next(k for k, c in STAGE_KINDS.items() if c.satisfies(need))
        out += [k for k in [*_chain(first), first] if k not in out]
    return out


#: the shortest stage list that ends in each kind (what it needs before it), from the declarations
NEEDS = {kind: _chain(kind) for kind in STAGE_KINDS}
ENTRY = {"plackett_burman": "{kind: plackett_burman}", "steepest_ascent": "{kind: steepest_ascent, steps: 3}",
         "box_behnken": "{kind: box_behnken, centre_points: 1}", "central_composite": "{kind: central_composite, centre_points: 1}",
         "sequential": "{kind: sequential, budget: 10}", "verify": "{kind: verify, replicates: 2}",
         "loop": "{kind: loop, replicates: 2}",
         "advise": "{kind: advise, candidates: [{test: funnel, response: height_angle, conditions: {plate_radius: 0.025}}]}"}


def campaign_ending_in(kind: str, folder):
    stages = "".join(f"  - {ENTRY[k]}\n" for k in [*NEEDS[kind], kind])
    text = CAMPAIGN.split("stages:\n")[0] + "stages:\n" + stages + "engine: {jobs: 2, timeout_s: 300}\n"
    return load_campaign(write_campaign(folder, text))


def _config_kinds() -> set[str]:
    members = typing.get_args(typing.get_args(StageConfigUnion)[0])
    return {typing.get_args(m.model_fields["kind"].annotation)[0] for m in members}


def test_every_stage_kind_has_a_config_model_and_back():
    """The schema's union of stage entries is the registry's configs, each naming its stage."""
    assert set(KINDS) == _config_kinds() == set(STAGE_KINDS)
    assert all(REGISTRY[k].Config is STAGE_KINDS[k] and REGISTRY[k].kind == k for k in KINDS)
    assert NEEDS["loop"] == ["box_behnken", "verify"] and NEEDS["steepest_ascent"] == ["plackett_burman"]


@pytest.mark.parametrize("kind", [k for k in KINDS if STAGE_KINDS[k].needs])
def test_validation_refuses_a_stage_without_what_it_declares_it_needs(kind, tmp_path):
    """Put first, a stage that needs another is refused by validation at its line with the
    reason its config declares."""
    from click.testing import CliRunner
    from dem_calib.cli import main
    text = CAMPAIGN.split("stages:\n")[0] + f"stages:\n  - {ENTRY[kind]}\n" + "engine: {jobs: 2}\n"
    result = CliRunner().invoke(main, ["validate", str(write_campaign(tmp_path, text))])
    assert result.exit_code == 2 and f"campaign.yaml:17: stages.0: {kind}: needs a" in result.output
    assert STAGE_KINDS[kind].needs_why in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("kind", KINDS)
def test_stage_refuses_to_come_first_unless_it_designs(kind, tmp_path):
    """A stage that needs earlier results says why on an empty campaign result; a design
    stage previews a coded design in [-1, 1] over the active factors."""
    campaign = campaign_ending_in(kind, tmp_path)
    stage = stages_of(campaign)[-1]
    space = FactorSpace.of(campaign)
    preview = stage.preview(space)
    reason = stage.not_ready(CampaignResult(campaign, tmp_path))
    if NEEDS[kind]:
        assert isinstance(reason, str) and reason
    else:
        assert reason is None
        coded, what = preview
        assert coded.shape[1] == len(space.names) and np.all(np.abs(coded) <= 1.0) and what
    assert stage.name == f"{len(NEEDS[kind]) + 1}-{kind}"


@pytest.mark.parametrize("kind", KINDS)
def test_stage_returns_its_runs_labelled_and_resumes_without_rerunning(kind, tmp_path):
    campaign = campaign_ending_in(kind, tmp_path)
    calls = []
    result = run_campaign(campaign, tmp_path / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                          launcher=FakeLauncher(functools.partial(fake_liggghts_run, calls=calls)))
    last = result.stages[-1]
    assert isinstance(last, StageResult) and last.name == stages_of(campaign)[-1].name
    assert len(last.runs) > 0 and set(last.runs.stage.str.split(" retry").str[0]) == {last.name}
    assert (last.runs.status == "done").all()
    assert len(result.runs) == sum(len(r.runs) for r in result.stages)
    again = []
    run_campaign(campaign, tmp_path / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                 launcher=FakeLauncher(functools.partial(fake_liggghts_run, calls=again)))
    assert again == [] and len(calls) > 0
