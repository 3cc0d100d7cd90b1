"""Closing the loop as a stage: the calibrated model against every measurement, the
effect it lacks, and the recalibration with it (`loop.stage`)."""

from __future__ import annotations

from ..loop.stage import close_loop
from .base import CampaignResult, LoopResult, Stage


class CloseLoop(Stage):
    kind = "loop"

    def not_ready(self, before: CampaignResult) -> str | None:
        return None if before.calibration else "no verified calibration before it; nothing to loop"

    def run(self, runner, before: CampaignResult) -> LoopResult:
        runs, loop = close_loop(runner, runner.campaign, before, self.name, self.config, runner.progress)
        return LoopResult(self.name, runs, before.space_now, loop)
