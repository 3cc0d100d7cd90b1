"""Closing the loop as a stage: the calibrated model against every measurement, the
effect it lacks, and the recalibration with it (`closing_the_loop`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Literal

from pydantic import Field

from ..analysis.effects import EFFECTS
from .closing_the_loop import close_loop
from ..numbers import fmt, fmt_interval, significant, unit_of
from ..report.loop_plot import residual_plot
from ..report.pages import conditions_text, lines_page, status
from .base import CampaignResult, Stage, StageConfig, StageResult


@dataclass(frozen=True)
class LoopResult(StageResult):
    loop: dict = field(default_factory=dict)          # loop.json

    def files(self):
        return {"loop.json": self.loop} if self.loop else {}

    def pages(self, book, result):
        if self.loop:
            loop_pages(book, self.loop)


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


def loop_pages(book, loop: dict) -> None:
    """The loop's verdict, every candidate's score and the residuals before and after."""
    m = loop["misfit"]
    lines = [f"misfit of the calibrated model: chi2 = {significant(m['statistic'])} on {m['df']} df, p = {m['p']:.3g} "
             f"(alpha {loop['alpha']})", f"conclusion: {loop.get('conclusion', '')}", "",
             "candidate effects (score = misfit explained - 2 per added parameter):"]
    lines += [f"  {c['name']:14s} {c['parameter']:28s} explains {c['explained']:8.2f} of {c['chi2_declared_only']:.2f}"
              f"  p = {c['p']:.3g}  score {c['score']:8.2f}" for c in loop["candidates"]]
    recal = loop.get("recalibration")
    if recal:
        lines += ["", f"recalibrated with {loop['chosen']} among the factors: "
                  + ", ".join(f"{n} {lo:g}..{hi:g}" for n, (lo, hi) in recal["factors"].items())
                  + f"; {recal.get('design_points', 0)} design points"]
        lines += [f"  surface {k}: {v['runs']} runs, " + (f"R2 {v['r2']:.3f}" if v.get("r2") is not None else
                                                       f"Gaussian process, noise sd {v['noise_std']:.3g}")
              for k, v in recal.get("surfaces", {}).items()]
        lines += [f"  check {h['step']}: chi2 = {significant(h['misfit']['statistic'])} on {h['misfit']['df']} df, "
                  f"p = {h['misfit']['p']:.3g}" for h in loop["steps"]]
    lines += ["", "parameters before -> after:"]
    def value(k, v):
        return fmt(v, unit_of(k), True) if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)
    lines += [f"  {k:30s} {value(k, loop['parameters_before'][k]) if k in loop['parameters_before'] else '-'} -> "
              f"{value(k, v)}" for k, v in loop["parameters_after"].items()]
    intervals = (recal or {}).get("intervals") or {}
    if intervals:
        lines += ["", "95 % intervals after (the extended model's family):"]
        lines += [f"  {k:30s} {fmt_interval(p['interval_95'], unit_of(k))}  "
                  + status(p) for k, p in intervals.items()]
    for when in ("before", "after"):
        e = loop[f"error_{when}"]
        lines += ["", f"error {when}: RMS {e['rms_percent']:.2f}% (scaled {e['rms_z']:.2f}) on the calibration set"
                  + (f", RMS {e['rms_percent_held_out']:.2f}% held out" if e["rms_percent_held_out"] is not None else "")]
        lines += [f"  {p['test']}.{p['response']}" + (f" ({conditions_text(p['conditions'])})" if p['conditions'] else "")
                  + f": measured {p['measured']:.4g}, simulated "
                  + ("-" if p["simulated"] is None else f"{p['simulated']:.4g}, error {p['error_percent']:+.2f}%")
                  for p in e["per_measurement"]]
    lines_page(book, "Closing the loop", lines)
    book.save(residual_plot(loop), "loop_residuals")
