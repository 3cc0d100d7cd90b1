"""One conformance suite that every registered bench test passes, as scikit-learn checks
every estimator: a new bench test gets these checks by being registered."""

from __future__ import annotations

import typing

import pytest
from pydantic import TypeAdapter, ValidationError

from dem_calib.benchtests import REGISTRY, SETTINGS_MODELS, bench_test
from dem_calib.benchtests.base import BenchTest, DeckInputs, TestSettings
from dem_calib.benchtests.common import InvalidReading, RunFailed
from dem_calib.schema import Campaign, Material
from dem_calib.decks.render import DeckError, lint, template_names
from dem_calib.execution.run import execute
from dem_calib.execution.runspec import RunSpec
from malformed_outputs import FakeLauncher, malformed_runs, outputs

TESTS = sorted(REGISTRY)
SOIL = Material(density=1610, poisson=0.36, shear_modulus=1.0e6, radius=0.001)
STEEL = Material(density=7850, poisson=0.30, shear_modulus=7.9e10)
FILM = Material(density=920, poisson=0.40, shear_modulus=1.2e8, radius=0.001)
PAIR = {"restitution": 0.5, "static_friction": 0.5, "rolling_friction": 0.2, "cohesion": 0.0}
INJECTED = "epsd2\nshell touch PWNED"


def defaults(name: str) -> TestSettings:
    return REGISTRY[name].Settings(template=name, material="soil")


def variant(name: str, label: str | None) -> TestSettings:
    """The defaults, or the test's named deck variant over them."""
    s = defaults(name)
    return s if label is None else REGISTRY[name].Settings.model_validate(
        s.model_dump() | REGISTRY[name].deck_variants[label])


#: every test's defaults and each of its deck variants
DECKS = [(n, None) for n in TESTS] + [(n, v) for n in TESTS for v in REGISTRY[n].deck_variants]
#: words a data file (`read_data`) may hold besides numbers
DATA_WORDS = {"atoms", "bonds", "atom", "bond", "types", "xlo", "xhi", "ylo", "yhi", "zlo", "zhi", "Atoms", "Bonds"}


def inputs(test: BenchTest, s: TestSettings, seed_index: int = 0) -> DeckInputs:
    materials = {"soil": SOIL, "steel": STEEL, "film": FILM}
    names = test.roles(s)
    pairs = {f"{a}-{b}": dict(PAIR) for a in materials for b in materials}
    seeds = (10007 + 6 * seed_index, 10009 + 6 * seed_index, 10037 + 6 * seed_index)
    return DeckInputs(names, {r: materials[m] for r, m in names.items()}, pairs, seeds)


def test_every_template_is_a_registered_test_and_back():
    assert sorted(template_names()) == TESTS


@pytest.mark.parametrize("name", TESTS)
def test_registry_key_is_the_name_and_the_template_literal(name):
    test = bench_test(name)
    assert test.name == name
    assert typing.get_args(test.Settings.model_fields["template"].annotation) == (name,)
    assert issubclass(test.Settings, TestSettings)


@pytest.mark.parametrize("name", TESTS)
def test_settings_from_template_and_material_alone_and_the_union_knows_them(name):
    s = defaults(name)
    assert "rolling_model" in s.model_dump()          # the shared settings, declared once
    assert TypeAdapter(SETTINGS_MODELS).validate_python(s.model_dump() | {"template": name}) == s


@pytest.mark.parametrize("name, label", DECKS)
def test_defaults_and_variants_render_a_lint_clean_deck_and_files_of_numbers(name, label):
    test = bench_test(name)
    s = variant(name, label)
    files = test.files(s, inputs(test, s))
    lint(files["in.deck"])
    assert all(n == "in.deck" or n.endswith((".stl", ".data")) for n in files)
    assert "{{" not in files["in.deck"] and "{%" not in files["in.deck"]
    for n, text in files.items():         # a data file: a title line, then numbers and its section words
        if n.endswith(".data"):
            for token in text.split("\n", 1)[1].split():
                assert token in DATA_WORDS or float(token) == float(token), (n, token)


@pytest.mark.parametrize("name, label", DECKS)
def test_deck_depends_on_the_seed_and_on_nothing_else(name, label):
    test = bench_test(name)
    s = variant(name, label)
    a, b, c = (test.files(s, inputs(test, s, i)) for i in (0, 0, 1))
    assert a == b                                  # byte-identical for the same inputs
    # replicates differ by their insertion seeds, unless the test inserts nothing at random
    assert (a == c) == test.deterministic


@pytest.mark.parametrize("name", TESTS)
def test_empty_run_folder_fails_as_missing_output(name, tmp_path):
    with pytest.raises(RunFailed) as err:
        bench_test(name).parse(tmp_path, defaults(name))
    assert err.value.kind == "missing_output"


@pytest.mark.parametrize("name", TESTS)
def test_every_response_has_a_unit_and_every_failure_a_meaning(name):
    test = bench_test(name)
    assert test.responses and all(isinstance(u, str) and u for u in test.responses.values())
    assert "missing_output" in test.all_failures()
    assert all(isinstance(m, str) and m for m in test.all_failures().values())


@pytest.mark.parametrize("name", TESTS)
def test_injected_text_in_any_string_setting_is_refused(name):
    """A string setting either refuses the text (validation) or never reaches the deck."""
    test = bench_test(name)
    s = defaults(name)
    roles = {"material", "wall", *test.extra_roles}
    strings = [k for k, v in s.model_dump().items() if isinstance(v, str) and k not in roles | {"template"}]
    assert "rolling_model" in strings
    for key in strings:
        try:
            bad = test.Settings.model_validate(s.model_dump() | {key: INJECTED})
        except ValidationError:
            continue
        with pytest.raises(DeckError):
            test.files(bad, inputs(test, bad))


@pytest.mark.parametrize("name", TESTS)
def test_keyless_defaults_leave_the_run_key_as_before(name):
    """A setting added after runs were keyed is left out of the dump at its 'as before'
    value, so the run key of a campaign that never set it is unchanged."""
    test = bench_test(name)
    s = defaults(name)
    dump = s.model_dump()
    for key in test.Settings.KEYLESS_DEFAULTS:
        assert key not in dump
    spec = RunSpec(name, name, test.files(s, inputs(test, s)), dump, 10007, "v")
    again = test.Settings.model_validate(dump)
    assert RunSpec(name, name, test.files(again, inputs(test, again)), again.model_dump(), 10007, "v").key == spec.key


def test_a_campaign_accepts_every_registered_test():
    tests = {name: {"template": name, "material": "soil"} for name in TESTS}
    c = Campaign.model_validate({
        "name": "conformance", "materials": {"soil": SOIL.model_dump(), "steel": STEEL.model_dump(),
                                             "film": FILM.model_dump()},
        "interactions": {"soil-soil": PAIR, "soil-steel": PAIR}, "parameters": {}, "tests": tests,
        "measurements": [], "stages": []})
    assert sorted(c.tests) == TESTS


@pytest.mark.parametrize("name, label", DECKS)
def test_particles_spin_unless_they_are_flexible_sheets(name, label):
    """Rolling friction acts only where the particles spin: a flexible flake's spheres are
    integrated without spin (`fix nve` in the deck), every other sample spins."""
    test = bench_test(name)
    s = variant(name, label)
    deck = test.files(s, inputs(test, s))["in.deck"]
    assert test.spins(s) == (label != "flexible flake")
    if not test.spins(s):
        assert "fix integr all nve\n" in deck and "nve/sphere" not in deck


@pytest.mark.parametrize("name", TESTS)
def test_every_test_declares_the_validity_conditions_of_its_readings(name):
    """Each condition: a name and one sentence, what the reading requires; what to change."""
    test = bench_test(name)
    assert test.validity, name
    for condition, sentence in test.validity.items():
        requires, change = sentence.split("; ", 1)
        assert condition.isidentifier() and requires.strip() and change.strip(), (condition, sentence)
    assert "invalid_reading" in test.all_failures()


def _deck(name: str) -> dict[str, str]:
    test = bench_test(name)
    s = defaults(name)
    return test.files(s, inputs(test, s))


#: test name -> malformed case -> the files the damaged run leaves
MALFORMED = {name: malformed_runs(_deck(name)["in.deck"]) for name in TESTS}


@pytest.mark.parametrize("name", TESTS)
def test_the_malformed_outputs_cover_files_the_deck_writes(name):
    assert outputs(_deck(name)["in.deck"]), name
    assert len(MALFORMED[name]) >= 7


@pytest.mark.parametrize("name, case", [(n, c) for n in TESTS for c in MALFORMED[n]])
def test_a_malformed_output_is_a_failure_never_a_result(name, case, tmp_path):
    """No files, an empty log, garbled marks, and every output file the deck writes
    garbled, cut mid-line or a column short: the engine records a failure of a declared
    kind (or parse_error), and nothing escapes."""
    test = bench_test(name)
    s = defaults(name)
    spec = RunSpec(name, name, _deck(name), s.model_dump(), 10007, FakeLauncher.version)
    record = execute(spec, tmp_path, FakeLauncher(MALFORMED[name][case]), 60.0)
    assert record["state"] == "failed", (case, record)
    assert record["kind"] in test.all_failures() or record["kind"] == "parse_error", (case, record)


class _Parsed(BenchTest):
    """A bench test whose parser returns or raises what it is given (not registered: its
    name is set after the class)."""
    responses = {"angle": "deg"}
    validity = {"tall": "the heap stands tall; pour more grains"}

    def __init__(self, outcome):
        self.outcome = outcome

    def parse(self, run_dir, s):
        if isinstance(self.outcome, Exception):
            raise self.outcome
        return self.outcome


_Parsed.name = "parsed"


def _read(outcome):
    with pytest.raises(RunFailed) as err:
        _Parsed(outcome).read(None, None)
    return err.value


def test_read_adds_what_to_change_to_an_invalid_reading():
    err = _read(InvalidReading("tall", "heap 2.9 grain diameters high, at least 3 needed"))
    assert isinstance(err, InvalidReading) and err.kind == "invalid_reading" and err.condition == "tall"
    assert err.reason == "tall: heap 2.9 grain diameters high, at least 3 needed; pour more grains"
    assert _Parsed({"angle": 30.0}).read(None, None) == {"angle": 30.0}
    assert "parsed" not in REGISTRY


@pytest.mark.parametrize("outcome, words", [
    (InvalidReading("wide", "2 m"), "undeclared validity condition 'wide'"),
    ({"slope": 30.0}, "'slope' is not a response"),
    ({"angle": float("nan")}, "not a finite float"),
    ({"angle": 30}, "not a finite float"),
    ({"angle": "30"}, "not a finite float"),
    ([30.0], "not a dict"),
    (ValueError("could not convert string to float: 'x{'"), "ValueError: could not convert"),
    (KeyError("settled"), "KeyError: 'settled'"),
    (IndexError("index 0 is out of bounds"), "IndexError"),
])
def test_read_holds_every_parser_to_the_shared_contract(outcome, words):
    err = _read(outcome)
    assert err.kind == "parse_error" and words in err.reason, err


def test_read_passes_a_declared_failure_on_and_cannot_be_overridden():
    assert _read(RunFailed("not_settled", "still moving")).kind == "not_settled"
    with pytest.raises(TypeError, match="overrides BenchTest.read"):
        type("Reader", (BenchTest,), {"read": lambda self, run_dir, s: {}})


@pytest.mark.parametrize("name", TESTS)
def test_every_test_declares_the_readings_a_lab_takes(name):
    """The advisor's candidates: declared responses a lab reads with a number, never a
    count of simulated grains, a settle time or a yes/no flag."""
    test = bench_test(name)
    assert test.readings and len(set(test.readings)) == len(test.readings), name
    assert set(test.readings) <= set(test.responses), name
    diagnostics = {"particles_on_plate", "settle_time", "clears_plate", "rolled", "frames", "particles"}
    assert not set(test.readings) & diagnostics and all(test.responses[r] != "count" for r in test.readings), name


@pytest.mark.parametrize("name", TESTS)
def test_a_lab_reduction_gives_readings_of_its_test_and_belongs_to_one_test(name):
    """`dem-calib measure` finds a reduction's bench test by the test's `lab_reduction`;
    its `lab_inputs` are readings of the test, and no other test claims the reduction."""
    from dem_calib.measure import lab_bench
    test = bench_test(name)
    assert set(test.lab_inputs.values()) <= set(test.readings), name
    assert not test.lab_inputs or test.lab_reduction, name
    if test.lab_reduction:
        assert lab_bench(test.lab_reduction) is test, name
        others = [t.name for t in REGISTRY.values() if t.lab_reduction == test.lab_reduction]
        assert others == [name], others


#: defaults that warn of their own geometry, reported rather than the check loosened (strict:
#: a default that stops warning makes its entry fail, to be taken out)
WARNING_DEFAULTS = {"uniaxial_compression": "its 16 mm column is 8 grain diameters across, under ASTM D2166's 10"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.xfail(strict=True, reason=WARNING_DEFAULTS[n]))
                                  if n in WARNING_DEFAULTS else n for n in TESTS])
def test_defaults_have_a_geometry_that_gives_their_readings(name):
    """The defaults are meant to work: for a 1 mm-radius soil no bench test's estimate
    before a run (`geometry_warnings`) says its geometry cannot give its readings."""
    test = bench_test(name)
    assert test.geometry_warnings(defaults(name), SOIL) == []


@pytest.mark.parametrize("name, label", DECKS)
def test_geometry_warnings_name_settings_of_the_test(name, label):
    """Each warning is (a setting of the test, a message): `validate` puts it at that line."""
    test = bench_test(name)
    found = test.geometry_warnings(variant(name, label), SOIL)
    assert all(field in test.Settings.model_fields and isinstance(msg, str) and msg for field, msg in found), found


@pytest.mark.parametrize("name, role, mesh, extra", [("funnel", "funnel_wall", "funnel", {}),
                                                     ("cylinder_lift", "tube_wall", "tube", {}),
                                                     ("drum", "cap_wall", "cap0", {"ends": "walled"})])
def test_a_mesh_of_its_own_material_gets_a_third_type_and_its_pair(name, role, mesh, extra):
    """The funnel's, tube's or end caps' own material: `create_box 3`, the mesh of type 3,
    and the grains' pair with it in row 1, column 3 of every matrix (the wall's in column 2)."""
    test = bench_test(name)
    s = test.Settings.model_validate(defaults(name).model_dump() | extra | {role: "film", "wall": "steel"})
    materials = {"soil": SOIL, "steel": STEEL, "film": FILM}
    pairs = {f"{a}-{b}": dict(PAIR) for a in materials for b in materials}
    pairs["soil-film"] = dict(PAIR, static_friction=0.91, restitution=0.33)
    names = test.roles(s)
    deck = test.files(s, DeckInputs(names, {r: materials[m] for r, m in names.items()}, pairs,
                                    (10007, 10009, 10037)))["in.deck"]
    lint(deck)
    assert "create_box      3 domain" in deck and f"file {mesh}.stl type 3" in deck
    friction = next(x for x in deck.splitlines() if "coefficientFriction" in x).split()[6:]
    assert len(friction) == 10 and [float(v) for v in friction[1:]] == [0.5, 0.5, 0.91, 0.5, 0.5, 0.5, 0.91, 0.5, 0.91]
    assert ("material", role) in test.contact_roles(s)
