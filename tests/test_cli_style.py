"""One command-line style: every command takes --json and --debug, options carry no unit
in their names (units are in the help, SI), every --out defaults to a folder under out/,
and --json prints the same result as the text, parseable."""

import json
import re

import click
import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from test_cli_debug import _commands
from test_fit_command import FACTORS, _write_table5


def _command(path):
    cmd = main
    for name in path:
        cmd = cmd.commands[name]
    return cmd


@pytest.mark.parametrize("path", list(_commands(main)), ids=" ".join)
def test_every_command_has_the_same_style(path):
    help_text = CliRunner().invoke(main, [*path, "--help"]).output
    assert "--json" in help_text and "--debug" in help_text
    options = [o for p in _command(path).params if isinstance(p, click.Option) for o in p.opts]
    assert not [o for o in options if re.search(r"-(m|s|deg|pa|kg|mm)$", o)], options   # units in the help
    out = next((p for p in _command(path).params if "--out" in getattr(p, "opts", [])), None)
    if out is not None:
        assert not out.required and "(default: out/" in " ".join(out.help.split()), out.help


def _json(args, code=0):
    result = CliRunner().invoke(main, [*map(str, args), "--json"])
    assert result.exit_code == code, result.output
    return json.loads(result.stdout)                 # one JSON object on stdout; messages on stderr


def test_json_results(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                     # defaults write under ./out
    path = write_campaign(tmp_path, CAMPAIGN)
    ok = _json(["validate", path])
    assert ok["ok"] and ok["parameters"] == 3 and ok["errors"] == []
    bad = write_campaign(tmp_path, CAMPAIGN.replace("density: 1610", "density: -1"), "bad.yaml")
    refused = _json(["validate", bad], code=2)
    assert not refused["ok"] and refused["exit_code"] == 2 and "bad.yaml:3: materials.soil.density" in refused["error"]
    assert refused["errors"][0]["file"].endswith("bad.yaml") and refused["errors"][0]["line"] == 3
    assert refused["errors"][0]["field"] == "materials.soil.density" and "negative" in refused["errors"][0]["message"]
    design = _json(["design", path])
    assert len(design["designs"][0]["runs"]) == 13 and (tmp_path / "out" / "tiny").is_dir()
    fit = _json(["fit", _write_table5(tmp_path / "t5.csv"), *FACTORS, "--response", "angle"])
    assert fit["written"] == ["out/fit-t5/anova.csv", "out/fit-t5/fit.json"] and fit["runs"] == 17
    wheel = _json(["kinematics", "--forward-speed", "1.0", "--rpm", "80", "--radius", "0.3", "--teeth", "6",
                   "--depth", "0.1"])
    assert wheel["written"][0].startswith("out/kinematics/") and wheel["teeth"] == 6
    slip = _json(["measure", "slip", "--angle", "26.6", "--angle", "27.0"])
    assert slip["summary"]["static_friction"]["n"] == 2
