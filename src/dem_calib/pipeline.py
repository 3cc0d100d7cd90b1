"""Runs the stages of a campaign in order: each reads what the stages before it produced
(the Box-Behnken fit decides the point that `verify` simulates), never the other way.
Every run goes through the run store, so a second invocation reuses every finished run.
"""

from __future__ import annotations

from pathlib import Path

from .execution.launcher import Launcher
from .execution.local import LocalExecutor
from .progress import Progress
from .runner import Runner
from .schema import Campaign
from .stages import CampaignResult, stages_of


def run_campaign(campaign: Campaign, out: Path, jobs: int | None = None, progress: Progress | None = None,
                 executor=None, launcher=None) -> CampaignResult:
    """Run every stage of `campaign` into `out` and return what the report needs.
    `launcher` (default: LIGGGHTS as the engine settings say) runs each prepared run."""
    out = Path(out)
    progress = progress or Progress()
    launcher = launcher or Launcher(campaign.engine.executable, campaign.engine.mpi_ranks)
    runner = Runner(campaign, out, executor or LocalExecutor(jobs or campaign.engine.jobs), launcher, progress)
    result = CampaignResult(campaign, out)
    for stage in stages_of(campaign):
        why = stage.not_ready(result)
        if why:
            progress.log(f"{stage.name}: {why}")
            continue
        result = result.then(stage.run(runner, result))
    return result
