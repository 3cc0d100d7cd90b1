"""--json prints ONE JSON object on stdout in every case: the result, or on a failure
{"error", "errors": [{file, line, field, message}], "exit_code"} and the command exits with
that code (the human message stays on stderr). No LIGGGHTS is started: every failure here
comes before a run."""

import json

import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from test_fit_command import FACTORS, _write_table5

KEYS = {"file", "line", "field", "message"}


def _failed(args, code=2):
    result = CliRunner().invoke(main, [*map(str, args), "--json"])
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output
    doc = json.loads(result.stdout)                  # exactly one object, nothing else on stdout
    assert doc["exit_code"] == code and isinstance(doc["error"], str) and doc["error"]
    assert doc["errors"] and all(set(e) == KEYS for e in doc["errors"]), doc
    assert doc["error"] in result.stderr             # the person still reads it on stderr
    return doc


@pytest.fixture
def bad_campaign(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return write_campaign(tmp_path, CAMPAIGN.replace("density: 1610", "density: -1"), "bad.yaml")


@pytest.mark.parametrize("command", [
    ["validate"], ["design"], ["run"], ["simulate", "--test", "funnel", "--out", "sim"]])
def test_campaign_errors_carry_file_line_field(bad_campaign, command):
    doc = _failed([command[0], bad_campaign, *command[1:]])
    first = doc["errors"][0]
    assert first["file"] == str(bad_campaign) and first["line"] == 3
    assert first["field"] == "materials.soil.density" and "negative" in first["message"]
    assert f"{bad_campaign}:3: materials.soil.density" in doc["error"]


def test_validate_lists_every_error_structured(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    text = CAMPAIGN.replace("density: 1610", "density: -1").replace("low: 0.4, high: 0.6", "low: 0.6, high: 0.4")
    doc = _failed(["validate", write_campaign(tmp_path, text, "two.yaml")])
    assert len(doc["errors"]) >= 2 and doc["ok"] is False and doc["campaign"].endswith("two.yaml")
    assert [e["line"] for e in doc["errors"]] == sorted(e["line"] for e in doc["errors"])
    assert all(e["file"].endswith("two.yaml") for e in doc["errors"])


def test_fit_table_error_names_file_line_column(tmp_path):
    path = _write_table5(tmp_path / "t.csv")
    lines = path.read_text().splitlines()
    lines[6] = lines[6].replace("0.6", "o.6")
    path.write_text("\n".join(lines) + "\n")
    doc = _failed(["fit", path, *FACTORS, "--response", "angle", "--out", tmp_path / "o"])
    assert doc["errors"] == [{"file": str(path), "line": 7, "field": "restitution",
                              "message": "'o.6' is not a finite number"}]
    missing = _failed(["fit", tmp_path / "nope.csv", *FACTORS, "--response", "angle"])
    assert missing["errors"][0] == {"file": str(tmp_path / "nope.csv"), "line": None, "field": None,
                                    "message": "no such file"}


@pytest.mark.parametrize("args, text, field", [
    (["measure", "slip", "--angle", "95"], "not physical", None),
    (["measure", "slip"], "Missing option '--angle'", "--angle"),
    (["measure", "slip", "--angle", "abc"], "not a valid float", "--angle"),
    (["measure", "slip", "--angle", "20", "--bogus"], "No such option", None),
    (["measure", "roll", "--slope-length", "0.1", "--slope-angle", "45", "--roll-distance", "0.1",
      "--height", "0.1"], "different slopes", None),
    (["measure", "collision", "--drop-height", "-0.2", "--landing-distance", "0.01",
      "--plate-length", "0.17", "--flight-time", "0.16"], "is negative", None),
    (["measure", "shear", "--normal-stress", "1000", "--shear-stress", "900"], "give at least 3", None),
    (["kinematics", "--forward-speed", "-1", "--rpm", "80", "--radius", "0.3", "--teeth", "6",
      "--depth", "0.1"], "", None),
    (["fit", "t.csv", "--factor", "a:1", "--response", "y"], "expected NAME:LOW:HIGH", None),
    (["status", "nowhere"], "no runs/ folder", None),
    (["diagnose", "nowhere"], "no campaign.json", None),
    (["advise", "nowhere"], "no campaign.json", None),
    (["card", "nowhere", "--types", "soil"], "expected MATERIAL=TYPE", None),
    (["run", "c.yaml", "--scheduler", "tcp://x:1"], "--scheduler needs --executor dask", None),
])
def test_every_command_fails_as_one_json_object(tmp_path, monkeypatch, args, text, field):
    monkeypatch.chdir(tmp_path)
    doc = _failed(args)
    assert text in doc["error"]
    assert doc["errors"][0]["field"] == field


def test_results_stay_one_json_object(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(main, ["fit", str(_write_table5(tmp_path / "t.csv")), "--factor",
                                       "restitution:-1:1", *FACTORS[1:], "--response", "angle", "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)                 # the range warning went to stderr only
    assert doc["runs"] == 17 and "error" not in doc
    assert "warning:" in result.stderr and any("cover 10%" in w for w in doc["warnings"])


def test_without_json_the_error_is_text():
    result = CliRunner().invoke(main, ["measure", "slip", "--angle", "95"])
    assert result.exit_code == 2 and result.stdout == ""
    assert "Error: --angle 95 deg is not physical" in result.stderr
