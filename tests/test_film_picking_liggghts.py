"""The film-picking wheel on the real LIGGGHTS binary, in a short, narrow 1:5 bin with one
row of teeth: teeth that reach the buried film lift it out of the soil and take more
torque than teeth that stay above it; an elastic tooth bends back by its root torque over
its stiffness; film sheets (spheres on springs) hold together, fold and are lifted;
`dem-calib simulate` runs the test from a campaign."""

import json
import shutil

import numpy as np
import pytest
from click.testing import CliRunner

from campaign_text import write_campaign
from dem_calib import kinematics
from dem_calib.benchtests import film_picking
from dem_calib.benchtests.common import mark_values, marks
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

PICKING = """\
name: picking
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6}
interactions:
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22}
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-film: {restitution: 0.5, static_friction: 0.55, rolling_friction: 0.46}
  film-steel: {restitution: 0.5, static_friction: 0.45, rolling_friction: 0.40}
  film-film: {restitution: 0.57, static_friction: 0.52, rolling_friction: 0.40}
parameters:
  soil-soil.static_friction: {low: 0.6, high: 0.8}
  soil-soil.restitution: {low: 0.4, high: 0.6}
  soil-steel.static_friction: {low: 0.4, high: 0.6}
tests:
  picking: {template: film_picking, material: soil, wall: steel, film: film, bin_length: 1.5,
            bin_width: 0.1, tooth_rows: 1, film_pieces: 8, burial_top: 0.07, burial_bottom: 0.12,
            entry_slope: 1.0, rest_time: 0.05}
measurements:
  - {test: picking, response: pick_rate, value: 0.9, std: 0.05, n: 10}
stages:
  - {kind: plackett_burman}
engine: {jobs: 1, timeout_s: 600}
"""

#: tips 155 mm deep (through the film at 70-120 mm) or 40 mm deep (above it), full size
DEPTHS = {"deep": 0.155, "shallow": 0.04}
#: an elastic tooth's stiffness about its root (N m/rad, full size): a soft spring tine
STIFFNESS = 100.0
#: the default rigid pieces as the film-film calibration's sheets (3 x 3 touching spheres on springs)
SHEET = {"side": 0.008, "spheres_per_side": 3, "thickness": 0.0015, "flexible": True}


@pytest.fixture(scope="module")
def passes(tmp_path_factory):
    """Responses of one pass per tip depth, and of the deep pass with elastic teeth through
    film sheets (one pass for both, to save a pass; one LIGGGHTS at a time)."""
    tmp = tmp_path_factory.mktemp("picking")
    campaign = load_campaign(write_campaign(tmp, PICKING))
    launcher = Launcher()
    specs = {name: build_run(campaign, "picking", {}, 0, launcher.version,
                             settings_override={"penetration": depth})
             for name, depth in DEPTHS.items()}
    specs["elastic"] = build_run(campaign, "picking", {}, 0, launcher.version,
                                 settings_override={"penetration": DEPTHS["deep"], "tooth_stiffness": STIFFNESS,
                                                    "flake": SHEET})
    records = dict((s.key, r) for s, r in LocalExecutor(1).map(list(specs.values()), tmp / "out", launcher, 600))
    out = {}
    for name, spec in specs.items():
        rec = records[spec.key]
        assert rec["state"] == "done", (name, rec)
        out[name] = rec["responses"] | {"run_dir": tmp / "out" / "runs" / spec.key}
    out["settings"] = campaign.tests["picking"].model_copy(update={"penetration": DEPTHS["deep"]})
    return out


def test_teeth_through_the_film_lift_it_and_teeth_above_it_do_not(passes):
    deep, shallow = passes["deep"], passes["shallow"]
    assert deep["film_pieces"] == shallow["film_pieces"] == 8
    assert deep["pick_rate"] >= 0.5, deep
    assert shallow["pick_rate"] <= 0.25, shallow


def test_deeper_teeth_take_more_torque(passes):
    deep, shallow = passes["deep"], passes["shallow"]
    assert deep["torque_mean"] > 2.0 * shallow["torque_mean"] > 0.0, (deep, shallow)
    assert deep["torque_peak"] > deep["torque_mean"]
    # the tips reach the depth asked for (model m: 31 and 8 mm), within a grain
    assert deep["penetration_model"] == pytest.approx(0.031, abs=0.004), deep
    assert shallow["penetration_model"] == pytest.approx(0.008, abs=0.004), shallow


def test_simulate_runs_the_film_picking_test(tmp_path):
    path = write_campaign(tmp_path, PICKING)
    out = tmp_path / "sim"
    result = CliRunner().invoke(main, ["simulate", str(path), "--test", "picking",
                                       "--set", "penetration=0.04", "--set", "film_pieces=2",
                                       "--set", "bin_length=1.4", "--out", str(out)])
    assert result.exit_code == 0, result.output
    written = json.loads((out / "result.json").read_text())
    assert written["status"] == "done", written
    assert set(written["responses"]) >= {"torque_mean", "torque_peak", "pick_rate", "exposed_rate"}


def test_a_tooth_takes_load_while_its_tip_is_in_the_soil_and_less_about_its_root(passes):
    """Each tooth's own mesh: its torque about the axle is large while its tip (where the
    wheel's turn puts it) is below the settled surface and small while it is above, so the
    tooth geometry follows the deck's rotation; about its root, with the shorter arm, the
    torque is smaller but still resists the turn."""
    deep = passes["deep"]
    series = film_picking.torque_series(deep["run_dir"], passes["settings"])
    assert series.root.shape[1] == 6
    in_soil = np.abs(series.axis[series.engaged]).mean()
    out_of_soil = np.abs(series.axis[~series.in_soil & series.working[:, None]]).mean()
    assert in_soil > 10.0 * out_of_soil, (in_soil, out_of_soil)
    assert 0.0 < deep["tooth_torque_root_mean"] < deep["tooth_torque_axis_mean"], deep
    assert deep["tooth_torque_root_peak"] > deep["tooth_torque_root_mean"]
    # the teeth add up to the wheel: its summed force and torque about the stress module's point
    samples = np.loadtxt(deep["run_dir"] / film_picking.FORCE_FILE)[:, 1:]
    summed = samples[:, 1:-3].reshape(len(samples), 6, 6).sum(axis=1)
    hub0, _, _ = film_picking.travel(passes["settings"])
    at = mark_values(marks(deep["run_dir"])["pass"])
    v0 = film_picking.model(passes["settings"])["forward_speed"]
    axle = film_picking.axle_path(series.t, at["start"], at["dive_end"], hub0, v0,
                                  passes["settings"].entry_slope * v0)
    wheel = film_picking.torque_about(summed[:, :3], summed[:, 3:], samples[:, -3:], axle, kinematics.UP_CUT)
    assert series.wheel == pytest.approx(wheel, rel=1e-6, abs=1e-9)


def test_an_elastic_tooth_turns_back_by_its_root_torque_over_its_stiffness(passes):
    """With `tooth_stiffness` each tooth turns about its root, in the deck, by its root
    torque over the stiffness (a first-order lag of 2 ms): over the pass the mean turn is
    the mean root torque over k, and the soft tine bends by several degrees."""
    elastic, rigid = passes["elastic"], passes["deep"]
    s = passes["settings"].model_copy(update={"tooth_stiffness": STIFFNESS})
    series = film_picking.torque_series(elastic["run_dir"], s)
    engaged = series.engaged
    k_model = STIFFNESS * s.scale ** 4
    assert series.deflection[engaged].mean() == pytest.approx(series.root[engaged].mean() / k_model, rel=0.05)
    assert np.corrcoef(series.deflection[engaged], series.root[engaged])[0, 1] > 0.9
    assert elastic["tooth_deflection_mean"] > 3.0 and elastic["tooth_deflection_peak"] > 10.0, elastic
    assert rigid["tooth_deflection_mean"] == rigid["tooth_deflection_peak"] == 0.0
    assert elastic["film_pieces"] == 8


def test_film_sheets_hold_together_fold_and_are_lifted(passes):
    """The elastic pass's film pieces are sheets: they hold together under the teeth (90 %
    of the spring lengths over the pass within 1 % of rest, none stretched 10 %), they fold
    (a diagonal shorter than flat), and the deep teeth lift them as they lift rigid pieces."""
    sheets, rigid = passes["elastic"], passes["deep"]
    snapshots = film_picking.film_positions(sheets["run_dir"], 9)      # snapshots x sheets x 9 x 3
    grid = snapshots.reshape(*snapshots.shape[:2], 3, 3, 3)
    pitch = SHEET["side"] / SHEET["spheres_per_side"]                  # touching spheres: 2 r
    springs = np.concatenate([np.linalg.norm(np.diff(grid, axis=a), axis=-1).reshape(len(grid), -1)
                              for a in (2, 3)], axis=1)
    strain = np.abs(springs / pitch - 1.0)
    assert np.quantile(strain, 0.9) < 0.01 and strain.max() < 0.1, np.quantile(strain, [0.5, 0.9, 0.99, 1.0])
    diagonal = np.linalg.norm(grid[:, :, 0, 0] - grid[:, :, 2, 2], axis=-1) / (2.0 * pitch * np.sqrt(2.0))
    assert diagonal.min() < 0.9, diagonal.min()
    assert sheets["film_pieces"] == 8 and sheets["pick_rate"] >= 0.5 and rigid["pick_rate"] >= 0.5, (sheets, rigid)

