"""Box-Behnken: the quadratic design around the region the earlier stages left, a
response surface per measured response (a Gaussian process for a deterministic reading
the quadratic cannot follow), and the solution for the measurements."""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from ..doe.box_behnken import box_behnken
from .base import CampaignResult, DesignResult, Stage, StageConfig
from .common import design_runs, fit_stage, interpolate_deterministic, solve


class BoxBehnkenStage(StageConfig):
    kind: Literal["box_behnken"]
    solves: ClassVar[bool] = True
    gives_point: ClassVar[bool] = True
    example: ClassVar[dict] = {"centre_points": 1}
    centre_points: int = Field(default=5, ge=1)
    replicates: int = Field(default=1, ge=1, description="seed replicates of every point")

    def check(self, earlier, n_parameters, active):
        if active < 3:
            raise ValueError(f"a Box-Behnken design needs at least 3 active factors, {active} are left")
        return active


class BoxBehnken(Stage):
    Config = BoxBehnkenStage

    def preview(self, space):
        coded = box_behnken(len(space.names), self.config.centre_points)
        return coded, f"Box-Behnken, {len(coded)} points with {self.config.centre_points} centre points"

    def run(self, runner, before: CampaignResult) -> DesignResult:
        space = before.space_now
        coded, _ = self.preview(space)
        points = design_runs(coded, space, self.config.replicates)
        runs = runner.run(self.name, points, list(range(len(points))), space)
        surfaces, polynomials = interpolate_deterministic(fit_stage(runs, runner.campaign, self.name, space), runs,
                                                          runner.campaign, self.name, space, runner.progress)
        solution = solve(surfaces, runner.campaign, self.name, space, runner.progress)
        return DesignResult(self.name, runs, space, surfaces, solution, polynomials)
