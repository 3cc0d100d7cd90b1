"""The advisor as a stage: which measurement to add so that the parameters the
calibration leaves unidentified are pinned (`analysis.discrimination`).

Candidate measurements (the campaign's declared tests that are not measured, the
unmeasured readings of the measured cases, the measured tests at the other conditions
their bench tests propose (another tube, lift speed, drum speed, orifice), and the
library's tests each bench test declares for (`BenchTest.advise_library`): the drum and
the discharge for the measured particle-wall pair, the slip and the drop on a plate of the
particle material itself when its particle-particle contact is calibrated, the shear box
when its cohesion is; or the campaign's own list) are simulated at members of the family
of the verified calibration (along its main direction and out along each other direction
it is thick in), with a few seeds each, and ranked.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from ..analysis.discrimination import advise, family_points, rank
from ..benchtests import REGISTRY, bench_test
from ..execution.runner import Job, Runner
from ..measurements import case_label, case_of
from ..numbers import fmt, unit_of
from ..report.layout import Sheet
from ..report.pages import settings_text, short
from ..source import Strict
from .base import CampaignResult, Stage, StageConfig, StageResult

#: seed indices of the advisor's runs
ADVISE_SEED_BASE = 500_000


def library(kind: str) -> tuple[str, ...]:
    """The bench tests the advisor proposes from its library in case `kind`
    (`BenchTest.advise_library`)."""
    return tuple(name for name, test in REGISTRY.items() if test.advise_library == kind)


def candidate_cases(campaign, config) -> tuple[dict, list[tuple[tuple, list[str]]]]:
    """(tests to add to the campaign, [(case, responses)]) of the candidates: the readings
    a lab takes (`BenchTest.readings`), or the response a candidate names. A library test
    takes the measured tests' contact model (rolling model, tangential_reduce)."""
    measured = {(case_of(m), m.response) for m in campaign.measurements}
    cases = [case_of(m) for m in campaign.measurements]
    pairs = sorted({(campaign.tests[c[0]].material, campaign.tests[c[0]].wall) for c in cases})
    extra, out = {}, []
    first = campaign.tests[cases[0][0]] if cases else None      # the contact model the calibration ran
    model = {k: getattr(first, k) for k in ("rolling_model", "tangential_reduce")} if first else {}

    def library_test(template, material, wall):
        name = f"advise_{template}" if [(material, wall)] == pairs else f"advise_{template}_{material}_{wall}"
        if name not in campaign.tests:
            extra[name] = bench_test(template).Settings(template=template, material=material, wall=wall, **model)
        return name

    if config.candidates is not None:
        for cand in config.candidates:
            name = cand.test if cand.test in campaign.tests else \
                library_test(cand.test, pairs[0][0], cand.wall or pairs[0][1])
            responses = [cand.response] if cand.response else list(bench_test((campaign.tests | extra)[name].template).readings)
            out.append(((name, tuple(sorted(cand.conditions.items()))), responses))
        return extra, out
    for case in dict.fromkeys(cases):
        test = campaign.tests[case[0]]
        out.append((case, [r for r in bench_test(test.template).readings if (case, r) not in measured]))
        out += [(variant, list(bench_test(test.template).readings)) for variant in variants(test, case)
                if variant not in cases]
    measured_tests = {c[0] for c in cases}
    for name, test in campaign.tests.items():
        if name not in measured_tests:
            out.append(((name, ()), list(bench_test(test.template).readings)))
    spheres = all(getattr(campaign.tests[c[0]], "flake", None) is None for c in cases)
    declared = {t.template for t in campaign.tests.values()}
    for material, wall in pairs if spheres else []:
        cohesive = f"{material}-{material}.cohesion" in campaign.parameters
        for template in library("pair") + (library("cohesion") if cohesive else ()):
            if template not in declared:
                out.append(((library_test(template, material, wall), ()), list(bench_test(template).readings)))
    calibrated = {key.rpartition(".")[0] for key in campaign.parameters}
    for material in sorted({m for m, _ in pairs}) if spheres else []:
        if f"{material}-{material}" in calibrated:
            for template in library("itself"):
                out.append(((library_test(template, material, material), ()), list(bench_test(template).readings)))
    return extra, [(case, responses) for case, responses in out if responses]


def variants(test, case: tuple) -> list[tuple]:
    """The measured `case` at the other conditions its bench test proposes
    (`advise_variants`), each a valid setting of the test."""
    out = []
    conditions = dict(case[1])
    for setting, factors in bench_test(test.template).advise_variants.items():
        now = conditions.get(setting, getattr(test, setting))
        for factor in factors:
            changed = conditions | {setting: float(f"{now * factor:.6g}")}
            try:
                type(test).model_validate(test.model_dump() | changed)
            except ValueError:                   # pydantic's ValidationError is one
                continue
            out.append((case[0], tuple(sorted(changed.items()))))
    return out


class Candidate(Strict):
    """A measurement the advisor may propose: a bench test of the campaign (or of the
    library, by template name, for the campaign's particle material on its wall, or on
    `wall`: the particle material itself for a plate of its own grains), one of its
    responses (default every one), and conditions that set its settings."""
    test: str
    response: str | None = None
    conditions: dict[str, float | int | str] = Field(default_factory=dict)
    wall: str | None = Field(default=None, description="a library test's wall material")


@dataclass(frozen=True)
class AdviceResult(StageResult):
    advice: dict = field(default_factory=dict)        # advise.json

    def files(self):
        return {"advise.json": self.advice} if self.advice else {}

    def pages(self, book, result):
        if self.advice:
            advice_page(book, self.advice)


class AdviseStage(StageConfig):
    """The measurement that breaks the family: candidate measurements simulated at points
    spread along the family of parameter sets the verified calibration leaves, ranked by
    their span along it against seed noise and the interval widths they would leave."""
    kind: Literal["advise"]
    needs: ClassVar[tuple[str, ...]] = ("verify",)
    needs_why: ClassVar[str] = "the family of the verified calibration"
    example: ClassVar[dict] = {"candidates": [{"test": "funnel", "response": "height_angle",
                                            "conditions": {"plate_radius": 0.025}}]}
    candidates: list[Candidate] | None = Field(default=None, description="default: every declared test not "
                                               "measured, every unmeasured response of the measured cases, and "
                                               "the library's drum and discharge tests for the measured pair")
    seeds: int = Field(default=2, ge=2, le=10, description="seed replicates per candidate and point")
    lab_repeats: int | None = Field(default=None, ge=1, le=100, description="the lab's repeats of a candidate "
                                    "reading, whose mean the widths are predicted for (default: the median n of "
                                    "the campaign's measurements, 1 where none is given)")
    points: int = Field(default=3, ge=2, le=7, description="points along the family's main direction "
                        "(and one more out along each other direction it is thick in)")


class Advise(Stage):
    Config = AdviseStage

    def not_ready(self, before: CampaignResult) -> str | None:
        return None if before.family is not None else "no family of a verified calibration before it; nothing to advise"

    def run(self, runner, before: CampaignResult) -> AdviceResult:
        campaign, cfg, fam, space = runner.campaign, self.config, before.family, before.space
        extra, cases = candidate_cases(campaign, cfg)
        extended = campaign.model_copy(update={"tests": campaign.tests | extra})
        sub = Runner(extended, runner.out, runner.executor, runner.launcher, runner.progress)
        coded = fam.coded()
        points = family_points(coded, np.linspace(0.05, 0.95, cfg.points))
        values = [space.values(p) for p in points]
        jobs = [Job({"stage": self.name, "point": i, "replicate": r, "candidate": case_label(case)} | v,
                    v, case, ADVISE_SEED_BASE + r)
                for case, _ in cases for i, v in enumerate(values) for r in range(cfg.seeds)]
        runs = sub.run_jobs(self.name, jobs)
        params = before.calibration["parameters"]
        chosen = np.array([params[n]["coded"] for n in space.names], dtype=float)
        actual = fam.samples[list(space.names)]
        repeats = cfg.lab_repeats or int(np.median([m.n or 1 for m in campaign.measurements]))
        ranked = []
        for case, responses in cases:
            label = case_label(case)
            done = runs[(runs.candidate == label) & (runs.status == "done")]
            for response in responses:
                col = f"resp_{response}"
                if col not in done or done[col].notna().sum() < 2:
                    continue
                per_point = [done[done.point == i][col].dropna().to_numpy() for i in range(len(points))]
                ranked.append(advise(coded, actual, chosen, {"test": case[0], "response": response,
                                                             "conditions": dict(case[1]), "runs": per_point},
                                     points, repeats=repeats))
        ranked = rank(ranked)
        advice = {"family_points": [{n: round(float(x), 6) for n, x in v.items() if n in space.names} for v in values],
                  "lab_repeats": repeats,
                  "unidentified": list(before.calibration.get("unidentified", [])),
                  "candidates": [a.to_dict() | {"rank": i + 1, "template": extended.tests[a.test].template,
                                                "material": extended.tests[a.test].material,
                                                "wall": extended.tests[a.test].wall}
                                 for i, a in enumerate(ranked)],
                  "advice": sentence(ranked, before.calibration.get("unidentified", []),
                                     {n: f"the {t.template} test of {t.material} on {t.wall}" for n, t in extra.items()})
                  + bounds_sentence(params)}
        runner.progress.log(f"{self.name}: {advice['advice']}")
        return AdviceResult(self.name, runs, before.space_now, advice)


def bounds_sentence(params: dict) -> str:
    """'; first widen the range of ...' for calibrated values on a bound of their range or
    intervals cut by one: a measurement cannot pin what the range cuts off."""
    at = [n for n, p in params.items() if (p.get("on_bound") or p.get("cut_by_bound")) and not p.get("screened_out")]
    return (f"; but first widen the range of {', '.join(at)}: the calibrated value or its interval ends on a "
            "bound of its range, so the family there is cut by the range, not by the measurements") if at else ""


def sentence(ranked: list, unidentified: list[str], library: dict[str, str] | None = None) -> str:
    """What to measure next, in a sentence; `library` names the tests the advisor added."""
    if not ranked:
        return "no candidate measurement could be simulated"
    best = ranked[0]
    test = (library or {}).get(best.test)
    what = (f"{best.response} in {test}" if test else f"{best.test}.{best.response}") + \
        (f" at {settings_text(best.conditions)}" if best.conditions else "")
    narrowed = ", ".join(f"{n} from {fmt(best.width_before[n], unit_of(n), True)} to "
                         f"{fmt(best.width_after[n], unit_of(n), True)}" for n in best.pins)
    if not best.pins:
        return (f"no candidate pins {', '.join(unidentified) or 'a parameter'}: the best, {what}, moves "
                f"{best.z_span:.1f} times its seed noise along the family; measure at other conditions or another test")
    return (f"measure {what} next: along the family of equally fitting parameter sets it moves "
            f"{best.z_span:.1f} times its seed noise, and measured it would narrow the 95 % intervals of {narrowed}")


def advice_page(book, advice: dict) -> None:
    """What to measure next, and for the leading candidates their span along the family
    and the 95 % interval widths they would leave (now -> after)."""
    cands = advice["candidates"]
    names = list(cands[0]["width_before"]) if cands else []
    sheet = Sheet(book, "What to measure next", "advice")
    sheet.para(advice["advice"])
    sheet.para("Unidentified now: " + (", ".join(advice["unidentified"]) or "none") + ".")
    sheet.para("z_span: the reading's span along the family over its seed standard deviation; widths: the "
               "95 % interval now -> if the lab measured the reading.", size=7.5)
    units = {n: unit_of(n) for n in names}
    header = ["", "test", "conditions", "reading", "z_span"] + [
        f"{short(n).split(' ')[-1]} width" + (f" ({units[n]})" if units[n] not in ("", "1") else "") for n in names]
    rows = [[str(c["rank"]), c["test"].removeprefix("advise_"),
             settings_text(c["conditions"]),
             c["response"], f"{c['z_span']:.1f}"]
            + [f"{fmt(c['width_before'][n], units[n])} -> {fmt(c['width_after'][n], units[n])}" for n in names]
            for c in cands[:40]]
    sheet.table(header, rows, [0.04, 0.16, 0.15, 0.17, 0.06] + [min(0.14, 0.4 / max(1, len(names)))] * len(names),
                size=7,
                align=["right", "left", "left", "left", "right"] + ["right"] * len(names))
    if len(cands) > 40:
        sheet.para(f"... {len(cands) - 40} more in advise.json", size=7.5)
    sheet.close()
