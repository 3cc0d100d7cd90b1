"""Steepest ascent: steps along the screening's first-order model toward the measured
value; the step nearest it becomes the centre of the next design."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Literal

import pandas as pd
from pydantic import Field

from ..doe.steepest_ascent import ascent_path, best_step
from ..measurements import calibration_targets
from ..report.pages import frame_page, short
from .base import CampaignResult, Stage, StageConfig, StageResult
from .screening import ScreeningResult
from .common import replicated, target_runs

#: seed indices of ascent runs
ASCENT_SEED_BASE = 40_000


@dataclass(frozen=True)
class AscentResult(StageResult):
    path: pd.DataFrame | None = None           # the path's steps with their mean responses

    def files(self):
        return {f"ascent_{self.name}.csv": self.path} if self.path is not None else {}

    def pages(self, book, result):
        """The path's steps with their mean responses."""
        if self.path is not None:
            frame_page(book, f"Steepest ascent {self.name}", self.path.rename(columns=short))


class SteepestAscentStage(StageConfig):
    """Steps along the first-order model of the stage before it toward the measured value;
    the step nearest it becomes the centre of the next design, `base_step` coded units wide."""
    kind: Literal["steepest_ascent"]
    solves: ClassVar[bool] = True
    needs: ClassVar[tuple[str, ...]] = ("plackett_burman",)
    needs_adjacent: ClassVar[bool] = True
    needs_why: ClassVar[str] = "its first-order model gives the path"
    example: ClassVar[dict] = {"steps": 3}
    steps: int = Field(default=5, ge=2, le=20)
    base_step: float = Field(default=0.5, gt=0, le=2, description="coded units per step of the largest factor")
    replicates: int = Field(default=1, ge=1)


class SteepestAscent(Stage):
    Config = SteepestAscentStage

    def not_ready(self, before: CampaignResult) -> str | None:
        last = before.stages[-1] if before.stages else None
        if not isinstance(last, ScreeningResult) or last.effects is None:
            return "the screening found no first-order model; no ascent"
        return None

    def run(self, runner, before: CampaignResult) -> AscentResult:
        """Steps toward the measured value (up when the screening's mean is below it); the
        step whose mean is nearest it centres the next region, `base_step` coded units wide
        each side. The path stops at physical limits."""
        stage, name, progress = self.config, self.name, runner.progress
        space, effects = before.space_now, before.stages[-1].effects
        m = calibration_targets(runner.campaign)[0]
        slopes = effects.set_index("factor")["effect"] / 2.0           # coded coefficients
        direction = 1 if effects.attrs["mean"] < m.value else -1
        path = ascent_path({n: float(slopes[n]) for n in space.names}, stage.base_step, stage.steps, direction)
        valid = [space.inside_limits(p) for p in path]
        path = path[: valid.index(False)] if False in valid else path
        table = pd.DataFrame(path, columns=[f"{n}_coded" for n in space.names]).assign(point=range(len(path)))
        points = replicated(table, stage.replicates)
        runs = runner.run(name, points, [ASCENT_SEED_BASE + i for i in range(len(points))], space)
        col = f"resp_{m.response}"
        means = target_runs(runs, name, m).groupby("point")[col].mean().reindex(range(len(path)))
        if means.isna().all():
            progress.log(f"{name}: no step finished; the region stays where it was")
            return AscentResult(name, runs, space)
        best = best_step(path, means.to_numpy(), m.value)
        steps = table.assign(**{n: [space.actual(p)[i] for p in path] for i, n in enumerate(space.names)},
                             mean=means.to_numpy(), error=means.to_numpy() - m.value,
                             best=[i == best for i in range(len(path))])
        progress.log(f"{name}: step {best} is nearest {m.value} (mean {means[best]:.3g})"
                     + ("; it is the path's last: the target may lie further" if best == len(path) - 1 else ""))
        return AscentResult(name, runs, space.recentred(path[best], stage.base_step), steps)
