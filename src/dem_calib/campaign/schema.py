"""The campaign schema: a typed, validated campaign (pydantic v2) of materials, pair
values, calibrated parameters, bench tests, measurements, stages and the engine."""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, PrivateAttr, ValidationError, field_validator, model_validator

from ..benchtests import REGISTRY as BENCH_TESTS
from ..benchtests import SETTINGS_MODELS, responses_of
from ..benchtests.base import BenchTest
from ..execution.launcher import ENGINE_FAILURES
from ..materials import MIN_RESTITUTION, youngs_modulus
from ..measurements import Measurement, case_of
from ..source import Strict
from ..stages import REGISTRY as STAGES
from ..stages.advise import Candidate
from ..stages.base import StageConfig

PROPERTIES = ("restitution", "static_friction", "rolling_friction", "cohesion")
#: joins the model-level problems of one validation (config splits them again)
PROBLEMS_SEP = "\n"
#: the names a campaign and its levels may have, and the rule in words (config says it)
NAME_PATTERN = r"^[A-Za-z0-9_.-]+$"
PATTERN_WORDS = {NAME_PATTERN: "letters, digits, '_', '.', '-' only (no spaces)"}


class Material(Strict):
    """Intrinsic properties (SI). `radius` for particle materials only. The stiffness is
    `youngs_modulus` or `shear_modulus`, exactly one; the other follows from
    E = 2 G (1 + nu), and both are attributes. A dump holds `shear_modulus` only (decks take E
    from it, so a stored campaign renders the decks it ran), and a campaign that gives G and
    one that gives the E of that G are the same campaign."""
    density: float = Field(gt=0, description="kg/m3")
    poisson: float = Field(gt=0, lt=0.5)
    shear_modulus: float = Field(default=None, gt=0, description="Pa")    # type: ignore[assignment]
    youngs_modulus: float = Field(default=None, gt=0, exclude=True, description="Pa")  # type: ignore[assignment]
    radius: float | None = Field(default=None, gt=0, description="particle radius, m")

    @model_validator(mode="after")
    def _one_modulus(self):
        given = [f for f in ("youngs_modulus", "shear_modulus") if getattr(self, f) is not None]
        if len(given) != 1:
            raise ValueError("give youngs_modulus or shear_modulus (Pa), not both: the other follows "
                             "from E = 2 G (1 + nu)" if given else
                             "a stiffness is required: give youngs_modulus or shear_modulus (Pa)")
        if given == ["youngs_modulus"]:
            object.__setattr__(self, "shear_modulus", self.youngs_modulus / (2.0 * (1.0 + self.poisson)))
        else:
            object.__setattr__(self, "youngs_modulus", youngs_modulus(self.shear_modulus, self.poisson))
        return self


class Interaction(Strict):
    """Contact values of a material pair; a value listed under `parameters` is calibrated."""
    restitution: float = Field(gt=MIN_RESTITUTION, le=1, description="LIGGGHTS needs 0.05 < e <= 1")
    static_friction: float = Field(ge=0)
    rolling_friction: float = Field(ge=0)
    cohesion: float = Field(default=0.0, ge=0, description="cohesion energy density, J/m3")
    calibration: str | None = Field(default=None, description="the calibration.json the values were taken from")

    def values(self) -> dict[str, float]:
        """The contact values by property (campaign's rolling convention)."""
        return self.model_dump(exclude={"calibration"})


class Range(Strict):
    low: float
    high: float

    @model_validator(mode="after")
    def _ordered(self):
        if not self.low < self.high:
            raise ValueError(f"low ({self.low}) must be below high ({self.high})")
        return self


#: stage kind -> its config model (each declared in its stage's module, `stages/<kind>.py`)
STAGE_KINDS: dict[str, type[StageConfig]] = {kind: stage.Config for kind, stage in STAGES.items()}
Stage = Annotated[Union[tuple(STAGE_KINDS.values())], Field(discriminator="kind")]


class Engine(Strict):
    executable: str = "liggghts"
    mpi_ranks: int = Field(default=1, ge=1)
    timeout_s: float = Field(default=3600, gt=0)
    jobs: int = Field(default=2, ge=1)
    seed_set: int = Field(default=0, ge=0, le=10, description="another set of insertion seeds for every run "
                          "(the same campaign repeated with other seeds; 0: the default set)")
    retries: int = Field(default=1, ge=0, le=5,
                         description="runs again with a new seed after a failure that a seed can cause")
    retry_on: list[str] = Field(default=["lost_particles", "crash", "not_settled", "funnel_jammed", "short_insertion"],
                                description="failure kinds (of the engine or any bench test) to run again")

    @field_validator("retry_on")
    @classmethod
    def _known_failures(cls, kinds: list[str]):
        known = set(ENGINE_FAILURES).union(*(t.all_failures() for t in BENCH_TESTS.values()))
        for kind in kinds:
            if kind not in known:
                raise ValueError(f"unknown failure kind {kind!r}; one of {sorted(known)}")
        return kinds


class Level(Strict):
    """One moisture content the machine meets, with the readings measured at it: the
    campaign is calibrated at each level in turn (`dem-calib run`, out/levels/<name>/),
    every level sharing one run store, so a level starts from the runs of those before."""
    name: str = Field(pattern=NAME_PATTERN)
    moisture: float = Field(ge=0, description="water content, kg water per kg dry solids (0.09 for 9 %)")
    measurements: list[Measurement]

    @field_validator("moisture")
    @classmethod
    def _a_fraction(cls, v: float):
        if v > 1:
            raise ValueError(f"{v:g} kg/kg is over 1: moisture is a fraction of the dry mass; "
                             f"did you mean {v:g} % ({v / 100:g})?")
        return v


def _listed_raw(v) -> list:
    return v if isinstance(v, list) else []


class Campaign(Strict):
    name: str = Field(pattern=NAME_PATTERN)
    description: str = ""
    rolling_friction_convention: Literal["liggghts", "edem"] = "liggghts"
    materials: dict[str, Material]
    interactions: dict[str, Interaction]
    parameters: dict[str, Range]
    tests: dict[str, SETTINGS_MODELS]  # type: ignore[valid-type]
    measurements: list[Measurement]
    stages: list[Stage]   # may be empty: a campaign of bench tests to `simulate` one by one
    engine: Engine = Engine()
    #: moisture levels, each with its measurements (then `measurements` is empty)
    levels: list[Level] = []
    #: implausible (not impossible) values, "file:line: field: message" (set by the loader)
    _warnings: list[str] = PrivateAttr(default_factory=list)

    @property
    def warnings(self) -> list[str]:
        return self._warnings

    @field_validator("materials", "tests")
    @classmethod
    def _names(cls, v: dict):
        for name in v:
            if not name.replace("_", "").isalnum():
                raise ValueError(f"name {name!r} must be letters, digits and underscores")
        return v

    @model_validator(mode="after")
    def _consistent(self):
        """Every model-level problem at once (joined by PROBLEMS_SEP), in section order."""
        problems = self.problems()
        if problems:
            raise ValueError(PROBLEMS_SEP.join(problems))
        return self

    def problems(self, lenient: bool = False) -> list[str]:
        """Every model-level problem (references between sections, then the logic of the
        stages), each once. `lenient`: of a campaign `lenient_of` built, whose entries may
        be unvalidated: a check that fails on them gives nothing."""
        def each(check) -> list[str]:
            if not lenient:
                return check()
            try:
                return check()
            except Exception:                   # an unvalidated entry: its schema error says it
                return []
        problems = each(self._references)
        for prefix, view in self._views():
            problems += each(lambda: view._measurement_problems(prefix))
        if not problems:
            for _, view in self._views():
                problems += each(lambda: view._parameters_seen() + view._stage_order() + view._tolerance_units())
        return list(dict.fromkeys(problems))    # a level's repeats once

    @classmethod
    def lenient_of(cls, data: dict) -> "Campaign":
        """The campaign of `data` with each entry validated on its own, an entry that fails
        built unvalidated (`model_construct`) and one that cannot be built (no known
        template or kind) left out: the model-level checks then see every name while some
        entries have schema errors. Stages only when every one could be built."""
        from ..benchtests import REGISTRY

        def one(model, raw):
            if model is None or not isinstance(raw, dict):
                return None
            try:
                return model.model_validate(raw)
            except ValidationError:
                return model.model_construct(**raw)

        def named(section, model_of) -> dict:
            raw = data.get(section) if isinstance(data.get(section), dict) else {}
            return {k: e for k, v in raw.items() if (e := one(model_of(v), v)) is not None}

        def listed(rows, model_of) -> list:
            return [e for v in _listed_raw(rows) if (e := one(model_of(v), v)) is not None]

        def template(raw):
            bench = REGISTRY.get(raw.get("template")) if isinstance(raw, dict) else None
            return bench.Settings if bench else None

        def kind(raw):
            return STAGE_KINDS.get(raw.get("kind")) if isinstance(raw, dict) else None

        stages = listed(data.get("stages"), kind)
        levels = [Level.model_construct(**(v | {"measurements": listed(v.get("measurements"), lambda r: Measurement)}))
                  for v in _listed_raw(data.get("levels")) if isinstance(v, dict)]
        fields = {k: v for k, v in data.items() if k in cls.model_fields}
        return cls.model_construct(**fields | {
            "materials": named("materials", lambda v: Material),
            "interactions": named("interactions", lambda v: Interaction),
            "parameters": named("parameters", lambda v: Range),
            "tests": named("tests", template),
            "measurements": listed(data.get("measurements"), lambda v: Measurement),
            "stages": stages if len(stages) == len(_listed_raw(data.get("stages"))) else [],
            "engine": Engine(), "levels": levels})

    def _references(self) -> list[str]:
        """Pairs of declared materials, parameters of declared pairs, tests of declared
        materials, candidates and levels that name what exists."""
        problems: list[str] = []
        for pair in self.interactions:
            a, sep, b = pair.partition("-")
            if not sep or a not in self.materials or b not in self.materials:
                problems.append(f"interactions: pair {pair!r} must be <material>-<material> "
                                f"of {sorted(self.materials)}")
        for key, rng in self.parameters.items():
            pair, _, prop = key.rpartition(".")
            if pair not in self.interactions or prop not in PROPERTIES:
                problems.append(f"parameters: {key!r} must be <pair>.<property> with a pair of "
                                f"{sorted(self.interactions)} and a property of {list(PROPERTIES)}")
                continue
            lo_ok = {"restitution": rng.low > MIN_RESTITUTION, "cohesion": rng.low >= 0}.get(prop, rng.low >= 0)
            if not lo_ok or (prop == "restitution" and rng.high > 1):
                problems.append(f"parameters: {key}: range {rng.low}..{rng.high} is not physical "
                                f"for {prop}")
        for name, test in self.tests.items():
            for role, m in BENCH_TESTS[test.template].roles(test).items():
                if m not in self.materials:
                    problems.append(f"tests: {name}: {role} {m!r} is not a declared material")
        reduce = {name: getattr(test, "tangential_reduce", True) for name, test in self.tests.items()}
        first = next(iter(reduce), None)
        odd = [n for n, v in reduce.items() if v != reduce[first]]
        if odd:
            problems.append(f"tests: {odd[0]}: tangential_reduce: {str(reduce[odd[0]]).lower()} differs from "
                            f"{first}'s: one contact model serves every test of a campaign (its card holds one); "
                            "give every test the same tangential_reduce")
        return problems + self._candidates_known() + self._levels_apart()

    def unused(self) -> list[tuple[tuple, str]]:
        """(loc, warning) of every material and pair no bench test uses (an advise
        candidate's wall counts as used; a pair is used where a deck reads its values)."""
        materials = {c.wall for s in self.stages for c in getattr(s, "candidates", None) or []
                     if isinstance(c, Candidate) and c.wall}
        pairs: set[frozenset] = set()
        for test in self.tests.values():
            bench = BENCH_TESTS[test.template]
            roles = bench.roles(test)
            materials |= set(roles.values())
            read = BenchTest.contact_roles(bench, test) + bench.contact_roles(test)   # what the deck reads
            pairs |= {frozenset((roles[a], roles[b])) for a, b in read if a in roles and b in roles}
        out = [(("materials", name), f"material {name!r} is used by no test (a test's material or wall)")
               for name in self.materials if name not in materials]
        for pair in self.interactions:
            a, _, b = pair.partition("-")
            if frozenset((a, b)) not in pairs:
                out.append((("interactions", pair), f"pair {pair!r} is read by no test's deck (of the "
                            "materials and walls of its tests), so its values do nothing"))
        return out

    def _measured_contacts(self):
        """(bench test, its settings, pair as a frozenset, pair name) of every contact the
        decks of the measured targets' tests read."""
        targets = [m for m in self.measurements if m.target and not m.held_out]
        for name in dict.fromkeys(m.test for m in targets):
            test = self.tests[name]
            bench = BENCH_TESTS[test.template]
            roles = bench.roles(test)
            for a, b in bench.contact_roles(test):
                if a in roles and b in roles:
                    yield bench, test, frozenset((roles[a], roles[b])), f"{roles[a]}-{roles[b]}"

    def blind(self) -> list[tuple[tuple, str]]:
        """(loc, warning) of every calibrated parameter whose property no measured test that
        sees its pair answers to (`BenchTest.blind_to`): the measurements cannot inform it."""
        answered: dict[frozenset, set[str]] = {}
        for bench, _, pair, _ in self._measured_contacts():
            answered.setdefault(pair, set()).update(p for p in PROPERTIES if p not in bench.blind_to)
        out = []
        for key in self.parameters:
            pair, _, prop = key.rpartition(".")
            a, _, b = pair.partition("-")
            got = answered.get(frozenset((a, b)))
            if got is not None and prop not in got:
                out.append((("parameters", key), f"no measured test that sees the {pair} contact answers "
                            f"to {prop.replace('_', ' ')}, so the calibration keeps its declared value; measure "
                            "a test that does, or fix it under interactions"))
        return out

    def _measurement_problems(self, prefix: str = "measurements") -> list[str]:
        """Each measurement names a declared test, its settings and one of its responses,
        once; messages start with `prefix` (a level's measurements are under it)."""
        problems: list[str] = []
        seen_cases: dict = {}
        for i, m in enumerate(self.measurements):
            if m.test not in self.tests:
                problems.append(f"{prefix}: {i}: test {m.test!r} is not declared under tests "
                                f"({', '.join(sorted(self.tests))})")
                continue
            test = self.tests[m.test]
            unknown = set(m.conditions) - set(type(test).model_fields) - {"template", "material", "wall"}
            if unknown:
                problems.append(f"{prefix}: {i}: condition {sorted(unknown)[0]!r} of test {m.test!r} is "
                                f"not one of its settings {sorted(set(type(test).model_fields) - {'template'})}")
                continue
            try:
                type(test).model_validate(test.model_dump() | m.conditions)
            except ValidationError as exc:
                problems.append(f"{prefix}: {i}: conditions of test {m.test!r}: "
                                f"{exc.errors()[0]['msg']} ({exc.errors()[0]['loc'][0]})")
                continue
            known = responses_of(self.tests[m.test].template)
            if m.response not in known:
                problems.append(f"{prefix}: {i}: response {m.response!r} of test {m.test!r} "
                                f"must be one of {known}")
                continue
            key = (case_of(m), m.response)
            if key in seen_cases:
                problems.append(f"{prefix}: {i}: repeats measurement {seen_cases[key]} (test {m.test}, "
                                f"response {m.response}, same conditions): give one row per measurement, "
                                "repeats as its std and n")
            seen_cases.setdefault(key, i)
        return problems

    def _levels_apart(self) -> list[str]:
        """Levels have names and moisture contents of their own, and hold the measurements."""
        if not self.levels:
            return []
        out = []
        if self.measurements:
            out.append("measurements: a campaign with levels gives each level its measurements; "
                       "move these under a level")
        for what in ("name", "moisture"):
            seen: dict = {}
            for j, level in enumerate(self.levels):
                v = getattr(level, what)
                if v in seen:
                    out.append(f"levels: {j}: {what}: {v!r} is level {seen[v]}'s too")
                seen.setdefault(v, j)
        return out

    def _views(self) -> list[tuple[str, "Campaign"]]:
        """(message prefix, campaign) for each set of measurements: the campaign itself,
        or each level's campaign."""
        if not self.levels:
            return [("measurements", self)]
        return [(f"levels: {j}: measurements", self.at_level(j)) for j in range(len(self.levels))]

    def at_level(self, j: int) -> "Campaign":
        """The campaign calibrated at level j: its measurements, no levels, its name
        `<campaign>-<level>`, the level in its description."""
        level = self.levels[j]
        about = f"level {level.name}, moisture {level.moisture:g} kg/kg"
        return self.model_copy(update={"measurements": level.measurements, "levels": [],
                                       "name": f"{self.name}-{level.name}",
                                       "description": f"{self.description} ({about})" if self.description else about})

    def _candidates_known(self) -> list[str]:
        """An advise stage's candidates name a declared test or a library template, one of
        its responses, and a declared wall material."""
        out = []
        for i, stage in enumerate(self.stages):
            for j, c in enumerate(getattr(stage, "candidates", None) or []):
                if not isinstance(c, Candidate):
                    continue                     # the loop's effect names
                template = self.tests[c.test].template if c.test in self.tests else c.test
                where = f"stages: {i}: candidates: {j}:"
                if template not in BENCH_TESTS:
                    out.append(f"{where} test {c.test!r} is neither a test of the campaign "
                               f"({', '.join(sorted(self.tests))}) nor a bench test ({', '.join(sorted(BENCH_TESTS))})")
                elif c.response is not None and c.response not in responses_of(template):
                    out.append(f"{where} response {c.response!r} of {c.test!r} must be one of {responses_of(template)}")
                if c.wall is not None and c.wall not in self.materials:
                    out.append(f"{where} wall {c.wall!r} is not a declared material ({', '.join(sorted(self.materials))})")
        return out

    def _parameters_seen(self) -> list[str]:
        """Every calibrated parameter is felt by at least one measured test's deck; a
        rolling friction only where the pair's particles spin (a flexible flake's spheres
        do not: `fix nve`)."""
        targets = [m for m in self.measurements if m.target and not m.held_out]
        if not targets or not self.parameters:
            return []
        seen: set[frozenset] = set()
        spinning: set[frozenset] = set()
        names: list[str] = []
        for bench, test, pair, name in self._measured_contacts():
            seen.add(pair)
            names.append(name)
            if bench.spins(test):
                spinning.add(pair)
        out = []
        for key in self.parameters:
            pair = key.rpartition(".")[0]
            a, _, b = pair.partition("-")
            if key.endswith(".rolling_friction") and frozenset((a, b)) in seen - spinning:
                out.append(f"parameters: {key}: every measured test that sees the {pair} contact builds "
                           "flexible sheets, whose spheres do not spin (fix nve), so rolling friction does "
                           "nothing there: measure a test whose particles roll, or fix this value under "
                           "interactions")
            elif frozenset((a, b)) not in seen:
                measured = ", ".join(sorted(dict.fromkeys(m.test for m in targets)))
                out.append(f"parameters: {key}: no measured test sees the {pair} contact (the "
                           f"calibration targets are of {measured}, whose decks use "
                           f"{', '.join(dict.fromkeys(names))}): "
                           "measure a test that does, or fix this value under interactions")
        return out

    def _stage_order(self) -> list[str]:
        """Each stage has what it needs from the stages before it, and its measurements."""
        active, out = len(self.parameters), []
        has_targets = any(m.target and not m.held_out for m in self.measurements)
        for i, stage in enumerate(self.stages):
            if stage.solves and not has_targets:
                out.append(f"stages: {i}: {stage.kind}: needs a calibration target, and the campaign "
                           "has no measurement to solve for (every one is held_out or target: false, "
                           "or there are none)")
                break
            missing = stage.missing(self.stages[:i])
            if missing:
                out.append(f"stages: {i}: {stage.kind}: {missing}")
                break
            try:
                active = stage.check(self.stages[:i], len(self.parameters), active)
            except ValueError as exc:
                out.append(f"stages: {i}: {stage.kind}: {exc}")
                break
        return out

    def _tolerance_units(self) -> list[str]:
        """A stage's absolute tolerance is in the units of each reading it judges: refused
        where those readings (the measurements with no tolerance of their own) are in more
        than one unit."""
        out = []
        for i, stage in enumerate(self.stages):
            if getattr(stage, "tolerance", None) is None:
                continue
            units: dict[str, list[str]] = {}
            for m in self.measurements:
                if m.tolerance is None and m.tolerance_percent is None:
                    unit = BENCH_TESTS[self.tests[m.test].template].responses[m.response]
                    units.setdefault(unit, []).append(f"{m.test}.{m.response}")
            if len(units) > 1:
                listed = "; ".join(f"{unit}: {', '.join(names)}" for unit, names in units.items())
                out.append(f"stages: {i}: tolerance: {stage.tolerance:g} would be taken in the units of each "
                           f"reading, and the readings it judges are in {len(units)} units ({listed}): give "
                           "each measurement its own tolerance (in its units) or tolerance_percent, or give "
                           "the stage tolerance_percent")
        return out

    def pair_values(self) -> dict[str, dict[str, float]]:
        """Fixed contact values by pair, in LIGGGHTS' rolling-friction convention."""
        out = {}
        for pair, inter in self.interactions.items():
            vals = inter.values()
            vals["rolling_friction"] = self.to_liggghts_rolling(pair, vals["rolling_friction"])
            out[pair] = vals
        return out

    def to_liggghts_rolling(self, pair: str, value: float) -> float:
        """A rolling-friction value of this campaign's convention in LIGGGHTS' convention."""
        from ..materials import rolling_in
        return rolling_in(pair, value, self.rolling_friction_convention, "liggghts")
