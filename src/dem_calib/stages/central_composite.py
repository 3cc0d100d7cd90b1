"""Face-centred central composite: the quadratic design for two factors or more (a
Box-Behnken needs three), a response surface per measured response, and the solution."""

from __future__ import annotations

from ..doe.central_composite import central_composite
from .base import CampaignResult, DesignResult, Stage
from .common import design_runs, fit_stage, solve


class CentralComposite(Stage):
    kind = "central_composite"

    def preview(self, space):
        coded = central_composite(len(space.names), self.config.centre_points)
        return coded, (f"face-centred central composite, {len(coded)} points with "
                       f"{self.config.centre_points} centre points")

    def run(self, runner, before: CampaignResult) -> DesignResult:
        space = before.space_now
        coded, _ = self.preview(space)
        points = design_runs(coded, space, self.config.replicates)
        runs = runner.run(self.name, points, list(range(len(points))), space)
        surfaces = fit_stage(runs, runner.campaign, self.name, space)
        solution = solve(surfaces, runner.campaign, self.name, space, runner.progress)
        return DesignResult(self.name, runs, space, surfaces, solution)
