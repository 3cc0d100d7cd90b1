"""The material card of a calibration on the fake LIGGGHTS: its numbers are calibration.json's,
its property lines are the ones every bench-test deck carried, and real LIGGGHTS, given the
card, holds those values (read back through the fixes and seen in two rebounds)."""

import json
import shutil
import subprocess

import pytest

from campaign_text import write_campaign
from dem_calib.build import build_run
from dem_calib.config import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.report.material import campaign_hash, card_lines
from dem_calib.report.numbers import fmt, fmt_difference, fmt_p, fmt_pm, significant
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
    for pair, values in cal["fixed"].items():                # fixed values (LIGGGHTS' convention)
        for prop, v in values.items():
            if f"{pair}.{prop}" not in cal["parameters"]:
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
