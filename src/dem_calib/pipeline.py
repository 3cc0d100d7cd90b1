"""Runs the stages of a campaign in order: each reads what the stages before it produced
(the Box-Behnken fit decides the point that `verify` simulates), never the other way.
Every run goes through the run store, so a second invocation reuses every finished run.
"""

from __future__ import annotations

from pathlib import Path

from .execution.launcher import Launcher
from .execution.local import LocalExecutor
from .execution.store import RunStore, write_json
from .manifest import begin
from .progress import Progress
from .execution.runner import Runner
from .campaign.schema import Campaign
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
    check_advice(result)
    return result


def check_advice(result: CampaignResult) -> None:
    """calibration.json's `advice_check`: each candidate an earlier advise.json of this
    folder proposed (or an earlier check held) that the campaign now measures, with the
    widths it predicted against those achieved (`analysis.discrimination.check_promises`)."""
    from .analysis.discrimination import check_promises
    from .execution.store import read_json
    from .measurements import case_of
    cal, c = result.calibration, result.campaign
    if not cal.get("parameters"):
        return
    advised = [*(read_json(result.out / "calibration.json") or {}).get("advice_check", []),
               *(read_json(result.out / "advise.json") or {}).get("candidates", [])]
    measured = [{"test": m.test, "template": c.tests[m.test].template, "material": c.tests[m.test].material,
                 "wall": c.tests[m.test].wall, "response": m.response, "conditions": dict(case_of(m)[1])}
                for m in c.measurements]
    checks = check_promises(advised, measured, cal["parameters"])
    if checks:
        cal["advice_check"] = checks


def calibrate(campaign: Campaign, out: Path, jobs: int | None = None, progress: Progress | None = None,
              executor=None, launcher=None, retry_failed: bool = False) -> tuple[CampaignResult, list[Path]]:
    """`dem-calib run`: hold `out`, give failed runs that may now succeed another try
    (`RunStore.reopen`), run every stage, write every output, then the manifest; the
    result and the files written. Killed at any point, the folder has no outputs.json."""
    from .report.outputs import write_outputs
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    progress = progress or Progress()
    with RunStore(out).lock() as store:
        for r in store.reopen(campaign.engine.timeout_s, retry_failed):
            progress.log(f"run {r['key']} failed as {r['kind']} before; tried again ({r['why']})")
        begin(out)
        save_campaign(campaign, out)
        if getattr(campaign, "warnings", None):
            write_json(out / "input_warnings.json", {"warnings": list(campaign.warnings)})
        else:
            (out / "input_warnings.json").unlink(missing_ok=True)
        result = run_campaign(campaign, out, jobs=jobs, progress=progress, executor=executor, launcher=launcher)
        return result, write_outputs(result)


def level_folder(out: Path, name: str) -> Path:
    """out/levels/<name>, a level's folder, whose runs/ is the campaign's one store
    (out/runs, by a relative link): a level reuses every run an earlier level made (same
    deck, same key), and its sequential stages start from them."""
    out = Path(out)
    folder = out / "levels" / name
    folder.mkdir(parents=True, exist_ok=True)
    (out / "runs").mkdir(exist_ok=True)
    link = folder / "runs"
    if not link.is_symlink() and not link.exists():
        link.symlink_to(Path("..", "..", "runs"), target_is_directory=True)
    return folder


def save_campaign(c: Campaign, out: Path) -> None:
    """out/campaign.json, what `diagnose` and `advise` read: in the campaign's own order,
    since the order of its parameters is the order of the design's factors."""
    write_json(Path(out) / "campaign.json", c.model_dump(mode="json"), sort_keys=False)
