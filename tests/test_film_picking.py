"""Film-picking deck and parser without LIGGGHTS: Froude scaling, the wheel mesh, the
torque about the moving axle and the film pieces' heights."""

import json
import math

import numpy as np
import pytest

from campaign_text import write_campaign
from dem_calib import kinematics
from dem_calib.benchtests import bench_test, film_picking
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.decks.render import lint
from synthetic import assert_invalid_reading
from test_film_picking_liggghts import PICKING


@pytest.fixture
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, PICKING))


def _vertices(stl):
    return np.array([[float(x) for x in line.split()[1:]] for line in stl.splitlines()
                     if line.strip().startswith("vertex")])


def test_model_keeps_the_speed_ratio_and_froude_number():
    s = film_picking.Settings(template="film_picking", material="soil")
    m = film_picking.model(s)
    full_omega = kinematics.angular_speed(80.0)
    assert m["radius"] == pytest.approx(0.06)
    assert kinematics.speed_ratio(m["omega"], m["radius"], m["forward_speed"]) == pytest.approx(
        kinematics.speed_ratio(full_omega, 0.30, 1.38))
    assert m["radius"] * m["omega"] ** 2 == pytest.approx(0.30 * full_omega ** 2 * 1.0)  # R w^2 / g kept
    # default tips: Eq. 10's requirement for the 150 mm layer, up-cut (155.2 mm)
    assert film_picking.penetration(s) == pytest.approx(0.1552, abs=1e-3)
    assert film_picking.torque_to_full_size(s, 1.0) == pytest.approx(625.0)


def test_wheel_mesh_has_its_teeth_at_the_tip_radius():
    s = film_picking.Settings(template="film_picking", material="soil", teeth=4, tooth_rows=2)
    tris = film_picking.wheel_mesh(s, (0.1, 0.2))
    assert tris.shape == (4 * 2 * 12, 3, 3)
    r = np.hypot(tris[..., 0] - 0.1, tris[..., 2] - 0.2)
    half = 0.5 * 0.2 * s.tooth_width
    assert r.max() == pytest.approx(math.hypot(0.06, half))
    assert r.min() == pytest.approx(math.hypot(0.06 - 0.03, half))
    assert np.abs(tris[..., 1]).max() == pytest.approx(0.01 + half)   # rows in the middle of 20 mm lanes


def test_deck_renders_three_types_and_moves_the_wheel(campaign):
    spec = build_run(campaign, "picking", {}, 0, "test")
    deck = spec.files["in.deck"]
    lint(deck)
    assert "create_box      3 domain" in deck
    assert "coefficientFriction peratomtypepair 3 0.74 0.5 0.55 0.5 0.5 0.45 0.55 0.45 0.52" in deck
    # EDEM rolling values: same-material pairs doubled (soil-soil, film-film)
    assert "coefficientRollingFriction peratomtypepair 3 0.44 0.31 0.46 0.31 0.31 0.4 0.46 0.4 0.8" in deck
    # a mesh per tooth (teeth x rows), each moved, each one's force and torque sampled
    n = campaign.tests["picking"].teeth * campaign.tests["picking"].tooth_rows
    assert sorted(spec.files) == sorted(["in.deck"] + [f"tooth{i}.stl" for i in range(n)])
    assert deck.count("move/mesh mesh tooth") == 2 * n and deck.count("axis 0.0 -1 0.0") == n
    assert f"mesh n_meshes {n} meshes tooth0" in deck
    sampled = deck.split("fix favg all ave/time")[1].splitlines()[0]
    assert sampled.count("f_tooth") == 6 * n + 3
    v = np.concatenate([_vertices(spec.files[f"tooth{i}.stl"]) for i in range(n)])
    box = [float(x) for x in deck.split("region          domain block")[1].split()[:6]]
    assert v[:, 0].min() > box[0] and v[:, 2].max() < box[5]


def test_an_elastic_tooth_gets_its_turn_in_the_deck_and_a_lag_too_short_is_refused(campaign):
    spec = build_run(campaign, "picking", {}, 0, "test", settings_override={"tooth_stiffness": 50.0})
    deck, n = spec.files["in.deck"], campaign.tests["picking"].teeth * campaign.tests["picking"].tooth_rows
    assert deck.count("rotate/variable") == n and deck.count("ave running") == n
    # the model's stiffness is the full-size one times k^4 (torque k^4, angle kept)
    assert f"/{50.0 * 0.2 ** 4}-v_th0)/0.002" in deck
    with pytest.raises(ValueError, match="deflection_time"):
        build_run(campaign, "picking", {}, 0, "test", settings_override={"tooth_stiffness": 50.0,
                                                                        "deflection_time": 1e-5})


#: the rigid default pieces as the film-film calibration's sheets: 3 x 3 touching spheres on springs
SHEET = {"side": 0.008, "spheres_per_side": 3, "thickness": 0.0015, "flexible": True}


def _data_atoms(data):
    """(id type x y z diameter density molecule) rows of a data file's Atoms section."""
    section = data.split("Atoms")[1].split("Bonds")[0]
    return np.array([[float(x) for x in line.split()] for line in section.strip().splitlines()])


def test_film_sheets_are_read_whole_into_their_layer_and_the_soil_keeps_its_grains(campaign):
    """Flexible pieces are sheets placed by dem-calib (LIGGGHTS has no bond insertion): in
    a data file of three atom types, every sheet's spheres of the film type, whole inside
    the bin and within the burial layer the rigid pieces are inserted into; the soil fill
    asks for the sheets' extra spheres, so the bed gets the same grains; the timestep
    integrates the springs."""
    rigid = build_run(campaign, "picking", {}, 0, "test").files["in.deck"]
    spec = build_run(campaign, "picking", {}, 0, "test", settings_override={"flake": SHEET})
    deck, data = spec.files["in.deck"], spec.files["sheets.data"]
    lint(deck)
    assert "atom_style      hybrid sphere molecular" in deck and "read_data       sheets.data" in deck
    assert "multisphere" not in deck.split("pair_coeff")[1] and "fix integrfilm film nve" in deck and "create_box" not in deck
    s = campaign.tests["picking"].model_copy(update={"flake": film_picking.flakes.Flake(**SHEET)})
    atoms, r = _data_atoms(data), film_picking.flake_radius(s)
    assert "3 atom types" in data and f"{8 * 20} bonds" in data           # 12 grid and 8 diagonal springs a sheet
    assert len(atoms) == 8 * 9 and set(atoms[:, 1]) == {3} and len(set(atoms[:, 7])) == 8
    assert atoms[:, 5] == pytest.approx(2.0 * r)
    layer = [float(x) for x in rigid.split("region filmfill block")[1].split()[:6]]
    x, y, z = atoms[:, 2], atoms[:, 3], atoms[:, 4]
    assert layer[0] + r <= x.min() and x.max() <= layer[1] - r and np.abs(y).max() <= layer[3] - r
    assert layer[4] + r <= z.min() and z.max() <= layer[5] - r
    fill = lambda d: int(d.split("region fill particles_in_region")[1].split()[0])
    assert fill(deck) == fill(rigid) - 8 + 8 * 9        # a rigid piece counts once, a sheet by its spheres
    film = campaign.materials["film"]
    timestep = float(deck.split("timestep        ")[1].split()[0])
    assert timestep <= film_picking.flakes.sheet_timestep(s.flake, r, film.density, film.shear_modulus, film.poisson)
    with pytest.raises(ValueError, match="film_pieces: 500 sheets do not fit in the burial layer"):
        build_run(campaign, "picking", {}, 0, "test", settings_override={"flake": SHEET, "film_pieces": 500})


def test_build_refuses_a_bin_too_short_for_the_pass(campaign):
    with pytest.raises(ValueError, match="too short"):
        build_run(campaign, "picking", {}, 0, "test", settings_override={"bin_length": 0.6})


def test_torque_about_the_axle_from_the_reference_point():
    # 2 N pushing back (-x) on a tip 0.05 m below the axle resists an up-cut wheel
    # (tip moving +x at the bottom) with 0.1 N m, wherever the stress module's point is
    axle = np.array([[0.3, 0.0, 0.1]])
    tip = axle + [0.0, 0.0, -0.05]
    force = np.array([[-2.0, 0.0, 0.0]])
    for point in (axle, np.array([[0.0, 0.0, 0.0]])):
        torque = np.cross(tip - point, force)
        assert film_picking.torque_about(force, torque, point, axle, kinematics.UP_CUT)[0] == pytest.approx(0.1)


def test_a_tooth_root_and_tip_turn_with_the_wheel_and_its_root_torque_takes_the_shorter_arm():
    """Tooth 0 of 4 starts 45 degrees from straight down (about +y); an up-cut wheel turns
    it back, so after pi/4 it points straight down. A force on its tip against the turn
    acts about the root with the tooth's length as arm and about the axle with the radius."""
    s = film_picking.Settings(template="film_picking", material="soil", teeth=4, tooth_rows=1, scale=1.0,
                              radius=0.30, tooth_length=0.10)
    assert film_picking.tooth_direction(s, 0, 0.0) == pytest.approx([-math.sqrt(0.5), 0.0, -math.sqrt(0.5)])
    assert film_picking.tooth_direction(s, 0, math.pi / 4) == pytest.approx([0.0, 0.0, -1.0])
    omega = film_picking.model(s)["omega"]
    t = np.array([1.0, 1.0 + math.pi / 4 / omega])           # start, then tooth 0 straight down
    axle = np.array([[0.5, 0.0, 0.4], [0.6, 0.0, 0.4]])
    point = np.zeros((2, 4, 3))                               # each tooth's stress module point, anywhere
    force = np.zeros((2, 4, 3))
    force[1, 0] = [-2.0, 0.0, 0.0]                            # on tooth 0's tip, against an up-cut turn
    tip = axle[1] + [0.0, 0.0, -0.30]
    torque = np.zeros((2, 4, 3))
    torque[1, 0] = np.cross(tip - point[1, 0], force[1, 0])
    root, axis, in_soil = film_picking.tooth_torques(s, t, np.concatenate([force, torque], axis=2), point, axle,
                                                    1.0, surface=0.2)
    assert root[1, 0] == pytest.approx(2.0 * 0.10) and axis[1, 0] == pytest.approx(2.0 * 0.30)
    assert root[1, 1:] == pytest.approx(0.0)
    # tooth 0's tip (z 0.1) is below the surface at 0.2; tooth 2 points up; 1 and 3 at 45 degrees
    assert in_soil[1].tolist() == [True, False, False, False]


def test_axle_path_dives_then_runs_level():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    path = film_picking.axle_path(t, 1.0, 2.0, (0.1, 0.5), 0.2, 0.05)
    assert path[:, 0] == pytest.approx([0.1, 0.1, 0.3, 0.5])
    assert path[:, 2] == pytest.approx([0.5, 0.5, 0.45, 0.45])


def test_film_heights_follow_each_piece(tmp_path):
    def snapshot(step, zs):
        rows = "\n".join(f"{i + 1} 3 0.0 0.0 {z}" for i, z in enumerate(zs))
        return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(zs)}\nITEM: BOX BOUNDS ff ff mm\n"
                f"0 1\n0 1\n0 1\nITEM: ATOMS id type x y z\n{rows}\n")
    # two pieces of two spheres: the first rises to 0.1 and falls back, the second stays
    text = snapshot(0, [0.01, 0.01, 0.02, 0.02]) + snapshot(10, [0.1, 0.1, 0.02, 0.02]) \
        + snapshot(20, [0.05, 0.05, 0.02, 0.02])
    (tmp_path / "film.dump").write_text(text + "ITEM: TIMESTEP\n30\nITEM: NUMBER OF ATOMS\n4\n")
    highest, last = film_picking.film_heights(tmp_path, 2)
    assert highest == pytest.approx([0.1, 0.02]) and last == pytest.approx([0.05, 0.02])


# --- the parser on a synthetic pass --------------------------------------------------------

def _pass_dir(run_dir, s, surface_drop=0.0, torque=0.01, bend=0.0):
    """A finished pass: a level bed whose surface lies `surface_drop` (model m) under the bin's
    depth, the tips `penetration` below that depth at full depth, a steady model `torque`
    (N m) against the turning, and half of the 8 film pieces lifted out; with elastic teeth
    (`s.tooth_stiffness`) every tooth bent back by `bend` rad about its root."""
    m = film_picking.model(s)
    hub0, _, end_x = film_picking.travel(s)
    v0, r = m["forward_speed"], s.grain_radius
    start = 0.5
    dive_end = start + (hub0[1] - (m["bin_depth"] + m["radius"] - m["penetration"])) / (s.entry_slope * v0)
    t = np.arange(start, start + (end_x - hub0[0]) / v0 + 0.1, 0.01)
    axle = film_picking.axle_path(t, start, dive_end, hub0, v0, s.entry_slope * v0)
    sense = kinematics.ROTATIONS[s.rotation]
    n = s.teeth * s.tooth_rows                                # the torque shared by every tooth
    tooth = f" 0 0 0 0 {sense * torque / n:.6g} 0" * n
    rows = [f"{i} {a:.6g}{tooth} {p[0]:.6g} {p[1]:.6g} {p[2]:.6g}" for i, (a, p) in enumerate(zip(t, axle))]
    if s.tooth_stiffness is not None:          # each tooth's turn and its own reference point
        rows = [row + f" {sense * bend:.6g} {p[0]:.6g} {p[1]:.6g} {p[2]:.6g}" * n for row, p in zip(rows, axle)]
    (run_dir / "force.txt").write_text("# Time-averaged data\n# TimeStep v_t ...\n" + "\n".join(rows) + "\n")
    surface = m["bin_depth"] - surface_drop
    xs, ys = np.arange(r, m["bin_length"] - r, 2 * r), np.arange(-m["bin_width"] / 2 + r, m["bin_width"] / 2, 2 * r)
    grains = [f"{i + 1} 1 {x:.6g} {y:.6g} {surface - r:.6g} {r} 1e-4"
              for i, (x, y) in enumerate((x, y) for x in xs for y in ys)]
    (run_dir / "bed.dump").write_text("\n".join(["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(len(grains)),
                                                 "ITEM: BOX BOUNDS ff ff ff", "0 1", "0 1", "0 1",
                                                 "ITEM: ATOMS id type x y z radius mass"] + grains) + "\n")
    buried, lifted = surface - 0.02, surface + 2 * s.flake.side

    def snapshot(zs):
        rows = [f"{9 * k + j + 1} 3 0 0 {z:.6g}" for k, z in enumerate(zs) for j in range(9)]
        return "\n".join(["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", str(len(rows)), "ITEM: BOX BOUNDS ff ff ff",
                          "0 1", "0 1", "0 1", "ITEM: ATOMS id type x y z"] + rows) + "\n"
    (run_dir / "film.dump").write_text(snapshot([buried] * 8) + snapshot([lifted] * 4 + [buried] * 4))
    (run_dir / "log.liggghts").write_text(
        f"DEMCALIB inserted soil {len(grains)} film_spheres 72\n"
        f"DEMCALIB bed settled 1 time 1.0 ke 1e-9 top {surface} dive 0.01\n"
        f"DEMCALIB pass start {start} dive_end {dive_end} surface {surface}\n"
        f"DEMCALIB final time {t[-1]} atoms {len(grains) + 72}\nDEMCALIB done\n")
    return run_dir


def test_parser_reads_a_synthetic_pass(tmp_path, campaign):
    s = campaign.tests["picking"]
    r = bench_test("film_picking").read(_pass_dir(tmp_path, s), s)
    assert r["pick_rate"] == 0.5 and r["exposed_rate"] == 0.5 and r["film_pieces"] == 8
    assert r["penetration_model"] == pytest.approx(film_picking.model(s)["penetration"], abs=1e-6)
    assert r["torque_mean"] == pytest.approx(0.01 / s.scale ** 4, rel=1e-5)
    # a tooth's share, and a pure torque (no force) is the same about its root as about the axle
    n = s.teeth * s.tooth_rows
    for key in ("tooth_torque_axis_mean", "tooth_torque_root_mean", "tooth_torque_root_peak"):
        assert r[key] == pytest.approx(0.01 / n / s.scale ** 4, rel=1e-4)


def test_teeth_skimming_the_soil_are_an_invalid_reading(tmp_path, campaign):
    """The bed settled 19 mm (model) under where the deck expected it: the tips ran 6 mm deep."""
    s = campaign.tests["picking"]
    assert_invalid_reading(bench_test("film_picking"), _pass_dir(tmp_path, s, surface_drop=0.019), s, "engaged",
                           "ran 6.0 mm below the settled surface (model), under 50% of the 25.0 mm asked",
                           "raise penetration")


def test_soil_that_does_not_resist_the_teeth_is_an_invalid_reading(tmp_path, campaign):
    s = campaign.tests["picking"]
    assert_invalid_reading(bench_test("film_picking"), _pass_dir(tmp_path, s, torque=-0.01), s, "engaged",
                           "a mean torque of -0.01 N m (model)")


def test_film_heights_leave_out_a_snapshot_cut_mid_line(tmp_path):
    rows = "\n".join(f"{i + 1} 3 0.0 0.0 0.02" for i in range(4))
    snap = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\nITEM: ATOMS id type x y z\n"
    (tmp_path / "film.dump").write_text(snap + rows + "\n" + snap + rows.replace("0.02", "0.25")[:-2])
    highest, last = film_picking.film_heights(tmp_path, 2)
    assert highest == pytest.approx([0.02, 0.02]) and last == pytest.approx([0.02, 0.02])


def test_the_replication_report_draws_each_tooth_through_a_pass(tmp_path, campaign):
    """A `simulate` folder of the picking test gets the Figure 11 page: one line per tooth
    of the first row about its root, and the wheel's total about the axle."""
    from dem_calib.report.replication import Output, torque_figures
    s = campaign.tests["picking"]
    run_dir = tmp_path / "sim" / "runs" / "abc"
    run_dir.mkdir(parents=True)
    _pass_dir(run_dir, s)
    (run_dir / "spec.json").write_text(json.dumps({"template": "film_picking", "settings": s.model_dump(mode="json")}))
    (tmp_path / "sim" / "result.json").write_text(json.dumps({"test": "picking", "key": "abc", "status": "done",
                                                              "seed": 0, "responses": {}}))
    (fig,) = torque_figures({"picking": Output("picking", (tmp_path / "sim",))})
    top, bottom = fig.axes
    assert len(top.lines) == s.teeth + 1                      # the teeth and the zero line
    assert [t.get_text() for t in bottom.get_legend().get_texts()] == ["wheel (all teeth)"]
    assert "Figure 11" in top.get_title()


def test_the_figure_draws_how_far_elastic_teeth_bend(tmp_path, campaign):
    """With elastic teeth the Figure 11 page gets a third panel: each tooth's bend about its
    root (deg), its mean at full depth written on it."""
    from dem_calib.report.tooth_torque_plot import tooth_torque_plot
    s = campaign.tests["picking"].model_copy(update={"tooth_stiffness": 50.0})
    fig = tooth_torque_plot(_pass_dir(tmp_path, s, bend=0.1), s)
    top, bottom, bend = fig.axes
    assert len(bend.lines) == s.teeth + 1
    assert np.nanmax(bend.lines[0].get_ydata()) == pytest.approx(np.degrees(0.1), rel=1e-4)
    assert "mean 5.7 deg" in bend.texts[0].get_text() and "50 N m/rad" in bend.get_ylabel()
