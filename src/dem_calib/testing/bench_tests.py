"""The bench-test conformance suite: every check a registered bench test passes, callable
from a lab's own tests for its own device, as scikit-learn's `check_estimator` is.

    @pytest.mark.parametrize("check", bench_test_checks("vane"), ids=str)
    def test_vane_conforms(check, tmp_path):
        check(tmp_path)

Each check takes an empty folder and raises AssertionError saying what is wrong. None
runs LIGGGHTS: decks are rendered and linted, and damaged outputs are written into a run
folder and judged as the engine judges a finished run.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from pydantic import TypeAdapter, ValidationError

from ..benchtests import REGISTRY, SETTINGS_MODELS, bench_test
from ..benchtests.base import BenchTest, DeckInputs, TestSettings
from ..benchtests.common import RunFailed
from ..decks.render import DeckError, lint
from ..execution.launcher import Outcome
from ..execution.run import judge
from ..execution.runspec import RunSpec
from ..campaign.schema import Campaign, Material
from .malformed import malformed_runs, outputs

SOIL = Material(density=1610, poisson=0.36, shear_modulus=1.0e6, radius=0.001)
STEEL = Material(density=7850, poisson=0.30, shear_modulus=7.9e10)
FILM = Material(density=920, poisson=0.40, shear_modulus=1.2e8, radius=0.001)
MATERIALS = {"soil": SOIL, "steel": STEEL, "film": FILM}
PAIR = {"restitution": 0.5, "static_friction": 0.5, "rolling_friction": 0.2, "cohesion": 0.0}
INJECTED = "epsd2\nshell touch PWNED"
#: words a data file (`read_data`) may hold besides numbers
DATA_WORDS = {"atoms", "bonds", "atom", "bond", "types", "xlo", "xhi", "ylo", "yhi", "zlo", "zhi", "Atoms", "Bonds"}
#: responses that are diagnostics of the simulation, never a lab's reading
DIAGNOSTICS = {"particles_on_plate", "settle_time", "clears_plate", "rolled", "frames", "particles"}


@dataclass(frozen=True)
class Check:
    """One check of one bench test (or stage kind): `check(folder)` raises AssertionError
    if the part fails it; str() is its name, for test ids."""
    name: str
    run: Callable[[Path], None]

    def __call__(self, folder: Path) -> None:
        self.run(Path(folder))

    def __str__(self) -> str:
        return self.name


def defaults(name: str) -> TestSettings:
    """The test's settings from its template and material alone."""
    return REGISTRY[name].Settings(template=name, material="soil")


def variant(name: str, label: str | None) -> TestSettings:
    """The defaults, or the test's named deck variant over them."""
    s = defaults(name)
    return s if label is None else REGISTRY[name].Settings.model_validate(
        s.model_dump() | REGISTRY[name].deck_variants[label])


def inputs(test: BenchTest, s: TestSettings, seed_index: int = 0) -> DeckInputs:
    """Deck inputs of soil, steel and film, every pair at PAIR."""
    names = test.roles(s)
    pairs = {f"{a}-{b}": dict(PAIR) for a in MATERIALS for b in MATERIALS}
    seeds = (10007 + 6 * seed_index, 10009 + 6 * seed_index, 10037 + 6 * seed_index)
    return DeckInputs(names, {r: MATERIALS[m] for r, m in names.items()}, pairs, seeds)


def deck_files(name: str, label: str | None = None, seed_index: int = 0) -> dict[str, str]:
    test = bench_test(name)
    s = variant(name, label)
    return test.files(s, inputs(test, s, seed_index))


def _raises(kind: type[Exception], call: Callable, *args) -> Exception:
    try:
        call(*args)
    except kind as exc:
        return exc
    raise AssertionError(f"{getattr(call, '__qualname__', call)} did not raise {kind.__name__}")


def named_by_its_template(name: str, folder: Path) -> None:
    """The registry key is the test's name and its settings' template literal."""
    test = bench_test(name)
    assert test.name == name, test.name
    assert typing.get_args(test.Settings.model_fields["template"].annotation) == (name,)
    assert issubclass(test.Settings, TestSettings)


def settings_from_template_and_material(name: str, folder: Path) -> None:
    """Settings from template and material alone, with the shared ones; the union of every
    test's settings knows them."""
    s = defaults(name)
    assert "rolling_model" in s.model_dump()
    assert TypeAdapter(SETTINGS_MODELS).validate_python(s.model_dump() | {"template": name}) == s


def accepted_by_a_campaign(name: str, folder: Path) -> None:
    c = Campaign.model_validate({
        "name": "conformance", "materials": {k: m.model_dump() for k, m in MATERIALS.items()},
        "interactions": {"soil-soil": PAIR, "soil-steel": PAIR}, "parameters": {},
        "tests": {name: {"template": name, "material": "soil"}}, "measurements": [], "stages": []})
    assert list(c.tests) == [name]


def empty_folder_is_missing_output(name: str, folder: Path) -> None:
    err = _raises(RunFailed, bench_test(name).parse, folder, defaults(name))
    assert err.kind == "missing_output", err.kind


def responses_have_units_and_failures_meanings(name: str, folder: Path) -> None:
    test = bench_test(name)
    assert test.responses and all(isinstance(u, str) and u for u in test.responses.values()), test.responses
    assert "missing_output" in test.all_failures()
    assert all(isinstance(m, str) and m for m in test.all_failures().values())


def injected_text_is_refused(name: str, folder: Path) -> None:
    """Each string setting either refuses LIGGGHTS commands (validation) or never puts
    them in the deck."""
    test = bench_test(name)
    s = defaults(name)
    roles = {"material", "wall", "template", *test.extra_roles}
    strings = [k for k, v in s.model_dump().items() if isinstance(v, str) and k not in roles]
    assert "rolling_model" in strings
    for key in strings:
        try:
            bad = test.Settings.model_validate(s.model_dump() | {key: INJECTED})
        except ValidationError:
            continue
        _raises(DeckError, test.files, bad, inputs(test, bad))


def keyless_defaults_keep_the_run_key(name: str, folder: Path) -> None:
    """A setting added after runs were keyed is left out of the dump at its 'as before'
    value, so the run key of a campaign that never set it is unchanged."""
    test = bench_test(name)
    s = defaults(name)
    dump = s.model_dump()
    assert not set(test.Settings.KEYLESS_DEFAULTS) & set(dump)
    spec = RunSpec(name, name, test.files(s, inputs(test, s)), dump, 10007, "v")
    again = test.Settings.model_validate(dump)
    assert RunSpec(name, name, test.files(again, inputs(test, again)), again.model_dump(), 10007, "v").key == spec.key


def validity_conditions_declared(name: str, folder: Path) -> None:
    """Each condition: a name and one sentence, what the reading requires; what to change."""
    test = bench_test(name)
    assert test.validity, "no validity conditions"
    for condition, sentence in test.validity.items():
        requires, change = sentence.split("; ", 1)
        assert condition.isidentifier() and requires.strip() and change.strip(), (condition, sentence)
    assert "invalid_reading" in test.all_failures()


def readings_a_lab_takes(name: str, folder: Path) -> None:
    """The advisor's candidates: declared responses a lab reads with a number, never a
    count of simulated grains, a settle time or a yes/no flag."""
    test = bench_test(name)
    assert test.readings and len(set(test.readings)) == len(test.readings), test.readings
    assert set(test.readings) <= set(test.responses), test.readings
    assert not set(test.readings) & DIAGNOSTICS and all(test.responses[r] != "count" for r in test.readings)


def lab_reduction_of_its_own(name: str, folder: Path) -> None:
    """`dem-calib measure` finds a reduction's bench test by the test's `lab_reduction`;
    its `lab_inputs` are readings of the test, and no other test claims the reduction."""
    from ..campaign.lab_readings import lab_bench
    test = bench_test(name)
    assert set(test.lab_inputs.values()) <= set(test.readings), test.lab_inputs
    assert not test.lab_inputs or test.lab_reduction
    if test.lab_reduction:
        assert lab_bench(test.lab_reduction) is test
        others = [t.name for t in REGISTRY.values() if t.lab_reduction == test.lab_reduction]
        assert others == [name], others


def defaults_give_their_readings(name: str, folder: Path) -> None:
    """For a 1 mm-radius soil the test's estimate before a run (`geometry_warnings`) does
    not say that its default geometry cannot give its readings."""
    found = bench_test(name).geometry_warnings(defaults(name), SOIL)
    assert found == [], found


def malformed_outputs_cover_the_deck(name: str, folder: Path) -> None:
    deck = deck_files(name)["in.deck"]
    assert outputs(deck), "the deck writes no output file the suite can damage"
    assert len(malformed_runs(deck)) >= 6


def renders_a_clean_deck(name: str, label: str | None, folder: Path) -> None:
    """A lint-clean deck, no template syntax left, and besides it only meshes and data
    files of numbers."""
    files = deck_files(name, label)
    lint(files["in.deck"])
    assert all(n == "in.deck" or n.endswith((".stl", ".data")) for n in files), list(files)
    assert "{{" not in files["in.deck"] and "{%" not in files["in.deck"]
    for n, text in files.items():         # a data file: a title line, then numbers and its section words
        if n.endswith(".data"):
            for token in text.split("\n", 1)[1].split():
                assert token in DATA_WORDS or float(token) == float(token), (n, token)


def deck_depends_on_the_seed_alone(name: str, label: str | None, folder: Path) -> None:
    """Byte-identical for the same inputs; replicates differ by their insertion seeds,
    unless the test inserts nothing at random."""
    a, b, c = (deck_files(name, label, i) for i in (0, 0, 1))
    assert a == b
    assert (a == c) == bench_test(name).deterministic


def geometry_warnings_name_settings(name: str, label: str | None, folder: Path) -> None:
    """Each warning is (a setting of the test, a message): `validate` puts it at that line."""
    test = bench_test(name)
    found = test.geometry_warnings(variant(name, label), SOIL)
    assert all(field in test.Settings.model_fields and isinstance(msg, str) and msg for field, msg in found), found


def malformed_output_fails(name: str, case: str, folder: Path) -> None:
    """A damaged run (no files, an empty log, garbled marks, every output garbled, cut
    mid-line or a column short) is a failure of a declared kind or parse_error, never a
    result."""
    test = bench_test(name)
    files = deck_files(name)
    for n, text in (files | malformed_runs(files["in.deck"])[case]).items():
        (folder / n).write_text(text)
    spec = RunSpec(name, name, files, defaults(name).model_dump(), 10007, "malformed")
    responses, failure = judge(spec, folder, Outcome(0, 0.01, False))
    assert failure is not None, f"{case}: read as {responses}"
    assert failure[0] in test.all_failures() or failure[0] == "parse_error", (case, failure)


PER_TEST = (named_by_its_template, settings_from_template_and_material, accepted_by_a_campaign,
            empty_folder_is_missing_output, responses_have_units_and_failures_meanings, injected_text_is_refused,
            keyless_defaults_keep_the_run_key, validity_conditions_declared, readings_a_lab_takes,
            lab_reduction_of_its_own, defaults_give_their_readings, malformed_outputs_cover_the_deck)
PER_DECK = (renders_a_clean_deck, deck_depends_on_the_seed_alone, geometry_warnings_name_settings)


def bench_test_checks(name: str) -> list[Check]:
    """Every check of the registered bench test `name`: per test, per deck (the defaults
    and each of `deck_variants`), per malformed output of its default deck."""
    labels = [None, *bench_test(name).deck_variants]
    return ([Check(f"{name}-{f.__name__}", lambda folder, f=f: f(name, folder)) for f in PER_TEST]
            + [Check(f"{name}-{f.__name__}" + (f"[{label}]" if label else ""),
                     lambda folder, f=f, label=label: f(name, label, folder)) for f in PER_DECK for label in labels]
            + [Check(f"{name}-malformed_output_fails[{case}]",
                     lambda folder, case=case: malformed_output_fails(name, case, folder))
               for case in malformed_runs(deck_files(name)["in.deck"])])


def check_bench_test(name: str, folder: Path) -> None:
    """Run every check of `name`, each in its own subfolder of `folder`."""
    for i, check in enumerate(bench_test_checks(name)):
        sub = Path(folder) / f"check{i}"
        sub.mkdir(parents=True)
        check(sub)
