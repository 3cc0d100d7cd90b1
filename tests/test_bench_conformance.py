"""The conformance suite (`dem_calib.testing`) on every registered bench test, as
scikit-learn checks every estimator: a new bench test gets these checks by being
registered. Beside it, what the suite cannot say of one test alone: the templates are the
registry, the read contract of the base class, which tests spin, a mesh of its own
material."""

from __future__ import annotations

import pytest

from dem_calib.benchtests import REGISTRY, bench_test
from dem_calib.benchtests.base import BenchTest, DeckInputs
from dem_calib.benchtests.common import InvalidReading, RunFailed
from dem_calib.decks.render import lint, template_names
from dem_calib.testing import bench_test_checks
from dem_calib.testing.bench_tests import FILM, PAIR, SOIL, STEEL, defaults, inputs, variant

TESTS = sorted(REGISTRY)
#: every test's defaults and each of its deck variants
DECKS = [(n, None) for n in TESTS] + [(n, v) for n in TESTS for v in REGISTRY[n].deck_variants]
#: defaults that warn of their own geometry, reported rather than the check loosened (strict:
#: a default that stops warning makes its entry fail, to be taken out)
WARNING_DEFAULTS = {"uniaxial_compression": "its 16 mm column is 8 grain diameters across, under ASTM D2166's 10"}


def _marked(check):
    name = str(check).partition("-")[0]
    if str(check) == f"{name}-defaults_give_their_readings" and name in WARNING_DEFAULTS:
        return pytest.param(check, marks=pytest.mark.xfail(strict=True, reason=WARNING_DEFAULTS[name]))
    return check


@pytest.mark.parametrize("check", [_marked(c) for name in TESTS for c in bench_test_checks(name)], ids=str)
def test_bench_test_conforms(check, tmp_path):
    check(tmp_path)


def test_every_template_is_a_registered_test_and_back():
    assert sorted(template_names()) == TESTS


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
