"""Screening: a two-level Plackett-Burman design over every active factor; the factors
whose main effect on the first calibrated response is not significant are held at the
centre of their range for the stages after it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Literal

import pandas as pd
from pydantic import Field

from ..doe.plackett_burman import plackett_burman, screening_effects
from ..measurements import calibration_targets
from ..report.pages import frame_page
from ..report.surface_plots import pareto_chart
from .base import CampaignResult, Stage, StageConfig, StageResult
from .common import design_runs, target_runs

#: seed indices of screening runs
SCREENING_SEED_BASE = 20_000


@dataclass(frozen=True)
class ScreeningResult(StageResult):
    effects: pd.DataFrame | None = None        # main effects in Pareto order, None if too few runs

    def files(self):
        return {f"screening_{self.name}.csv": self.effects} if self.effects is not None else {}

    def pages(self, book, result):
        """The main effects in Pareto order, as a table and a Pareto chart."""
        if self.effects is not None:
            frame_page(book, f"Screening {self.name}: main effects on {self.effects.attrs['response']} "
                       f"(error df {self.effects.attrs['df_error']})", self.effects)
            book.save(pareto_chart(self.effects, alpha=self.effects.attrs["alpha"]), f"pareto_{self.name}")


class PlackettBurmanStage(StageConfig):
    """Screening: a two-level Plackett-Burman design over every active factor; factors
    whose main effect on the first calibrated response is not significant are held at the
    centre of their range for the stages after it."""
    kind: Literal["plackett_burman"]
    solves: ClassVar[bool] = True
    alpha: float = Field(default=0.10, gt=0, lt=1, description="significance level of an effect")
    min_factors: int = Field(default=3, ge=1, description="keep at least this many (largest |t|)")
    max_factors: int | None = Field(default=None, ge=1)
    replicates: int = Field(default=1, ge=1, description="seed replicates of every point")

    def check(self, earlier, n_parameters, active):
        if any(s.kind == self.kind for s in earlier):
            raise ValueError("only one screening stage")
        if self.min_factors > n_parameters:
            raise ValueError(f"min_factors {self.min_factors} is more than the {n_parameters} parameters")
        return min(active, self.max_factors or active)


class Screening(Stage):
    Config = PlackettBurmanStage

    def preview(self, space):
        k = len(space.names)
        coded = plackett_burman(k)[:, :k]
        return coded, f"Plackett-Burman, {len(coded)} points"

    def run(self, runner, before: CampaignResult) -> ScreeningResult:
        """Plackett-Burman runs and the main effects on the first calibrated response. Kept:
        the factors with p < alpha, topped up in Pareto order to `min_factors` (3 if a
        Box-Behnken follows) and cut to `max_factors`; the others are held at their centre."""
        stage, campaign, name, progress = self.config, runner.campaign, self.name, runner.progress
        space = before.space_now
        later_bb = any(s.kind == "box_behnken" for s in campaign.stages[self.index:])
        keep_at_least = max(stage.min_factors, 3 if later_bb else 1)
        k = len(space.names)
        coded, _ = self.preview(space)
        points = design_runs(coded, space, stage.replicates)
        runs = runner.run(name, points, [SCREENING_SEED_BASE + i for i in range(len(points))], space)
        m = calibration_targets(campaign)[0]
        ok = target_runs(runs, name, m)
        if len(ok) < k + 2:
            progress.log(f"{name}: only {len(ok)} finished runs; keeping every factor")
            return ScreeningResult(name, runs, space)
        effects = screening_effects(ok[[f"{n}_coded" for n in space.names]].to_numpy(),
                                    ok[f"resp_{m.response}"].to_numpy(), space.names)
        n_keep = int((effects.p < stage.alpha).sum())
        n_keep = min(max(n_keep, keep_at_least), stage.max_factors or k, k)
        effects["kept"] = [i < n_keep for i in range(len(effects))]
        effects.attrs |= {"alpha": stage.alpha, "mean": float(ok[f"resp_{m.response}"].mean()),
                          "response": m.response}
        keep = [n for n in space.names if n in set(effects.factor[:n_keep])]
        progress.log(f"{name}: kept {', '.join(keep)}; held at their centre: "
                     + (", ".join(n for n in space.names if n not in keep) or "none"))
        return ScreeningResult(name, runs, space.reduced(keep), effects)
