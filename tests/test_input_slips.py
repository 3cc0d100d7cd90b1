"""Input as researchers type it (issue 17): each slip a case with the command, the exit
code and what the message must say (file:line:field and the likely slip). Fast: click's
CliRunner, nothing is launched."""

import json

import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from dem_calib.campaign.schema import Material
from wall_campaign import WALL_CAMPAIGN

HEADER = "test,response,value,std,n\n"


def _edit(text, *pairs):
    for old, new in pairs:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


def _invoke(args):
    return CliRunner().invoke(main, args)


# (id, campaign text, edits, exit code, fragments of the output)
CAMPAIGN_SLIPS = [
    ("density in g/cm3", CAMPAIGN, [("density: 1610", "density: 1.61")], 2,
     ["campaign.yaml:3: materials.soil.density", "did you mean g/cm3 (1610 kg/m3)?"]),
    ("grain radius in mm", CAMPAIGN, [("radius: 0.001", "radius: 1")], 2,
     ["campaign.yaml:3: materials.soil.radius", "did you mean mm (0.001 m)?"]),
    ("shear modulus in MPa", CAMPAIGN, [("shear_modulus: 1.0e6", "shear_modulus: 1.0")], 2,
     ["campaign.yaml:3: materials.soil.shear_modulus", "did you mean MPa (1e+06 Pa)"]),
    ("steel density in g/cm3", CAMPAIGN, [("density: 7850", "density: 7.85")], 2,
     ["campaign.yaml:4: materials.steel.density", "(7850 kg/m3)"]),
    ("plate radius in mm", CAMPAIGN, [("plate_radius: 0.02", "plate_radius: 30")], 2,
     ["campaign.yaml:13: tests.funnel.plate_radius", "did you mean mm (0.03 m)?"]),
    ("angle of repose above 90", CAMPAIGN, [("value: 38.0", "value: 95")], 2,
     ["campaign.yaml:15: measurements.0.value", "95 deg is not physical: it must be [0, 90] deg"]),
    ("negative angle of repose", CAMPAIGN, [("value: 38.0", "value: -26.5")], 2,
     ["campaign.yaml:15: measurements.0.value", "-26.5 deg is negative"]),
    ("restitution in percent", CAMPAIGN, [("restitution: 0.43", "restitution: 43")], 2,
     ["campaign.yaml:6: interactions.soil-steel.restitution", "did you mean a percentage (0.43)?"]),
    ("restitution above 1", CAMPAIGN, [("restitution: 0.43", "restitution: 1.5")], 2,
     ["campaign.yaml:6: interactions.soil-steel.restitution", "restitution 1.5 is not physical"]),
    ("friction typed as its angle", CAMPAIGN, [("static_friction: 0.50", "static_friction: 26.5")], 2,
     ["campaign.yaml:6: interactions.soil-steel.static_friction", "did you mean an angle in degrees (tan(26.5 deg) = 0.499)?"]),
    ("infinite range end", CAMPAIGN, [("{low: 0.5, high: 1.0}", "{low: 0.5, high: .inf}")], 2,
     ["campaign.yaml:10: parameters.soil-soil.static_friction.high", "not a finite number"]),
    ("range end of an angle", CAMPAIGN, [("{low: 0.5, high: 1.0}", "{low: 20, high: 40}")], 2,
     ["campaign.yaml:10: parameters.soil-soil.static_friction.low", "did you mean an angle in degrees"]),
    ("nan measurement", CAMPAIGN, [("value: 38.0", "value: .nan")], 2,
     ["campaign.yaml:15: measurements.0.value", "not a finite number"]),
    ("executable typo", CAMPAIGN, [("engine: {jobs: 2", "engine: {executable: liggghtz, jobs: 2")], 2,
     ["campaign.yaml:19: engine.executable", "'liggghtz' is not found"]),
    ("every error at once, in file order", CAMPAIGN,
     [("density: 1610", "density: 1.61"), ("plate_radius: 0.02", "plate_radius: 30"),
      ("centre_points: 1", "centre_points: 0")], 2,
     ["3 errors:", "campaign.yaml:3: materials.soil.density", "campaign.yaml:13: tests.funnel.plate_radius",
      "campaign.yaml:17: stages.0"]),
    ("stage without a target", CAMPAIGN, [("n: 20}", "n: 20, target: false}")], 2,
     ["campaign.yaml:17: stages.0", "needs a calibration target"]),
    ("repeated measurement", CAMPAIGN,
     [("n: 20}\n", "n: 20}\n  - {test: funnel, response: angle_of_repose, value: 39.0}\n")], 2,
     ["campaign.yaml:16: measurements.1", "repeats measurement 0"]),
    ("design points of a Box-Behnken loop", CAMPAIGN,
     [("{kind: verify, replicates: 2, tolerance: 1.0}",
       "{kind: verify, replicates: 2, tolerance: 1.0}\n  - {kind: loop, design_points: 8}")], 2,
     ["campaign.yaml:19: stages.2", "design_points needs recalibration: gaussian_process"]),
    ("unknown test of a measurement", CAMPAIGN, [("{test: funnel,", "{test: funel,")], 2,
     ["campaign.yaml:15: measurements.0", "test 'funel' is not declared"]),
    ("cohesion implausible: a warning", CAMPAIGN, [("cohesion: 50000", "cohesion: 5.0e6")], 0,
     ["warning: ", "campaign.yaml:7: interactions.soil-soil.cohesion", "implausible", "1 warning)"]),
    ("parameter no measured test sees", WALL_CAMPAIGN,
     [("  soil-steel.rolling_friction: {low: 0.05, high: 0.5}\n",
       "  soil-steel.rolling_friction: {low: 0.05, high: 0.5}\n  soil-soil.rolling_friction: {low: 0.1, high: 0.5}\n")],
     2, ["campaign.yaml:12: parameters.soil-soil.rolling_friction", "no measured test sees the soil-soil contact"]),
    ("drop height in mm", WALL_CAMPAIGN, [("collision: {template: collision, material: soil, wall: steel}",
                                           "collision: {template: collision, material: soil, wall: steel, drop_height: 200}")],
     2, ["campaign.yaml:13: tests.collision.drop_height", "did you mean mm (0.2 m)?"]),
    ("slip angle above 90", WALL_CAMPAIGN, [("value: 26.5", "value: 95")], 2,
     ["campaign.yaml:19: measurements.2.value", "measured slip_angle 95 deg is not physical"]),
    ("slip angle negative", WALL_CAMPAIGN, [("value: 26.5", "value: -26.5")], 2,
     ["campaign.yaml:19: measurements.2.value", "is negative"]),
    ("slip angle in radians: refused", WALL_CAMPAIGN, [("value: 26.5", "value: 0.76")], 2,
     ["campaign.yaml:19: measurements.2.value", "did you mean radians (43.5 deg)?",
      "end line 19 with '# dem-calib: plausible'"]),
    ("slip angle of 0.76 deg, marked as meant", WALL_CAMPAIGN,
     [("value: 26.5}", "value: 0.76}  # dem-calib: plausible")], 0, ["ok ("]),
    ("static friction typed as the angle", WALL_CAMPAIGN,
     [("response: slip_angle, value: 26.5", "response: static_friction, value: 26.5")], 2,
     ["campaign.yaml:19: measurements.2.value", "did you mean an angle in degrees (tan(26.5 deg) = 0.499)?"]),
    ("one absolute tolerance over readings in two units", CAMPAIGN,
     [("n: 20}\n", "n: 20}\n  - {test: funnel, response: heap_height, value: 0.012, std: 0.001, n: 20}\n")], 2,
     ["campaign.yaml:19: stages.1.tolerance", "2 units (deg: funnel.angle_of_repose; m: funnel.heap_height)",
      "give each measurement its own tolerance"]),
    ("readings in two units, each with a tolerance in its own", CAMPAIGN,
     [("n: 20}\n", "n: 20}\n  - {test: funnel, response: heap_height, value: 0.012, std: 0.001, n: 20, "
                   "tolerance: 0.0005}\n")], 0, ["ok ("]),
    ("a std of 0", CAMPAIGN, [("std: 1.0, n: 20}", "std: 0, n: 20}")], 2,
     ["campaign.yaml:15: measurements.0.std", "0 would make the reading exact", "leave std out"]),
    ("Young's modulus instead of the shear modulus", CAMPAIGN,
     [("shear_modulus: 7.9e10", "youngs_modulus: 2.054e11")], 0, ["ok ("]),
    ("both moduli", CAMPAIGN, [("shear_modulus: 7.9e10", "shear_modulus: 7.9e10, youngs_modulus: 2.0e11")], 2,
     ["campaign.yaml:4: materials.steel", "not both", "E = 2 G (1 + nu)"]),
    ("no modulus", CAMPAIGN, [(", shear_modulus: 7.9e10", "")], 2,
     ["campaign.yaml:4: materials.steel", "give youngs_modulus or shear_modulus"]),
    ("a tab", CAMPAIGN, [("  soil: {", "\tsoil: {")], 2, ["campaign.yaml:3:", "a tab at column 1", "use spaces"]),
    ("schema, reference and key errors in one pass", CAMPAIGN,
     [("density: 1610", "density: -3"), ("{test: funnel,", "{test: funel,"), ("centre_points: 1", "center_points: 1")],
     2, ["3 errors:", "campaign.yaml:3: materials.soil.density", "campaign.yaml:15: measurements.0: test 'funel'",
         "campaign.yaml:17: stages.0.center_points: unknown key 'center_points' (did you mean 'centre_points'?); "
         "valid keys: kind, centre_points, replicates"]),
    ("a material and a pair no test uses", CAMPAIGN,
     [("  steel: {", "  acrylic: {density: 1190, poisson: 0.35, shear_modulus: 1.2e9}\n  steel: {"),
      ("interactions:\n", "interactions:\n  soil-acrylic: {restitution: 0.5, static_friction: 0.4, rolling_friction: 0.1}\n")],
     0, ["campaign.yaml:4: materials.acrylic: material 'acrylic' is used by no test",
         "campaign.yaml:7: interactions.soil-acrylic: pair 'soil-acrylic' is read by no test's deck"]),
    ("a friction range from 0", CAMPAIGN, [("{low: 0.5, high: 1.0}", "{low: 0, high: 1.0}")], 0,
     ["campaign.yaml:10: parameters.soil-soil.static_friction.low", "the range includes 0"]),
    ("a reading without a std", CAMPAIGN, [("std: 1.0, n: 20", "n: 20")], 0,
     ["campaign.yaml:15: measurements.0: no std", "1 % of its value (0.38 deg)", "its n (20) is kept"]),
    ("a restitution only a slip sees", WALL_CAMPAIGN,
     [("  - {test: collision, response: landing_distance, value: 0.0098}\n", ""),
      ("  - {test: roll, response: roll_distance, value: 0.158}\n", "")], 0,
     ["campaign.yaml:9: parameters.soil-steel.restitution: no measured test that sees "
      "the soil-steel contact answers to restitution, so the calibration keeps its declared value"]),
    ("a funnel plate too small for a heap", CAMPAIGN, [("plate_radius: 0.02", "plate_radius: 0.01")], 0,
     ["warning: ", "campaign.yaml:13: tests.funnel.plate_radius: a heap on the 10 mm plate stands at most 2.9 grain "
      "diameters high at a 30-degree angle of repose", "use a plate radius of at least 17.3 mm"]),
    ("a funnel of its own material without its pair", CAMPAIGN,
     [("  steel: {", "  acrylic: {density: 1190, poisson: 0.35, shear_modulus: 1.2e9}\n  steel: {"),
      ("wall: steel, plate_radius", "wall: steel, funnel_wall: acrylic, plate_radius")], 2,
     ["campaign.yaml:14: tests.funnel: no interaction declared between soil and acrylic (add soil-acrylic"]),
    ("landing distance in mm", WALL_CAMPAIGN, [("value: 0.0098", "value: 98")], 2,
     ["campaign.yaml:17: measurements.0.value", "did you mean mm (0.098 m)?"]),
]


@pytest.mark.parametrize("text,edits,code,fragments", [c[1:] for c in CAMPAIGN_SLIPS],
                         ids=[c[0] for c in CAMPAIGN_SLIPS])
def test_campaign_slip(tmp_path, text, edits, code, fragments):
    path = write_campaign(tmp_path, _edit(text, *edits))
    result = _invoke(["validate", str(path)])
    assert result.exit_code == code, result.output
    for fragment in fragments:
        assert fragment in result.output, result.output
    assert "Traceback" not in result.output
    if code == 2:   # run refuses the same input, before anything is launched
        run = _invoke(["run", str(path), "--out", str(tmp_path / "out")])
        assert run.exit_code == 2 and "Traceback" not in run.output


def test_errors_are_in_file_order(tmp_path):
    text = _edit(CAMPAIGN, ("value: 38.0", "value: 95"), ("density: 1610", "density: 1.61"))
    out = _invoke(["validate", str(write_campaign(tmp_path, text))]).output
    assert out.index("materials.soil.density") < out.index("measurements.0.value")


# CSV files: (id, CSV bytes, exit code, fragments)
CSV_SLIPS = [
    ("latin-1 degree sign", (HEADER + "funnel,angle_of_repose,38.0,1.0,20\n# 38\xb0 at 20 C\n").encode("latin-1"),
     2, ["data.csv:3", "not UTF-8", "0xb0"]),
    ("ragged row", (HEADER + "funnel,angle_of_repose,38.0,1.0\n").encode(), 2,
     ["data.csv:2", "row has 4 fields, the header has 5"]),
    ("semicolons", b"test;response;value;std;n\nfunnel;angle_of_repose;38,0;1,0;20\n", 2,
     ["data.csv:1", "separated by semicolons"]),
    ("repeated row", (HEADER + "funnel,angle_of_repose,38.0,1.0,20\nfunnel,angle_of_repose,39.0,1.0,20\n").encode(),
     2, ["data.csv:3", "repeats the measurement of line 2"]),
    ("nan value", (HEADER + "funnel,angle_of_repose,nan,1.0,20\n").encode(), 2,
     ["data.csv:2: value", "not a finite number"]),
    ("angle above 90 in the CSV", (HEADER + "\nfunnel,angle_of_repose,95,1.0,20\n").encode(), 2,
     ["data.csv:3: value", "95 deg is not physical"]),
    ("condition in mm", ("test,response,value,std,n,plate_radius\nfunnel,angle_of_repose,38,1,20,30\n").encode(), 2,
     ["data.csv:2: plate_radius", "did you mean mm (0.03 m)?"]),
    ("unknown response", (HEADER + "funnel,angle_of_repse,38.0,1.0,20\n").encode(), 2,
     ["data.csv:2", "response 'angle_of_repse'"]),
    ("a tolerance column", ("test,response,value,std,n,tolerance\nfunnel,angle_of_repose,38,1,20,1.5\n").encode(), 0,
     ["ok ("]),
    ("a tolerance that is not a number", ("test,response,value,std,n,tolerance\nfunnel,angle_of_repose,38,1,20,1 deg\n"
                                         ).encode(), 2, ["data.csv:2: tolerance", "not a number: '1 deg'"]),
    ("a good file", (HEADER + "funnel,angle_of_repose,38.0,1.0,20\n").encode(), 0, ["ok ("]),
]


@pytest.mark.parametrize("data,code,fragments", [c[1:] for c in CSV_SLIPS], ids=[c[0] for c in CSV_SLIPS])
def test_csv_slip(tmp_path, data, code, fragments):
    (tmp_path / "data.csv").write_bytes(data)
    text = CAMPAIGN.split("measurements:")[0] + "measurements: data.csv\nstages:" + CAMPAIGN.split("stages:")[1]
    result = _invoke(["validate", str(write_campaign(tmp_path, text))])
    assert result.exit_code == code, result.output
    for fragment in fragments:
        assert fragment in result.output, result.output
    assert "Traceback" not in result.output


def test_campaign_in_latin1_names_its_line(tmp_path):
    text = CAMPAIGN.replace("name: tiny\n", "name: tiny\ndescription: heap at 38\xb0\n")
    path = tmp_path / "campaign.yaml"
    path.write_bytes(text.encode("latin-1"))
    result = _invoke(["validate", str(path)])
    assert result.exit_code == 2 and "campaign.yaml:2" in result.output and "not UTF-8" in result.output
    assert "Traceback" not in result.output


SIMULATE_SLIPS = [
    ("repeated --set", ["--set", "n_particles=1500", "--set", "n_particles=2000"], ["given twice"]),
    ("negative friction", ["--set", "soil-steel.static_friction=-0.4"],
     ["--set soil-steel.static_friction", "is negative"]),
    ("restitution above 1", ["--set", "soil-soil.restitution=1.5"],
     ["--set soil-soil.restitution", "restitution 1.5 is not physical"]),
    ("setting in mm", ["--set", "plate_radius=30"], ["--set plate_radius", "did you mean mm (0.03 m)?"]),
    ("unknown setting", ["--set", "plate_radus=0.03"], ["--set plate_radus", "not a setting of test 'funnel'"]),
    ("seed beyond INT_MAX", ["--seed", "10000000"], ["exceed LIGGGHTS' largest seed 2147483647"]),
    ("unknown test", ["--test", "funel"], ["--test", "'funel' is not one of"]),
]


@pytest.mark.parametrize("args,fragments", [c[1:] for c in SIMULATE_SLIPS], ids=[c[0] for c in SIMULATE_SLIPS])
def test_simulate_slip(tmp_path, args, fragments):
    path = write_campaign(tmp_path)
    test = [] if "--test" in args else ["--test", "funnel"]
    result = _invoke(["simulate", str(path), *test, *args, "--out", str(tmp_path / "sim")])
    assert result.exit_code == 2, result.output
    for fragment in fragments:
        assert fragment in result.output, result.output
    assert "Traceback" not in result.output and not (tmp_path / "sim" / "result.json").exists()


def test_largest_seed_index_is_accepted():
    from dem_calib.materials import prime_seed
    from dem_calib.simulate import INT_MAX, check_seed, max_seed_index
    top = max_seed_index()
    check_seed(top)
    assert prime_seed(3 * top + 2) <= INT_MAX < prime_seed(3 * (top + 1) + 2)


MEASURE_SLIPS = [
    ("flight time of 5 s", ["collision", "--drop-height", "0.2", "--landing-distance", "0.0098",
                            "--plate-length", "0.17", "--flight-time", "5"], 2,
     ["restitution 12.4, which is impossible"]),
    ("drop height in mm", ["collision", "--drop-height", "200", "--landing-distance", "0.0098",
                           "--plate-length", "0.17", "--flight-time", "0.16"], 2,
     ["--drop-height 200 m is not physical", "did you mean mm (0.2 m)?"]),
    ("slip angle above 90", ["slip", "--angle", "95"], 2, ["--angle 95 deg is not physical"]),
    ("negative slip angle", ["slip", "--angle", "-26.5"], 2, ["--angle -26.5 deg is negative"]),
    ("slip angle in radians", ["slip", "--angle", "0.46"], 0, ["warning: ", "did you mean radians (26.4 deg)?"]),
    ("roll distance in mm", ["roll", "--slope-length", "0.1", "--slope-angle", "45",
                             "--roll-distance", "158"], 2, ["did you mean mm (0.158 m)?"]),
]


@pytest.mark.parametrize("args,code,fragments", [c[1:] for c in MEASURE_SLIPS], ids=[c[0] for c in MEASURE_SLIPS])
def test_measure_slip(args, code, fragments):
    result = _invoke(["measure", *args])
    assert result.exit_code == code, result.output
    for fragment in fragments:
        assert fragment in result.output, result.output
    assert "Traceback" not in result.output


def test_measure_one_reading_has_no_std_and_prints_rows():
    result = _invoke(["measure", "slip", "--angle", "26.6", "--json"])
    out = json.loads(result.output)
    assert out["summary"]["static_friction"]["std"] is None
    assert {"test": "incline_slip", "response": "slip_angle", "value": 26.6, "std": None, "n": 1} in out["rows"]
    text = _invoke(["measure", "slip", "--angle", "26.6", "--angle", "27.0"]).output
    assert "test,response,value,std,n" in text and "incline_slip,slip_angle,26.8,0.283,2" in text


def test_status_counts_every_folder(tmp_path):
    """A finished run, a damaged status, a done status whose result.json is gone, a run
    never finished: each counted as what it is, the damaged ones run again next time."""
    runs = tmp_path / "out" / "runs"
    for key, status in [("a", '{"state": "done"}'), ("b", "{not json"), ("c", None), ("d", '{"state": "done"}')]:
        (runs / key).mkdir(parents=True)
        if status:
            (runs / key / "status.json").write_text(status)
    (runs / "a" / "result.json").write_text('{"responses": {"angle_of_repose": 38.0}}')
    result = _invoke(["status", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert "4 run folders" in result.output and "1 finished run: 1 done" in result.output
    assert "damaged b: status.json is unreadable" in result.output and "the next run runs it again" in result.output
    assert "damaged d: result.json is missing" in result.output
    assert "1 started but unfinished (the next run runs them again): c" in result.output
    out = json.loads(_invoke(["status", str(tmp_path / "out"), "--json"]).output)
    assert out["runs"] == 4 and [d["key"] for d in out["damaged"]] == ["b", "d"]
    assert out["interrupted"] == ["c"] and out["running"] == []


def test_a_youngs_modulus_is_the_campaign_of_its_shear_modulus(tmp_path):
    """E and the G it gives (E = 2 G (1 + nu)) make the same campaign: same dump, same hash."""
    from dem_calib.campaign.loading import load_campaign
    from dem_calib.manifest import campaign_sha256
    g = load_campaign(write_campaign(tmp_path, CAMPAIGN, "g.yaml"))
    e = load_campaign(write_campaign(tmp_path, CAMPAIGN.replace("shear_modulus: 7.9e10", "youngs_modulus: 2.054e11"),
                                     "e.yaml"))
    assert e.materials["steel"].shear_modulus == pytest.approx(7.9e10)
    assert e.materials["steel"].youngs_modulus == pytest.approx(2.054e11)
    assert campaign_sha256(e.model_dump(mode="json")) == campaign_sha256(g.model_dump(mode="json"))


def test_a_youngs_modulus_reaches_the_deck_as_given():
    """E = 2.0e11 Pa is written into decks as 2.0e11 (its G = E / 2.6 unrounded gives it
    back), also after a campaign's dump and reload."""
    from dem_calib.benchtests.common import contact
    steel = Material(density=7850, poisson=0.3, youngs_modulus=2.0e11)
    soil = Material(density=1610, poisson=0.36, shear_modulus=1.0e6, radius=0.001)
    pair = {"restitution": 0.5, "static_friction": 0.5, "rolling_friction": 0.2, "cohesion": 0.0}
    assert contact(soil, steel, pair, pair).youngs[1] == 2.0e11
    again = Material.model_validate(steel.model_dump())
    assert contact(soil, again, pair, pair).youngs[1] == 2.0e11
