"""The bench-test contract: what every bench test declares and does.

A bench test is a template plus a parser, as ASE's file-I/O calculators are: it says what
to write into a run directory (`build`, rendered by `files`) and what to read back from a
finished one (`parse`). It never launches anything; how LIGGGHTS runs on this machine is
the launcher's business (`execution.launcher`). A subclass with a `name` registers itself;
the conformance suite (`dem_calib.testing.bench_test_checks`) checks a test against this
contract, and that its defaults give no `geometry_warnings` for a 1 mm-radius soil.

Adding a bench test: its module here (a `TestSettings` subclass and a `BenchTest`
subclass), its template `templates/<name>.j2`, a campaign that uses it and its real-binary
test. Nothing else needs to know it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Literal, final

from pydantic import BaseModel, ConfigDict, Field, model_serializer

from ..decks.render import render
from .common import Contact, InvalidReading, RunFailed, contact

#: test name -> the bench test (every subclass of BenchTest with a name)
REGISTRY: dict[str, "BenchTest"] = {}

#: units of responses, by the words their names use; a response's unit is declared with it
DEG, M, S, N, NM, ONE, COUNT = "deg", "m", "s", "N", "N m", "1", "count"
KG_S, KG_M3, PA = "kg/s", "kg/m3", "Pa"

#: failure kinds every parser may raise (a test adds its own in `failures`)
COMMON_FAILURES = {"missing_output": "an output file the parser needs is absent or short",
                   "invalid_reading": "a reading failed one of the test's validity conditions (the reason names "
                                      "it, its numbers and what to change)"}
#: the failure of a test that inserts its grains at random (`insert/pack` places fewer
#: than asked, silently, when they do not fit)
SHORT_INSERTION = {"short_insertion": "insertion placed under 95 % of the grains"}


class TestSettings(BaseModel):
    """Settings shared by every bench test: the test's template, which material is tested
    against which wall, and the rolling-resistance model."""
    model_config = ConfigDict(extra="forbid", frozen=True)
    __test__ = False                    # not a pytest class
    material: str
    wall: str = "steel"
    rolling_model: Literal["epsd2", "cdt"] = Field(default="epsd2", description="rolling resistance model")
    tangential_reduce: bool = Field(default=True, description=(
        "with SJKR cohesion, LIGGGHTS' `tangential_reduce`: true (on) takes the Coulomb limit from the "
        "normal force net of the cohesive pull, so cohesion adds no friction; false (off, LIGGGHTS' own "
        "default) from the elastic force, so friction holds the cohesive load too, as Mohr-Coulomb's c "
        "supposes (a shear box then reads cohesion)"))
    #: settings added after runs were first keyed, with the value that means "as before":
    #: at that value they are left out of the dump, so of the run key, and campaigns from
    #: before keep their finished runs (a test's own, beside SHARED_KEYLESS)
    KEYLESS_DEFAULTS: ClassVar[dict] = {}
    SHARED_KEYLESS: ClassVar[dict] = {"tangential_reduce": True}

    @model_serializer(mode="wrap")
    def _earlier_runs_keep_their_keys(self, handler):
        out = handler(self)
        for name, value in (self.SHARED_KEYLESS | self.KEYLESS_DEFAULTS).items():
            if out.get(name, value) == value:
                out.pop(name, None)
        return out


class MissingInteraction(ValueError):
    """A deck needs the contact values of a material pair the campaign does not declare."""


@dataclass(frozen=True)
class DeckInputs:
    """What a deck is built from besides the test's settings: the materials by role
    (`material`, `wall`, and any other role the test declares), their declared pair values
    by pair name (LIGGGHTS' rolling convention) and the run's three prime seeds."""
    names: dict[str, str]                 # role -> material name
    materials: dict[str, Any]             # role -> config.Material
    pair_values: dict[str, dict]          # '<a>-<b>' -> {restitution, static_friction, ...}
    seeds: tuple[int, int, int]

    @property
    def material(self):
        return self.materials["material"]

    def pair(self, a: str, b: str) -> dict:
        """Pair values between the materials of roles a and b (either order)."""
        x, y = self.names[a], self.names[b]
        for name in (f"{x}-{y}", f"{y}-{x}"):
            if name in self.pair_values:
                return self.pair_values[name]
        raise MissingInteraction(f"no interaction declared between {x} and {y} (add {x}-{y} under interactions)")

    def contact(self, particle: str = "material", wall: str = "wall", wall_wall: str | None = None) -> Contact:
        """The two-type contact table of `particle` grains against `wall` (wall-wall values:
        the pair of `wall_wall` with itself if given; they never act). A wall of the grains'
        own material (a plate of the soil) stands for a surface of such grains: LIGGGHTS
        limits a wall contact's rolling torque by mu_r |Fn| R, a contact of two equal grains
        by mu_r |Fn| R/2, so the wall takes half the pair's rolling value, the torque of a
        grain on grains."""
        ww = self.pair(wall_wall, wall_wall) if wall_wall else None
        pw = self.pair(particle, wall)
        if self.names[particle] == self.names[wall]:
            pw = pw | {"rolling_friction": pw["rolling_friction"] / 2.0}
        return contact(self.materials[particle], self.materials[wall], self.pair(particle, particle), pw, ww)


class BenchTest:
    """A bench test. Subclasses set the class attributes and implement `build` and `parse`."""
    #: registry key, template name (`templates/<name>.j2`) and `template:` in campaign files
    name: ClassVar[str]
    #: its settings model (a TestSettings with `template: Literal[name]`)
    Settings: ClassVar[type[TestSettings]]
    #: response name -> unit (SI; "deg" for angles, "1" for ratios, "count")
    responses: ClassVar[dict[str, str]]
    #: the responses a lab reads with a number, the advisor's candidates; the others are
    #: flags and diagnostics of the simulation (a grain count, a settle time, a yes/no)
    readings: ClassVar[tuple[str, ...]]
    #: settings naming a material, besides `material` and `wall` (e.g. a buried film)
    extra_roles: ClassVar[tuple[str, ...]] = ()
    #: failure kinds its parser raises (RunFailed.kind) -> what they mean
    failures: ClassVar[dict[str, str]] = {}
    #: validity conditions of its readings, checked by `parse` (InvalidReading(name, numbers)):
    #: name -> "<what the reading requires>; <what to change when it fails>"
    validity: ClassVar[dict[str, str]] = {}
    #: the deck has no random insertion: seed replicates are identical runs
    deterministic: ClassVar[bool] = False
    #: contact properties its readings do not answer to (a quasi-static slip and
    #: restitution): a parameter only such tests see is warned of by `validate` and held
    #: at its declared value by the verification (`stages.verify.uninformed`)
    blind_to: ClassVar[tuple[str, ...]] = ()
    #: other conditions the advisor tries this test at: setting -> factors on its value
    #: (a lab repeats a test with another tube, lift speed, drum speed or orifice)
    advise_variants: ClassVar[dict[str, tuple[float, ...]]] = {}
    #: when the advisor proposes the test from its library for a measured material: "pair"
    #: (for each measured particle-wall pair), "itself" (on a plate of the material, when
    #: its particle-particle contact is calibrated), "cohesion" (when its particle-particle
    #: cohesion is calibrated, with the measured pair's wall); None: never
    advise_library: ClassVar[Literal["pair", "itself", "cohesion"] | None] = None
    #: the `dem-calib measure` reduction whose rows are this test's measurements ("slip",
    #: "roll", "collision", "shear"), and its lab inputs that are this test's responses
    #: beside the reduction's results (option -> response)
    lab_reduction: ClassVar[str | None] = None
    lab_inputs: ClassVar[dict[str, str]] = {}
    #: named settings over the defaults that build another kind of deck (a flake, a sheet),
    #: for a 1 mm material: the conformance suite renders each of them as it does the defaults
    deck_variants: ClassVar[dict[str, dict]] = {}

    #: the package whose `templates/` holds `<name>.j2`: the defining module's top package
    #: (dem_calib, or a lab's own, registered through the `dem_calib.bench_tests` entry points)
    template_package: ClassVar[str] = "dem_calib"

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        cls.template_package = cls.__dict__.get("template_package") or cls.__module__.partition(".")[0]
        if "read" in cls.__dict__:
            raise TypeError(f"{cls.__name__} overrides BenchTest.read: implement parse instead")
        if "name" in cls.__dict__:
            if cls.name in REGISTRY:
                raise TypeError(f"bench test {cls.name!r} of {cls.__module__} is already "
                                f"{type(REGISTRY[cls.name]).__module__}'s")
            REGISTRY[cls.name] = cls()

    def roles(self, s: TestSettings) -> dict[str, str]:
        """role -> material name of a test's settings."""
        out = {"material": s.material, "wall": s.wall}
        return out | {r: getattr(s, r) for r in self.extra_roles if getattr(s, r, None) is not None}

    def spins(self, s: TestSettings) -> bool:
        """Whether the test's particles spin, so that rolling friction acts on them: not a
        flexible flake's spheres (`fix nve`)."""
        flake = getattr(s, "flake", None)
        return not (flake is not None and flake.flexible)

    def contact_roles(self, s: TestSettings) -> list[tuple[str, str]]:
        """Role pairs whose contact values the deck's grains feel (which calibrated
        parameters a measurement of this test can see): the grains among themselves and
        against the wall, and any other role among itself and against both."""
        out = [("material", "material"), ("material", "wall")]
        for r in self.extra_roles:
            if getattr(s, r, None) is not None:
                out += [(r, r), (r, "material"), (r, "wall")]
        return out

    def geometry_warnings(self, s: TestSettings, material) -> list[tuple[str, str]]:
        """Before any run: the readings its geometry likely cannot give, estimated from the
        settings and the material (`schema.Material`, with a grain radius) — a heap a few
        grains high, a bed that slips, an orifice that jams. (setting, message) pairs, each
        message with its numbers and what to change; none by default. `validate` warns of
        them at the setting's line (`geometry.geometry_findings`; the shared thresholds are
        in `geometry`); what `build` refuses stays its ValueError, and what a finished run
        shows is `validity`'s."""
        return []

    def build(self, s: TestSettings, inputs: DeckInputs) -> tuple[dict, dict[str, str]]:
        """The deck's template context (numbers and allowed words only) and its mesh files;
        a ValueError when the settings describe an impossible geometry."""
        raise NotImplementedError

    def parse(self, run_dir: Path, s: TestSettings) -> dict[str, float]:
        """Responses of a finished run; RunFailed (a kind of `failures`) when it has none,
        InvalidReading (a condition of `validity`) when a reading is not a measurement."""
        raise NotImplementedError

    @final
    def read(self, run_dir: Path, s: TestSettings) -> dict[str, float]:
        """What the engine calls: `parse`, held to the shared contract, so that no output
        becomes a result silently. An InvalidReading gets its condition's remedy in its
        reason; a condition the test does not declare, a key that is not a declared
        response, a value that is not a finite float and any other exception of the parser
        are `parse_error` (a bug, or an output it cannot read)."""
        try:
            out = self.parse(run_dir, s)
        except InvalidReading as exc:
            if exc.condition not in self.validity:
                raise RunFailed("parse_error", f"{self.name} raised the undeclared validity condition "
                                f"{exc.condition!r}: {exc.detail}") from None
            raise InvalidReading(exc.condition, exc.detail, remedy(self.validity[exc.condition])) from None
        except RunFailed:
            raise
        except Exception as exc:
            raise RunFailed("parse_error", f"{type(exc).__name__}: {exc}") from None
        if not isinstance(out, dict):
            raise RunFailed("parse_error", f"{self.name}'s parser returned {type(out).__name__}, not a dict")
        for key, value in out.items():
            if key not in self.responses:
                raise RunFailed("parse_error", f"{key!r} is not a response of {self.name}")
            if not isinstance(value, float) or not math.isfinite(value):
                raise RunFailed("parse_error", f"{key} = {value!r} is not a finite float")
        return {key: float(value) for key, value in out.items()}

    def heap(self, run_dir: Path, s: TestSettings):
        """The settled heap (`responses.angle_of_repose.HeapAngle`) for the report, or None
        for a test that builds no heap."""
        return None

    def files(self, s: TestSettings, inputs: DeckInputs) -> dict[str, str]:
        """Every input file of a run: the rendered, linted deck and the meshes."""
        context, meshes = self.build(s, inputs)
        return {"in.deck": render(self.name, context, self.template_package)} | meshes

    def all_failures(self) -> dict[str, str]:
        return COMMON_FAILURES | self.failures


def remedy(sentence: str) -> str:
    """What to change, of a validity sentence: the part after its first '; '."""
    return sentence.split("; ", 1)[-1]
