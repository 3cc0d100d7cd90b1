"""The material card in a production deck with its own atom types (real LIGGGHTS): the
card written by `dem-calib card --types` for decks of 2, 3 and 5 types, materials in other
slots, included after create_box; a soil grain dropped at 1 m/s on a wall of a given type
rebounds at the restitution of that pair, read back from the simulation. (A grain of type
1 rests apart: LIGGGHTS refuses a granular run whose atom types do not start from 1.)"""

import json
import re

import pytest
from click.testing import CliRunner

from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.launcher import SCREEN, Launcher
from dem_calib.report.material import material_card
from dem_calib.execution.store import write_json
from dem_calib.stages import CampaignResult

from campaign_text import CAMPAIGN, write_campaign

DROP = """\
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.01 0.01 -0.01 0.01 -0.002 0.02 units box
create_box {ntypes} box
neighbor 0.0005 bin
neigh_modify delay 0
include card.liggghts
pair_style {pair_style}
pair_coeff * *
timestep 1e-6
fix wall all {wall} primitive type {wall_type} zplane 0.0
create_atoms {grain_type} single 0 0 0.002 units box
create_atoms 1 single 0.007 0.007 0.015 units box
set atom * diameter 0.002 density 1610
set atom 1 vz -1.0
fix integrate all nve/sphere
variable vz equal vz[1]
run 3000
print "DEMCALIB vz ${{vz}}"
"""


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """A calibration folder's material.json (the declared values of the tests' campaign:
    soil-soil e 0.5, soil-steel e 0.43)."""
    out = tmp_path_factory.mktemp("card")
    campaign = load_campaign(write_campaign(out, CAMPAIGN.replace(", cohesion: 50000", "")))
    write_json(out / "material.json", material_card(CampaignResult(campaign, out)))
    return out


@pytest.mark.liggghts
@pytest.mark.parametrize("types,grain,wall,restitution", [
    ("soil=1,steel=2", 1, 2, 0.43),
    ("soil=1,steel=2,steel=3", 1, 3, 0.43),
    ("steel=1,soil=2,steel=3,soil=4,steel=5", 4, 5, 0.43),
    ("steel=1,soil=2,steel=3,soil=4,steel=5", 4, 2, 0.5),          # a wall of soil's type: soil-soil
])
def test_a_grain_rebounds_at_its_pairs_restitution_in_any_type_map(folder, tmp_path, types, grain, wall, restitution):
    result = CliRunner().invoke(main, ["card", str(folder), "--types", types, "--file", str(tmp_path / "card.liggghts")])
    assert result.exit_code == 0, result.output
    card = (tmp_path / "card.liggghts").read_text()
    ntypes = types.count(",") + 1
    assert f"peratomtypepair {ntypes} " in card and f"create_box with {ntypes} atom types" in card
    model = json.loads((folder / "material.json").read_text())["contact_model"]
    (tmp_path / "in.deck").write_text(DROP.format(ntypes=ntypes, pair_style=model["pair_style"], wall=model["wall"],
                                                  wall_type=wall, grain_type=grain))
    outcome = Launcher().run(tmp_path, 120)
    screen = (tmp_path / SCREEN).read_text()
    assert outcome.returncode == 0, screen[-2000:]
    vz = float(re.search(r"DEMCALIB vz (\S+)", screen).group(1))
    assert vz == pytest.approx(restitution, abs=0.02)


@pytest.mark.parametrize("types,message", [
    ("soil=1,steel=3", "type 2 has no material"),
    ("soil=1,film=2", "'film' is not a material of this card"),
    ("soil=1,steel=1", "type 1 is given twice"),
    ("soil:1", "expected MATERIAL=TYPE"),
])
def test_a_type_map_that_cannot_be_written_is_refused(folder, types, message):
    result = CliRunner().invoke(main, ["card", str(folder), "--types", types])
    assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output, result.output


@pytest.mark.parametrize("text", [None, "{bad", '{"x": 1}', "[]"])
def test_a_missing_or_damaged_card_is_refused_without_a_traceback(tmp_path, text):
    if text is not None:
        (tmp_path / "material.json").write_text(text)
    result = CliRunner().invoke(main, ["card", str(tmp_path), "--types", "soil=1"])
    assert result.exit_code == 2 and "no readable material.json" in result.output, result.output
