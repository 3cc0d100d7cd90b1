"""Closing the loop as a stage: the calibrated model against every measurement, the
effect it lacks, and the recalibration with it (`loop.stage`)."""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from ..effects import EFFECTS
from ..loop.stage import close_loop
from .base import CampaignResult, LoopResult, Stage, StageConfig


class LoopStage(StageConfig):
    """Close the loop: simulate every measurement at the calibrated point, test the misfit,
    score candidate effects the model lacks, add the best one and report before/after."""
    kind: Literal["loop"]
    needs: ClassVar[tuple[str, ...]] = ("verify",)
    needs_why: ClassVar[str] = "the loop starts from the verified calibration"
    example: ClassVar[dict] = {"replicates": 2}
    replicates: int = Field(default=3, ge=2, description="seed replicates per measurement case")
    alpha: float = Field(default=0.05, gt=0, lt=1, description="significance of misfit and of an effect")
    candidates: list[str] | None = Field(default=None, description="effect names; default every one that applies")
    steps: int = Field(default=4, ge=1, le=8, description="checks of the recalibration: its solution, then "
                                                         "Gauss-Newton corrective steps while the misfit is significant")
    recalibration: Literal["box_behnken", "gaussian_process"] = Field(
        default="box_behnken", description="the recalibration's design and surrogates: a Box-Behnken (a central "
        "composite for 2 factors) with quadratic surfaces, or a Latin hypercube of 2 points per factor with the "
        "sequential stage's Gaussian processes, then batches placed where they most narrow the joint solution; "
        "every earlier run inside the space is reused either way")
    design_points: int | None = Field(default=None, ge=2, le=200, description="most design points of a "
                                      "gaussian_process recalibration (default 4 per factor)")
    shrink: float = Field(default=0.1, gt=0, lt=1, description="a gaussian_process recalibration places batches "
                          "while some 95 % interval narrows by more than this fraction a batch")

    def check(self, earlier, n_parameters, active):
        placing = {"design_points", "shrink"} & self.model_fields_set
        if placing and self.recalibration != "gaussian_process":
            raise ValueError(f"{', '.join(sorted(placing))} needs recalibration: gaussian_process "
                             "(a Box-Behnken's design points are fixed)")
        for name in self.candidates or []:
            if name not in EFFECTS:
                raise ValueError(f"candidate {name!r} must be one of {sorted(EFFECTS)}")
        return active


class CloseLoop(Stage):
    Config = LoopStage

    def not_ready(self, before: CampaignResult) -> str | None:
        return None if before.calibration else "no verified calibration before it; nothing to loop"

    def run(self, runner, before: CampaignResult) -> LoopResult:
        runs, loop = close_loop(runner, runner.campaign, before, self.name, self.config, runner.progress)
        return LoopResult(self.name, runs, before.space_now, loop)
