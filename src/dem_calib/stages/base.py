"""The stage contract: what every stage kind of a campaign declares and does.

A stage reads the results of the stages before it (never the other way), designs its
runs in the factor space they leave, runs them through the runner and returns a typed
result. The pipeline runs a list of them; `design` previews them through the same
objects. A subclass with a `kind` registers itself; `tests/test_stage_conformance.py`
checks every registered kind.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np
import pandas as pd

from ..space import FactorSpace

#: stage kind -> the Stage class of that kind
REGISTRY: dict[str, type["Stage"]] = {}


@dataclass(frozen=True)
class StageResult:
    """What every stage returns: its name, its runs (rows of runs.csv) and the factor
    space the next stage works in."""
    name: str
    runs: pd.DataFrame
    space: FactorSpace


@dataclass(frozen=True)
class ScreeningResult(StageResult):
    effects: pd.DataFrame | None = None        # main effects in Pareto order, None if too few runs


@dataclass(frozen=True)
class AscentResult(StageResult):
    path: pd.DataFrame | None = None           # the path's steps with their mean responses


@dataclass(frozen=True)
class DesignResult(StageResult):
    surfaces: dict = field(default_factory=dict)   # (stage, case, response) -> ResponseSurface or GP
    solution: object = None                        # TargetSolution, None if no surface was fitted
    polynomials: dict = field(default_factory=dict)   # where a GP is the surrogate: its polynomial, for the ANOVA


@dataclass(frozen=True)
class VerifyResult(StageResult):
    calibration: dict = field(default_factory=dict)   # calibration.json
    family: object = None                             # analysis.identification.Family, or None


@dataclass(frozen=True)
class LoopResult(StageResult):
    loop: dict = field(default_factory=dict)          # loop.json


@dataclass(frozen=True)
class AdviceResult(StageResult):
    advice: dict = field(default_factory=dict)        # advise.json


@dataclass(frozen=True)
class CampaignResult:
    """The results of a campaign's stages so far, in order; everything the next stage and
    the report writers read is derived from them."""
    campaign: object
    out: Path
    stages: tuple[StageResult, ...] = ()

    def then(self, result: StageResult) -> "CampaignResult":
        return dataclasses.replace(self, stages=self.stages + (result,))

    def _of(self, kind: type) -> list:
        return [r for r in self.stages if isinstance(r, kind)]

    @property
    def runs(self) -> pd.DataFrame:
        frames = [r.runs for r in self.stages if len(r.runs)]
        return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()

    @property
    def failed(self) -> int:
        runs = self.runs
        return int((runs["status"] != "done").sum()) if len(runs) else 0

    @property
    def space_now(self) -> FactorSpace:
        """The factor space the next stage works in."""
        return self.stages[-1].space if self.stages else FactorSpace.of(self.campaign)

    @property
    def design(self) -> DesignResult | None:
        """The latest design stage with a solution: the point verification starts from."""
        solved = [r for r in self._of(DesignResult) if r.solution is not None]
        return solved[-1] if solved else None

    @property
    def solution(self):
        return self.design.solution if self.design else None

    @property
    def space(self) -> FactorSpace | None:
        """The factor space of `solution`."""
        return self.design.space if self.design else None

    @property
    def surfaces(self) -> dict:
        return {k: s for r in self._of(DesignResult) for k, s in r.surfaces.items()}

    @property
    def polynomials(self) -> dict:
        """Polynomial surfaces fitted beside a stage's Gaussian processes, for their ANOVA:
        (stage, case, response) -> ResponseSurface."""
        return {k: s for r in self._of(DesignResult) for k, s in r.polynomials.items()}

    @property
    def screening(self) -> dict:
        return {r.name: r.effects for r in self._of(ScreeningResult) if r.effects is not None}

    @property
    def ascent(self) -> dict:
        return {r.name: r.path for r in self._of(AscentResult) if r.path is not None}

    @property
    def sequences(self) -> dict:
        """{stage name: its batches} of the sequential stages (`history` of each)."""
        return {r.name: r.history for r in self.stages if getattr(r, "history", None) is not None}

    @property
    def calibration(self) -> dict:
        done = self._of(VerifyResult)
        return done[-1].calibration if done else {}

    @property
    def family(self):
        """The family of parameter sets the latest verified calibration leaves."""
        done = self._of(VerifyResult)
        return done[-1].family if done else None

    @property
    def advice(self) -> dict:
        done = self._of(AdviceResult)
        return done[-1].advice if done else {}

    @property
    def loop(self) -> dict:
        done = self._of(LoopResult)
        return done[-1].loop if done else {}


class Stage:
    """One stage of a campaign: `config` is its entry under `stages:` (a schema model),
    `index` its place in the list. Subclasses set `kind` and implement `run`."""
    kind: ClassVar[str]

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "kind" in cls.__dict__:
            REGISTRY[cls.kind] = cls

    def __init__(self, config, index: int):
        self.config, self.index = config, index
        self.name = f"{index + 1}-{config.kind}"

    @property
    def design_replicates(self) -> int:
        """Seed replicates of every point of the previewed design."""
        return getattr(self.config, "replicates", 1)

    def not_ready(self, before: CampaignResult) -> str | None:
        """Why this stage cannot run on what the stages before it produced, or None."""
        return None

    def preview(self, space: FactorSpace) -> tuple[np.ndarray, str] | None:
        """The coded design matrix and a description when the design is known before any
        run, in `space`; None when it depends on the results of earlier stages."""
        return None

    def run(self, runner, before: CampaignResult) -> StageResult:
        """Design, run and analyse this stage's runs after the stages `before` it."""
        raise NotImplementedError
