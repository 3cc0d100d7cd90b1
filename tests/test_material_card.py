"""The material card of a calibration on the fake LIGGGHTS: its numbers are calibration.json's,
its property lines are the ones every bench-test deck carried, and real LIGGGHTS, given the
card, holds those values (read back through the fixes and seen in two rebounds)."""

import json
import shutil
import subprocess

import pytest

from campaign_text import write_campaign
from dem_calib.execution.build import build_run
from dem_calib.campaign.loading import load_campaign
from dem_calib.source import CampaignError
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.report.material import campaign_hash, card_lines
from dem_calib.numbers import fmt, fmt_difference, fmt_p, fmt_pm, significant
from dem_calib.report.pdf import write_report
from dem_calib.report.tables import write_tables
from fake_liggghts import FakeLauncher


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    folder = tmp_path_factory.mktemp("card")
    campaign = load_campaign(write_campaign(folder))
    result = run_campaign(campaign, folder / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                          launcher=FakeLauncher())
    write_tables(result)
    write_report(result)
    return result


def test_card_numbers_are_the_calibration(calibrated):
    out = calibrated.out
    cal = json.loads((out / "calibration.json").read_text())
    card = json.loads((out / "material.json").read_text())
    assert card["atom_types"] == {"soil": 1, "steel": 2}
    assert card["liggghts_version"] == "fake"               # from the runs' spec.json
    assert card["campaign_sha256"] == campaign_hash(calibrated.campaign)
    for name, p in cal["parameters"].items():
        pair, _, prop = name.rpartition(".")
        entry = card["pairs"][pair][prop]
        assert entry["calibrated"] and entry["value"] == p["value"]
        assert entry["value_liggghts"] == p.get("value_liggghts", p["value"])
        assert entry["interval_95"] == p["interval_95"] and entry["identified"] == p["identified"]
    for pair, values in cal["fixed"].items():                # fixed values, rolling in both conventions
        a, _, b = pair.partition("-")
        assert values["rolling_friction_edem"] == values["rolling_friction_liggghts"] / (2 if a == b else 1)
        for key, v in values.items():
            prop = key.removesuffix("_liggghts")
            if f"{pair}.{prop}" not in cal["parameters"] and not key.endswith("_edem"):
                assert card["pairs"][pair][prop]["value_liggghts"] == v and not card["pairs"][pair][prop]["calibrated"]
    assert not card["pairs"]["steel-steel"]["declared"]
    assert card["contact_model"]["pair_style"].startswith("gran model hertz tangential history cohesion sjkr")
    assert card["evidence"][0]["simulated_mean"] == cal["verification"][0]["simulated_mean"]
    text = (out / "material.liggghts").read_text()
    assert "soft_particles  yes" in text and "hard_particles  yes" in text
    assert "# atom types: 1 = soil, 2 = steel" in text
    assert "cohesionEnergyDensity peratomtypepair 2 50000 0 0 0" in text       # 6 digits, no float noise
    assert "youngsModulus peratomtype 2.72e+06 2.054e+11" in text
    assert "# soil: radius 0.001 m, density 1610 kg/m3, E 2.72e+06 Pa, G 1e+06 Pa, Poisson 0.36" in text


def test_card_lines_are_the_decks_lines(calibrated):
    """The card's property lines are those the verification runs' decks carried (one code
    path writes both): the same values a production deck gets."""
    c, cal = calibrated.campaign, calibrated.calibration
    values = {n: p["value"] for n, p in cal["parameters"].items()}
    deck = build_run(c, "funnel", values, 0, "fake").files["in.deck"].splitlines()
    card = json.loads((calibrated.out / "material.json").read_text())
    for line in card_lines(card):                          # the same numbers, to the card's 6 digits
        head = " ".join(line.split()[:6])                  # fix mN all property/global NAME peratomtype[pair]
        ran = next(d for d in deck if d.startswith(head + " "))
        assert [float(v) for v in line.split()[6:]] == pytest.approx([float(v) for v in ran.split()[6:]], rel=5e-7)


def test_report_outputs_and_rounding(calibrated):
    out = calibrated.out
    assert (out / "report.pdf").stat().st_size > 0
    pngs = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert pngs[0].startswith("01_answer") and any("anova" in p.lower() for p in pngs)
    assert (out / "parameters.csv").exists() and (out / "verification.csv").exists()
    assert fmt(42.95760971222395, "deg") == "43.0"
    assert fmt_pm(42.95760971222395, 1.5241325009195954, "deg", True) == "43.0 +- 1.5 deg"
    # other units: the spread to two significant digits, the mean to its decimal place
    assert fmt_pm(910.55, 7.95, "kg/m3", True) == "910.5 +- 8.0 kg/m3"
    assert fmt_pm(0.012803, 0.000397, "m") == "0.01280 +- 0.00040"
    assert significant(0.4996) == "0.500" and significant(52345) == "52300" and fmt(None) == ""
    # errors and tolerances: two significant digits, fixed notation, angles to 0.1 degree
    assert fmt_difference(-2.01e-4, "m") == "-0.00020" and fmt_difference(0.0205, "s") == "0.021"
    assert fmt_difference(-0.34, "deg") == "-0.3" and fmt_difference(0.0045, "m") == "0.0045"
    assert fmt(50000.0, "J/m3", True) == "50000 J/m3" and fmt_p(3e-6) == "< 0.0001" and fmt_p(0.01234) == "0.0123"


DECK = """\
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
region          domain block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box      2 domain
neighbor        0.0005 bin
neigh_modify    delay 0
include         material.liggghts
pair_style      gran model hertz tangential history rolling_friction epsd2
pair_coeff      * *
timestep        1e-7
create_atoms    1 single -0.00105 0.0 0.0 units box
create_atoms    1 single 0.00105 0.0 0.0 units box
create_atoms    1 single -0.00105 0.005 0.0 units box
create_atoms    2 single 0.00105 0.005 0.0 units box
set             atom * diameter 0.002 density 1610
group           left id 1 3
group           right id 2 4
velocity        left set 0.1 0.0 0.0 units box
velocity        right set -0.1 0.0 0.0 units box
fix             integr all nve/sphere
variable e11 equal f_m3[1][1]
variable e12 equal f_m3[1][2]
variable mu11 equal f_m4[1][1]
variable mu12 equal f_m4[1][2]
variable r11 equal f_m5[1][1]
variable r12 equal f_m5[1][2]
variable c11 equal f_m6[1][1]
variable E1 equal f_m1[1]
variable E2 equal f_m1[2]
run             20000
variable d11 equal vx[2]-vx[1]
variable d12 equal vx[4]-vx[3]
print "DEMCALIB rebound ${d11} ${d12}"
print "DEMCALIB values ${e11} ${e12} ${mu11} ${mu12} ${r11} ${r12} ${c11} ${E1} ${E2}"
"""


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_liggghts_reads_the_card(calibrated, tmp_path):
    """A deck that includes material.liggghts: LIGGGHTS accepts it (soft and hard moduli,
    after create_box), its fixes hold the card's values, and two head-on collisions (soil-
    soil, soil-steel; no cohesion in this pair style) rebound at the card's restitutions."""
    shutil.copy(calibrated.out / "material.liggghts", tmp_path / "material.liggghts")
    (tmp_path / "in.card").write_text(DECK)
    subprocess.run(["liggghts", "-in", "in.card", "-log", "log.liggghts"], cwd=tmp_path, timeout=120,
                   stdout=(tmp_path / "screen.txt").open("w"), stderr=subprocess.STDOUT, check=True)
    lines = {ln.split()[1]: [float(v) for v in ln.split()[2:]]
             for ln in (tmp_path / "log.liggghts").read_text().splitlines() if ln.startswith("DEMCALIB")}
    pairs = json.loads((calibrated.out / "material.json").read_text())["pairs"]
    ss, st = pairs["soil-soil"], pairs["soil-steel"]
    e11, e12, mu11, mu12, r11, r12, c11, E1, E2 = lines["values"]
    assert e11 == pytest.approx(ss["restitution"]["value_liggghts"], rel=1e-5)
    assert e12 == pytest.approx(st["restitution"]["value_liggghts"], rel=1e-5)
    assert mu11 == pytest.approx(ss["static_friction"]["value_liggghts"], rel=1e-5)
    assert mu12 == pytest.approx(st["static_friction"]["value_liggghts"], rel=1e-5)
    assert r11 == pytest.approx(ss["rolling_friction"]["value_liggghts"], rel=1e-5)
    assert r12 == pytest.approx(st["rolling_friction"]["value_liggghts"], rel=1e-5)
    assert c11 == pytest.approx(ss["cohesion"]["value_liggghts"], rel=1e-5)
    assert (E1, E2) == (pytest.approx(2.72e6, rel=1e-5), pytest.approx(2.054e11, rel=1e-5))
    d11, d12 = lines["rebound"]                      # approach speed 0.2 m/s
    assert d11 / 0.2 == pytest.approx(ss["restitution"]["value_liggghts"], abs=0.01)
    assert d12 / 0.2 == pytest.approx(st["restitution"]["value_liggghts"], abs=0.01)


# --- issue 29: the card in a real production deck -------------------------------------------

def _deck_line(deck: str, word: str) -> str:
    """A deck's `word ...` line with its spacing normalised."""
    return " ".join(next(ln for ln in deck.splitlines() if ln.split()[:1] == [word]).split())


def _card_for(tmp_path, text):
    from dem_calib.report.material import material_card
    from dem_calib.stages import CampaignResult
    campaign = load_campaign(write_campaign(tmp_path, text))
    return campaign, material_card(CampaignResult(campaign, tmp_path))


def test_card_states_the_runs_timestep_and_its_rayleigh_fraction(calibrated):
    """The timestep is the one the runs' decks used (runs/<key>/in.deck), its fraction of the
    Rayleigh time is timestep / rayleigh_time of the funnel's smallest grain (1 mm soil,
    no radius spread), in material.json and as a comment in material.liggghts."""
    from dem_calib.materials import rayleigh_time
    from dem_calib.report.material import deck_timestep
    out, c = calibrated.out, calibrated.campaign
    card = json.loads((out / "material.json").read_text())
    t = card["timestep"]
    keys = list(calibrated.runs.key)
    used = {deck_timestep((out / "runs" / k / "in.deck").read_text()) for k in keys}
    assert len(used) == 1 and t["timestep_s"] == used.pop()
    soil = c.materials["soil"]
    assert t["radius_m"] == 0.001 and t["material"] == "soil" and t["test"] == "funnel" and t["source"] == "runs"
    assert t["rayleigh_time_s"] == rayleigh_time(0.001, soil.density, soil.shear_modulus, soil.poisson)
    assert t["rayleigh_fraction"] == t["timestep_s"] / t["rayleigh_time_s"]
    assert t["rayleigh_fraction"] == pytest.approx(c.tests["funnel"].timestep_fraction, rel=1e-12)   # 0.3
    assert t["by_test"][0]["runs"] == len(keys)
    text = (out / "material.liggghts").read_text()
    assert (f"# timestep: the calibration's runs used {t['timestep_s']:.6g} s = {t['rayleigh_fraction']:.6g} of the "
            f"Rayleigh time {t['rayleigh_time_s']:.6g} s of soil grains of radius 0.001 m (test funnel") in text


def test_card_timestep_without_runs_is_the_rendered_decks(calibrated, tmp_path):
    """A card of a campaign with no finished runs takes the timestep its decks would get
    (rendered, not run): the same number."""
    from campaign_text import CAMPAIGN
    _, card = _card_for(tmp_path, CAMPAIGN)
    ran = json.loads((calibrated.out / "material.json").read_text())["timestep"]
    assert card["timestep"]["source"] == "rendered" and card["timestep"]["timestep_s"] == ran["timestep_s"]
    assert card["timestep"]["rayleigh_fraction"] == ran["rayleigh_fraction"]


def test_card_contact_lines_are_the_templates_lines(calibrated):
    """material.liggghts carries the pair_style and pair_coeff lines as commands, equal to
    what the funnel's template rendered for this campaign (cohesion sjkr with
    tangential_reduce on), and a commented mesh wall/gran line whose model part is the
    template's walls' and whose placeholders are marked."""
    c, cal = calibrated.campaign, calibrated.calibration
    values = {n: p["value"] for n, p in cal["parameters"].items()}
    deck = build_run(c, "funnel", values, 0, "fake").files["in.deck"]
    text = (calibrated.out / "material.liggghts").read_text()
    card = json.loads((calibrated.out / "material.json").read_text())
    assert _deck_line(text, "pair_style") == _deck_line(deck, "pair_style")
    assert _deck_line(deck, "pair_style").endswith("cohesion sjkr rolling_friction epsd2 tangential_reduce on")
    assert _deck_line(text, "pair_coeff") == _deck_line(deck, "pair_coeff") == "pair_coeff * *"
    assert "pair_style " + card["contact_model"]["pair_style"] == _deck_line(deck, "pair_style")
    walls = next(ln for ln in deck.splitlines() if ln.startswith("fix walls all wall/gran"))
    model = walls.split("fix walls all ", 1)[1].split(" mesh ", 1)[0]
    assert card["contact_model"]["wall"] == model
    line = card["contact_model"]["wall_mesh_line"]
    assert line == f"fix walls all {model} mesh n_meshes <N_MESHES> meshes <MESH_IDS>"
    assert f"# {line}" in text.splitlines() and "REPLACE <N_MESHES>" in text
    assert "wall-material types (2 = steel)" in text


def test_wall_line_with_cohesion_is_the_collision_templates(tmp_path):
    """Where a wall pair has cohesion the card's wall model takes `cohesion sjkr` (no
    tangential_reduce), as the collision template's wall against its plate does; a type map
    whose written pairs carry no cohesion gets a pair_style without it (no m6 line)."""
    from campaign_text import CAMPAIGN
    from dem_calib.report.material import card_liggghts
    text = (CAMPAIGN.replace("rolling_friction: 0.31}", "rolling_friction: 0.31, cohesion: 2000}")
            .replace(", cohesion: 50000", "")
            .replace("  funnel: {template: funnel", "  drop: {template: collision, material: soil, wall: steel}\n"
                                                      "  funnel: {template: funnel"))
    campaign, card = _card_for(tmp_path, text)
    deck = build_run(campaign, "drop", {}, 0, "fake").files["in.deck"]
    walls = next(ln for ln in deck.splitlines() if "wall/gran" in ln and " mesh " in ln)
    assert card["contact_model"]["wall"] == walls.split(" all ", 1)[1].split(" mesh ", 1)[0]
    assert card["contact_model"]["wall"].endswith("cohesion sjkr rolling_friction epsd2")
    assert "pair_style " + card["contact_model"]["pair_style"] == _deck_line(deck, "pair_style")
    soil_only = card_liggghts(card, ["soil"])                   # soil-soil has no cohesion here
    assert "cohesionEnergyDensity" not in soil_only
    assert _deck_line(soil_only, "pair_style") == "pair_style gran model hertz tangential history rolling_friction epsd2"
    assert "cohesion sjkr" not in soil_only
    both = card_liggghts(card, ["soil", "steel"])
    assert "cohesionEnergyDensity peratomtypepair 2 0 2000 2000 2000" in both
    assert _deck_line(both, "pair_style").endswith("cohesion sjkr rolling_friction epsd2 tangential_reduce on")


def _edem_table(card):
    import csv
    import io
    from dem_calib.report.material import card_edem_csv
    return list(csv.DictReader(io.StringIO(card_edem_csv(card))))


def test_edem_table_converts_back_to_the_card(calibrated, tmp_path):
    """material_edem.csv: materials (Poisson ratio, shear modulus, density) and declared
    interactions (restitution, static friction, rolling friction in EDEM's convention);
    each rolling value converted back (materials.edem_to_liggghts_rolling) is the card's
    LIGGGHTS value, to the table's 6 digits; the stand-in steel-steel is left out."""
    from dem_calib.materials import edem_to_liggghts_rolling
    from dem_calib.report.material import write_card
    card = json.loads((calibrated.out / "material.json").read_text())
    rows = _edem_table(card)
    mats = {r["material"]: r for r in rows if r["kind"] == "material"}
    assert set(mats) == {"soil", "steel"}
    for name, r in mats.items():
        m = card["materials"][name]
        assert (float(r["poisson"]), float(r["shear_modulus_Pa"]), float(r["density_kg_m3"])) == \
            (m["poisson"], m["shear_modulus"], m["density"])
    inter = {f"{r['material']}-{r['other']}": r for r in rows if r["kind"] == "interaction"}
    assert set(inter) == {"soil-soil", "soil-steel"}
    for pair, r in inter.items():
        a, _, b = pair.partition("-")
        e = card["pairs"][pair]
        back = edem_to_liggghts_rolling(float(r["rolling_friction_edem"]), particle_particle=(a == b))
        assert back == pytest.approx(e["rolling_friction"]["value_liggghts"], rel=1e-5)
        assert float(r["rolling_friction_liggghts"]) == pytest.approx(e["rolling_friction"]["value_liggghts"], rel=1e-5)
        assert float(r["restitution"]) == pytest.approx(e["restitution"]["value_liggghts"], rel=1e-5)
        assert float(r["static_friction"]) == pytest.approx(e["static_friction"]["value_liggghts"], rel=1e-5)
    assert float(inter["soil-soil"]["rolling_friction_edem"]) == \
        pytest.approx(card["pairs"]["soil-soil"]["rolling_friction"]["value_liggghts"] / 2, rel=1e-5)
    assert "SJKR" in inter["soil-soil"]["note"] and not inter["soil-steel"]["note"]
    assert all(len(v) <= 8 for r in rows for k, v in r.items() if k != "note" and v and k not in ("kind",))  # 6 digits
    calibrated_copy = type(calibrated)(calibrated.campaign, tmp_path, calibrated.stages)
    written = write_card(calibrated_copy)
    assert [p.name for p in written] == ["material.json", "material.liggghts", "material_edem.csv"]
    assert _edem_table(json.loads(written[0].read_text())) == rows


def test_rolling_friction_in_both_conventions_everywhere(calibrated, tmp_path):
    """Every rolling friction of material.json has value_liggghts and value_edem (and, where
    calibrated, interval_95_liggghts and interval_95_edem) with the campaign's convention
    named; for an EDEM-convention campaign the user's value is value_edem and LIGGGHTS'
    particle-particle value is twice it."""
    from campaign_text import CAMPAIGN
    card = json.loads((calibrated.out / "material.json").read_text())
    assert set(card["rolling_friction_conventions"]) == {"liggghts", "edem", "value"}
    for pair, e in card["pairs"].items():
        rf = e["rolling_friction"]
        src = e.get("stand_in_for", pair)
        factor = 2.0 if src.split("-")[0] == src.split("-")[1] else 1.0
        assert rf["convention"] == "liggghts" and rf["value"] == rf["value_liggghts"]
        assert rf["value_edem"] == rf["value_liggghts"] / factor
        if rf["calibrated"]:
            assert rf["interval_95_liggghts"] == rf["interval_95"]
            assert rf["interval_95_edem"] == [x / factor for x in rf["interval_95"]]
    _, edem = _card_for(tmp_path, CAMPAIGN.replace("name: tiny", "name: tiny\nrolling_friction_convention: edem"))
    ss, st = edem["pairs"]["soil-soil"]["rolling_friction"], edem["pairs"]["soil-steel"]["rolling_friction"]
    assert ss["convention"] == "edem" and ss["value"] == ss["value_edem"] == 0.5 and ss["value_liggghts"] == 1.0
    assert st["value"] == st["value_edem"] == st["value_liggghts"] == 0.31
    rows = {f"{r['material']}-{r['other']}": r for r in _edem_table(edem) if r["kind"] == "interaction"}
    assert float(rows["soil-soil"]["rolling_friction_edem"]) == 0.5      # what the user brought from EDEM


def test_tangential_reduce_off_reaches_decks_and_the_card(tmp_path):
    """A campaign whose tests say `tangential_reduce: false` renders SJKR without
    `tangential_reduce on` (LIGGGHTS' default, off), and its card's pair_style is that
    deck's; the default keeps `on` and the run key of a test that does not say it."""
    from campaign_text import CAMPAIGN
    from dem_calib.report.material import card_liggghts
    off = CAMPAIGN.replace("n_particles: 1500}", "n_particles: 1500, tangential_reduce: false}")
    campaign, card = _card_for(tmp_path, off)
    deck = build_run(campaign, "funnel", {}, 0, "fake").files["in.deck"]
    assert _deck_line(deck, "pair_style") == "pair_style gran model hertz tangential history cohesion sjkr " \
                                             "rolling_friction epsd2"
    assert "pair_style " + card["contact_model"]["pair_style"] == _deck_line(deck, "pair_style")
    assert card["contact_model"]["tangential_reduce"] is False
    assert _deck_line(card_liggghts(card), "pair_style") == _deck_line(deck, "pair_style")
    default = load_campaign(write_campaign(tmp_path, CAMPAIGN, "default.yaml"))
    said_on = load_campaign(write_campaign(tmp_path, CAMPAIGN.replace(
        "n_particles: 1500}", "n_particles: 1500, tangential_reduce: true}"), "on.yaml"))
    key = build_run(default, "funnel", {}, 0, "fake").key
    assert build_run(said_on, "funnel", {}, 0, "fake").key == key != build_run(campaign, "funnel", {}, 0, "fake").key
    assert _deck_line(build_run(default, "funnel", {}, 0, "fake").files["in.deck"], "pair_style").endswith(
        "tangential_reduce on")


def test_tests_with_two_tangential_reduce_values_are_refused_at_the_line(tmp_path):
    """One contact model per campaign: a second test with another tangential_reduce is
    refused, naming it, its line and the field (exit 2 from the CLI)."""
    from campaign_text import CAMPAIGN
    text = CAMPAIGN.replace("n_particles: 1500}\n", "n_particles: 1500}\n"
                            "  lift: {template: cylinder_lift, material: soil, wall: steel, tangential_reduce: false}\n")
    with pytest.raises(CampaignError) as err:
        load_campaign(write_campaign(tmp_path, text))
    message = str(err.value)
    assert "lift" in message and "tangential_reduce" in message and "funnel" in message
    assert "campaign.yaml:14: tests.lift: tangential_reduce: false differs from funnel's" in message, message
