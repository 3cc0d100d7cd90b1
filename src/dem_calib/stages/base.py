"""The stage contract: what every stage kind of a campaign declares and does.

A stage reads the results of the stages before it (never the other way), designs its
runs in the factor space they leave, runs them through the runner and returns a typed
result. The pipeline runs a list of them; `design` previews them through the same
objects. A subclass with a `Config` (its entry's model under `stages:`, a StageConfig
whose `kind` names it) registers itself; the schema's union of stage entries is built
from the registry, as the bench tests' settings are, and the conformance suite
(`dem_calib.testing.stage_checks`) checks every registered kind.

Adding a stage kind: its module here (a StageConfig subclass, a Stage subclass whose
`Config` it is, and the StageResult it returns, which names its output files and draws its
report pages) and its tests. Nothing else needs to know it.
"""

from __future__ import annotations

import dataclasses
import re
import typing
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np
import pandas as pd

from ..report.pages import surface_pages
from ..source import Strict
from ..space import FactorSpace

#: stage kind -> the Stage class of that kind (its `Config` is the kind's config model)
REGISTRY: dict[str, type["Stage"]] = {}


@dataclass(frozen=True)
class StageResult:
    """What every stage returns: its name, its runs (rows of runs.csv) and the factor
    space the next stage works in."""
    name: str
    runs: pd.DataFrame
    space: FactorSpace

    def files(self) -> dict[str, pd.DataFrame | dict]:
        """The stage's own output files by name (a table is written as CSV, a dict as
        JSON); the report writes those of every stage in order, a later stage's file over
        an earlier one's of the same name."""
        return {}

    def pages(self, book, result) -> None:
        """Draw the stage's own report pages into `book` (`report.layout.Book`), in the
        stages' order after page 1, the verification, the family and the runs; `result`
        is the whole CampaignResult."""


@dataclass(frozen=True)
class DesignResult(StageResult):
    surfaces: dict = field(default_factory=dict)   # (stage, case, response) -> ResponseSurface or GP
    solution: object = None                        # TargetSolution, None if no surface was fitted
    polynomials: dict = field(default_factory=dict)   # where a GP is the surrogate: its polynomial, for the ANOVA
    point_verified: bool = False                   # its solution was simulated and met every target already

    def files(self):
        """anova_<name>.csv of each polynomial, surrogate_<name>.json (kernel and noise) of
        each Gaussian process; a sequential stage's polynomials beside its GPs give its
        ANOVA."""
        surfaces = [*self.surfaces.items(), *self.polynomials.items()]
        names = surface_names([key for key, _ in surfaces])
        return {f"anova_{names[k]}.csv" if hasattr(s, "anova") else f"surrogate_{names[k]}.json":
                s.anova if hasattr(s, "anova") else s.to_dict() for k, s in surfaces}

    def pages(self, book, result):
        surface_pages(book, result, self)


def surface_names(keys) -> dict[tuple, str]:
    """'<stage>_<response>' for each surface key (stage, case, response), with the case
    before the response where it has conditions or another test of the stage gives the
    same response (three shear boxes' shear_strength: one file each)."""
    shared = Counter((stage, response) for stage, _, response in set(keys))   # a GP and its polynomial: one case
    out = {}
    for stage, case, response in keys:
        named = "[" in case or shared[stage, response] > 1
        slug = re.sub(r"[^A-Za-z0-9.=_-]+", "_", case).strip("_") + "_" if named else ""
        out[stage, case, response] = f"{stage}_{slug}{response}"
    return out


@dataclass(frozen=True)
class VerifyResult(StageResult):
    calibration: dict = field(default_factory=dict)   # calibration.json
    family: object = None                             # analysis.identification.Family, or None

    def files(self):
        return ({"calibration.json": self.calibration} if self.calibration else {}) | (
            {"family.csv": self.family.samples} if self.family is not None else {})


@dataclass(frozen=True)
class CampaignResult:
    """The results of a campaign's stages so far, in order; everything the next stage and
    the report writers read is derived from them."""
    campaign: object
    out: Path
    stages: tuple[StageResult, ...] = ()

    def then(self, result: StageResult) -> "CampaignResult":
        return dataclasses.replace(self, stages=self.stages + (result,))

    def of(self, kind: type) -> list:
        """The results of that kind (a StageResult subclass), in order."""
        return [r for r in self.stages if isinstance(r, kind)]

    def latest(self, kind: type):
        """The last result of that kind, or None."""
        done = self.of(kind)
        return done[-1] if done else None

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
        solved = [r for r in self.of(DesignResult) if r.solution is not None]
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
        return {k: s for r in self.of(DesignResult) for k, s in r.surfaces.items()}

    @property
    def polynomials(self) -> dict:
        """Polynomial surfaces fitted beside a stage's Gaussian processes, for their ANOVA:
        (stage, case, response) -> ResponseSurface."""
        return {k: s for r in self.of(DesignResult) for k, s in r.polynomials.items()}

    @property
    def calibration(self) -> dict:
        done = self.of(VerifyResult)
        return done[-1].calibration if done else {}

    @property
    def family(self):
        """The family of parameter sets the latest verified calibration leaves."""
        done = self.of(VerifyResult)
        return done[-1].family if done else None


class StageConfig(Strict):
    """An entry under `stages:`. Its kind declares what it needs (`needs`, read by
    validation, the stages' readiness and the stage conformance suite); `check` says what
    else bars it from following the stages before it."""

    #: stage kinds of which one must come before it ("design": any kind that `gives_point`)
    needs: ClassVar[tuple[str, ...]] = ()
    #: why, said when none does
    needs_why: ClassVar[str] = ""
    #: the first of `needs` must come just before it
    needs_adjacent: ClassVar[bool] = False
    #: it solves for, or steps toward, the calibration targets (a campaign needs one)
    solves: ClassVar[bool] = False
    #: its surrogates give the point a verify stage simulates
    gives_point: ClassVar[bool] = False
    #: the settings (beside `kind`) of a small entry of this kind, which the conformance
    #: suite (`dem_calib.testing`) runs on its funnel campaign
    example: ClassVar[dict] = {}

    def check(self, earlier: list["StageConfig"], n_parameters: int, active: int) -> int:
        """Raise ValueError if this stage cannot follow `earlier`; return how many factors
        are active after it (`active` before it, of `n_parameters` declared)."""
        return active

    @classmethod
    def satisfies(cls, need: str) -> bool:
        return cls.kind_name() == need or (need == "design" and cls.gives_point)

    @classmethod
    def kind_name(cls) -> str:
        return typing.get_args(cls.model_fields["kind"].annotation)[0]

    def missing(self, earlier: list["StageConfig"]) -> str | None:
        """What this stage needs and `earlier` lacks, in a sentence, or None."""
        if not self.needs:
            return None
        look = earlier[-1:] if self.needs_adjacent else earlier
        if any(type(s).satisfies(need) for s in look for need in self.needs):
            return None
        kinds = [k for n in self.needs for k, stage in REGISTRY.items() if stage.Config.satisfies(n)]
        names = kinds[0] if len(kinds) == 1 else f"{', '.join(kinds[:-1])} or {kinds[-1]}"
        where = "just before it" if self.needs_adjacent else "before it"
        return f"needs a {names} stage {where} ({self.needs_why})"


class Stage:
    """One stage of a campaign: `config` is its entry under `stages:` (a schema model),
    `index` its place in the list. Subclasses set `Config` (their entry's model, whose
    `kind` names them) and implement `run`."""
    kind: ClassVar[str]
    Config: ClassVar[type[StageConfig]]

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "Config" in cls.__dict__:
            cls.kind = cls.Config.kind_name()
            if cls.kind in REGISTRY:
                raise TypeError(f"stage kind {cls.kind!r} of {cls.__module__} is already "
                                f"{REGISTRY[cls.kind].__module__}'s")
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
