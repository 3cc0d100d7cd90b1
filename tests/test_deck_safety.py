"""No campaign text can reach a LIGGGHTS deck: values are numbers or allow-listed words,
the Jinja environment is sandboxed and strict, and rendered decks are linted."""

import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.decks.render import DeckError, lint, render

PAYLOADS = ['"x\\nshell touch PWNED"', '"${shell touch PWNED}"', '"{{ 7*7 }}"',
            '"{% include \'/etc/passwd\' %}"', '"steel\\nshell touch PWNED"']

# every place a campaign holds a string, as (old, new-with-{payload})
STRING_FIELDS = [
    ("name: tiny", "name: {p}"),
    ("wall: steel, plate", "wall: {p}, plate"),
    ("material: soil, wall", "material: {p}, wall"),
    ("template: funnel", "template: {p}"),
    ("kind: verify", "kind: {p}"),
    ("  funnel: {template", "  {p}: {{template"),
    ("  soil-soil.restitution:", "  {p}:"),
    ("plate_radius: 0.02", "plate_radius: {p}"),
    ("value: 38.0", "value: {p}"),
    ("n_particles: 1500}", "n_particles: 1500, rolling_model: {p}}}"),
]


@pytest.mark.parametrize("payload", PAYLOADS)
@pytest.mark.parametrize("old,new", STRING_FIELDS)
def test_injection_through_string_fields_is_refused(tmp_path, monkeypatch, old, new, payload):
    monkeypatch.chdir(tmp_path)
    assert old in CAMPAIGN
    text = CAMPAIGN.replace(old, new.format(p=payload), 1)
    path = write_campaign(tmp_path, text)
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "PWNED").exists()


def test_free_text_never_reaches_the_deck(tmp_path):
    text = CAMPAIGN.replace("name: tiny", "name: tiny\ndescription: \"shell touch PWNED {{ 7*7 }}\"")
    c = load_campaign(write_campaign(tmp_path, text))
    deck = build_run(c, "funnel", {}, 0, "test").files["in.deck"]
    assert "PWNED" not in deck and "shell" not in deck and "getenv" not in deck


def _funnel_context(tmp_path):
    from dem_calib.benchtests import bench_test
    from dem_calib.execution.build import deck_inputs
    c = load_campaign(write_campaign(tmp_path))
    return bench_test("funnel").build(c.tests["funnel"], deck_inputs(c, c.tests["funnel"], {}, 0))[0]


@pytest.mark.parametrize("key,bad", [("rolling_model", "epsd2\nshell touch PWNED"),
                                     ("timestep", "1e-5\nshell touch PWNED"),
                                     ("template_radii", [float("nan")]), ("n_particles", float("inf"))])
def test_renderer_takes_only_numbers_and_allowed_words(tmp_path, key, bad):
    context = _funnel_context(tmp_path)
    render("funnel", context)  # the real context renders
    with pytest.raises(DeckError, match="not a number|non-finite"):
        render("funnel", context | {key: bad})


def test_undefined_template_value_is_an_error():
    with pytest.raises(DeckError, match="undefined"):
        render("funnel", {})


@pytest.mark.parametrize("line", ["shell touch x", "  shell rm -rf /", "variable a getenv HOME",
                                  "include other.deck", "log /tmp/elsewhere",
                                  "write_dump all custom /etc/x.dump id", "fix f all mesh/surface file ../x.stl type 1"])
def test_lint_refuses_escapes(line):
    with pytest.raises(DeckError):
        lint("units si\n" + line + "\n")


def test_shipped_deck_is_lint_clean(tmp_path):
    c = load_campaign(write_campaign(tmp_path))
    deck = build_run(c, "funnel", {"soil-soil.static_friction": 0.6}, 3, "test").files["in.deck"]
    lint(deck)
    assert "coefficientFriction peratomtypepair 2 0.6 0.5 0.5 0.5" in deck


def test_numpy_numbers_render_as_plain_numbers(tmp_path):
    """numpy's float64 subclasses float but prints as np.float64(...): LIGGGHTS would stop."""
    import numpy as np
    c = load_campaign(write_campaign(tmp_path))
    deck = build_run(c, "funnel", {"soil-soil.static_friction": np.float64(0.55),
                                   "soil-soil.cohesion": np.float64(15000.0)}, 3, "test").files["in.deck"]
    assert "coefficientFriction peratomtypepair 2 0.55 0.5 0.5 0.5" in deck
    assert "cohesionEnergyDensity peratomtypepair 2 15000.0 " in deck and "np." not in deck
