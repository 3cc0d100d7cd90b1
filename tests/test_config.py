"""Bad campaign files: one clear message with file, line and field, exit 2, no traceback."""

import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign

# (description, old text, new text, expected line, words the message must contain)
BROKEN = [
    ("misspelt key", "centre_points: 1", "center_points: 1", 17, ["stages.0", "center_points", "unknown key", "did you mean 'centre_points'", "valid keys: kind, centre_points, replicates"]),
    ("wrong type", "density: 1610,", "density: heavy,", 3, ["materials.soil.density", "number"]),
    ("negative friction", "static_friction: 0.50", "static_friction: -0.5", 6,
     ["interactions.soil-steel.static_friction", "static_friction -0.5 is negative: it must be [0, 10]"]),
    ("restitution LIGGGHTS refuses", "restitution: 0.43", "restitution: 0.04", 6,
     ["interactions.soil-steel.restitution", "restitution 0.04 is not physical: it must be (0.05, 1]"]),
    ("restitution above 1", "restitution: 0.43", "restitution: 1.2", 6,
     ["interactions.soil-steel.restitution", "restitution 1.2 is not physical: it must be (0.05, 1]"]),
    ("low above high", "{low: 0.5, high: 1.0}", "{low: 1.0, high: 0.5}", 10,
     ["parameters.soil-soil.static_friction", "must be below high"]),
    ("unknown pair", "soil-soil.restitution:", "soil-clay.restitution:", 9,
     ["parameters", "soil-clay.restitution", "<pair>.<property>"]),
    ("unknown property", "soil-soil.restitution:", "soil-soil.stickiness:", 9, ["soil-soil.stickiness"]),
    ("unphysical range", "{low: 0.4, high: 0.6}", "{low: 0.4, high: 1.6}", 9, ["not physical"]),
    ("unknown template", "template: funnel", "template: funnell", 13, ["tests.funnel", "funnell"]),
    ("unknown material", "material: soil, wall", "material: clay, wall", 13, ["tests.funnel", "clay"]),
    ("measurement of an undeclared test", "- {test: funnel,", "- {test: drop,", 15, ["measurements", "drop"]),
    ("unknown response", "response: angle_of_repose", "response: slope", 15, ["measurements", "slope"]),
    ("missing measurements", "measurements:\n  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}\n",
     "", 1, ["measurements", "required"]),
    ("duplicate key", "  steel: {density", "  soil: {density", 4, ["duplicate key"]),
    ("YAML syntax error", "stages:\n", "stages: [\n", 17, ["YAML syntax error"]),
    ("name with a newline escape", "name: tiny", "name: \"tiny\\nshell rm -rf x\"", 1, ["name", "must be letters, digits"]),
    ("zero jobs", "jobs: 2", "jobs: 0", 19, ["engine.jobs"]),
    ("ascent without screening", "  - {kind: box_behnken, centre_points: 1}\n",
     "  - {kind: steepest_ascent}\n  - {kind: box_behnken, centre_points: 1}\n", 17,
     ["stages.0", "steepest_ascent", "plackett_burman stage just before"]),
    ("verify without a surface", "  - {kind: box_behnken, centre_points: 1}\n", "", 17,
     ["stages.0", "verify", "box_behnken, central_composite or sequential stage before"]),
    ("too few factors for Box-Behnken", "  soil-soil.restitution: {low: 0.4, high: 0.6}\n", "", 16,
     ["stages.0", "at least 3 active factors"]),
]


@pytest.mark.parametrize("what,old,new,line,words", BROKEN, ids=[b[0] for b in BROKEN])
def test_broken_campaign_gives_file_line_field(tmp_path, what, old, new, line, words):
    assert old in CAMPAIGN, what
    path = write_campaign(tmp_path, CAMPAIGN.replace(old, new, 1))
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert f"{path}:{line}:" in result.output, result.output
    for w in words:
        assert w in result.output, (w, result.output)


def test_empty_file(tmp_path):
    path = write_campaign(tmp_path, "")
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2 and "empty" in result.output and str(path) in result.output


def test_missing_file(tmp_path):
    result = CliRunner().invoke(main, ["validate", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 2 and "cannot read" in result.output


def test_measurements_from_csv_with_line_numbers(tmp_path):
    (tmp_path / "m.csv").write_text("test,response,value,std,n\nfunnel,angle_of_repose,43.6,1.2,20\n"
                                    "funnel,angle_of_repose,abc,1,2\n")
    text = CAMPAIGN.replace("measurements:\n  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}",
                            "measurements: m.csv")
    path = write_campaign(tmp_path, text)
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2 and "m.csv:3: value" in result.output
    (tmp_path / "m.csv").write_text("test,response,value,std,n\nfunnel,angle_of_repose,43.6,1.2,20\n")
    c = load_campaign(path)
    assert c.measurements[0].value == 43.6 and c.measurements[0].n == 20


def test_valid_campaign_and_edem_convention(tmp_path):
    c = load_campaign(write_campaign(tmp_path))
    assert list(c.parameters) == ["soil-soil.restitution", "soil-soil.static_friction",
                                  "soil-soil.rolling_friction"]
    edem = load_campaign(write_campaign(tmp_path, "rolling_friction_convention: edem\n" + CAMPAIGN, "e.yaml"))
    # particle-particle rolling friction doubles into LIGGGHTS' convention, particle-wall does not
    assert edem.pair_values()["soil-soil"]["rolling_friction"] == pytest.approx(1.0)
    assert edem.pair_values()["soil-steel"]["rolling_friction"] == pytest.approx(0.31)
    result = CliRunner().invoke(main, ["validate", str(tmp_path / "campaign.yaml")])
    assert result.exit_code == 0, result.output
