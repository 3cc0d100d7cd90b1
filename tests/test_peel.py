"""Film-peel deck and parser without LIGGGHTS: the strip spans the periodic bed and is
pulled as set, and the parser reads forces and the cover from synthetic outputs."""

import numpy as np
import pytest
from click.testing import CliRunner

from campaign_text import write_campaign
from dem_calib.benchtests import bench_test, peel
from dem_calib.benchtests.common import RunFailed
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.source import CampaignError
from dem_calib.execution.build import build_run, deck_inputs
from dem_calib.decks.render import DeckError, lint, render
from dem_calib.materials import sphere_mass
from synthetic import assert_invalid_reading
from wall_campaign import PEEL_CAMPAIGN

R = 0.001
G = 9.81


@pytest.fixture
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, PEEL_CAMPAIGN))


def _settings(campaign, **kw):
    return type(campaign.tests["peel"]).model_validate(campaign.tests["peel"].model_dump() | kw)


def _vertices(stl):
    return np.array([[float(v) for v in line.split()[1:]] for line in stl.splitlines()
                     if line.strip().startswith("vertex")])


def _box(deck):
    return np.array(deck.split("region          domain block")[1].split()[:6], dtype=float).reshape(3, 2)


def test_deck_carries_the_film_values_and_the_strip_spans_the_bed(campaign):
    spec = build_run(campaign, "peel", {"soil-film.static_friction": 0.61}, 0, "test")
    deck = spec.files["in.deck"]
    lint(deck)
    assert "coefficientFriction peratomtypepair 2 0.75 0.61 0.61 0.61" in deck
    assert "boundary        p p f" in deck and "soft_particles  yes" in deck
    assert "mesh/surface/stress file strip.stl" in deck and "meshes strip" in deck
    assert "move/mesh mesh strip linear 0.01 0.0 0.0" in deck
    v, box = _vertices(spec.files["strip.stl"]), _box(deck)
    # 30 mm along the bed's whole period in x, 20 mm wide, 5 mm above the floor
    assert v[:, 0].min() == pytest.approx(box[0, 0]) and v[:, 0].max() == pytest.approx(box[0, 1])
    assert np.ptp(v[:, 0]) == pytest.approx(0.030) and np.ptp(v[:, 1]) == pytest.approx(0.020)
    assert np.all(v[:, 2] == pytest.approx(0.005))
    assert np.ptp(box[1]) == pytest.approx(0.020 + 2 * 0.008) and box[2, 0] < 0.0


def test_grain_counts_fill_the_bed_to_the_burial_depth(campaign):
    deck = build_run(campaign, "peel", {}, 0, "test").files["in.deck"]
    n_total = int(deck.split("variable ncover equal ")[1].split("-")[0])
    volume = n_total * sphere_mass(R, 1.0) / peel.PACKING_SETTLED
    assert volume / (0.030 * 0.036) == pytest.approx(0.005 + 0.009, rel=0.01)


def _deck_value(deck, before):
    return float(deck.split(before)[1].split()[0])


def test_coarse_grains_fill_the_same_bed_with_fewer_larger_grains(campaign):
    fine = build_run(campaign, "peel", {}, 0, "test").files["in.deck"]
    coarse = build_run(campaign, "peel", {}, 0, "test", settings_override={"grain_radius": 2 * R}).files["in.deck"]
    assert _deck_value(coarse, "radius constant") == pytest.approx(2 * R)
    # the Rayleigh time grows with the radius; the same bed volume holds 1/8 the grains
    assert _deck_value(coarse, "timestep") == pytest.approx(2 * _deck_value(fine, "timestep"))
    n = [int(d.split("variable ncover equal ")[1].split("-")[0]) for d in (fine, coarse)]
    assert n[1] == pytest.approx(n[0] / 8, rel=0.01)
    assert _box(coarse)[0] == pytest.approx(_box(fine)[0])
    with pytest.raises(ValueError, match="grain diameter"):
        build_run(campaign, "peel", {}, 0, "test", settings_override={"grain_radius": 2 * R, "burial_depth": 0.003})


def test_the_material_radius_keeps_the_deck_and_run_key(campaign):
    default = build_run(campaign, "peel", {}, 0, "test")
    explicit = build_run(campaign, "peel", {}, 0, "test", settings_override={"grain_radius": R})
    assert "grain_radius" not in default.settings
    assert explicit.files == default.files


def test_vertical_pull_lifts_the_strip_inside_the_box(campaign):
    spec = build_run(campaign, "peel", {}, 0, "test", settings_override={"pull_angle_deg": 90, "pull_distance": 0.02})
    deck = spec.files["in.deck"]
    vx, _, vz = (float(w) for w in deck.split("move/mesh mesh strip linear")[1].split()[:3])
    assert abs(vx) < 1e-15 and vz == pytest.approx(0.01)
    assert _box(deck)[2, 1] > 0.005 + 0.02


def test_build_refuses_a_pull_that_takes_the_strip_out_of_the_bed(campaign):
    with pytest.raises(ValueError, match="leave the bed"):
        build_run(campaign, "peel", {}, 0, "test", settings_override={"pull_distance": 0.012})
    with pytest.raises(ValueError, match="grain diameter"):
        build_run(campaign, "peel", {}, 0, "test", settings_override={"burial_depth": 0.001})


def test_peel_deck_takes_only_numbers_and_words(campaign):
    s = campaign.tests["peel"]
    ctx = bench_test("peel").build(s, deck_inputs(campaign, s, {}, 0))[0]
    render("peel", ctx)
    for key, bad in (("rolling_model", "epsd2\nshell touch PWNED"), ("strip_z", float("nan"))):
        with pytest.raises(DeckError):
            render("peel", ctx | {key: bad})


def test_a_peel_test_needs_its_wall_material(tmp_path):
    text = PEEL_CAMPAIGN.replace("  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6}\n", "").replace(
        "  soil-film: {restitution: 0.5, static_friction: 0.55, rolling_friction: 0.46}\n", "").replace(
        "  soil-film.static_friction: {low: 0.2, high: 0.9}\n  soil-film.restitution: {low: 0.3, high: 0.7}\n",
        "  soil-soil.restitution: {low: 0.3, high: 0.7}\n  soil-soil.rolling_friction: {low: 0.2, high: 0.7}\n")
    with pytest.raises(CampaignError, match="wall 'film' is not a declared material"):
        load_campaign(write_campaign(tmp_path, text))
    ok = CliRunner().invoke(main, ["validate", str(write_campaign(tmp_path, PEEL_CAMPAIGN, "ok.yaml"))])
    assert ok.exit_code == 0, ok.output


# ------------------------------------------------------------------ synthetic outputs

def _bed_dump(path, top=0.014):
    """Grains on a simple cubic lattice (spacing 2 R) over the 30 x 36 mm bed, layers at
    1, 3 mm (under the strip at 5 mm) and 7, 9, ... mm up to a surface at `top`."""
    xs, ys = np.arange(-0.014, 0.0141, 2 * R), np.arange(-0.017, 0.0171, 2 * R)
    zs = np.concatenate([[0.001, 0.003], np.arange(0.007, top, 2 * R)])
    x, y, z = (a.ravel() for a in np.meshgrid(xs, ys, zs, indexing="ij"))
    m = sphere_mass(R, 1610)
    rows = [f"{i + 1} 1 {a:.6e} {b:.6e} {c:.6e} {R} {m:.6e}" for i, (a, b, c) in enumerate(zip(x, y, z))]
    path.write_text("\n".join(["ITEM: TIMESTEP", "1000", "ITEM: NUMBER OF ATOMS", str(len(rows)),
                               "ITEM: BOX BOUNDS pp pp ff", "-0.015 0.015", "-0.018 0.018", "-0.002 0.03",
                               "ITEM: ATOMS id type x y z radius mass"] + rows) + "\n")
    over = (np.abs(y) < 0.010) & (z > 0.005)
    return G * m * over.sum()


def _run_dir(tmp_path, fx, fz, t, settled=1, pull_start=0.3):
    rows = "\n".join(f"{i * 500} {a:.6g} {b:.6g} 0.0 {c:.6g}" for i, (a, b, c) in enumerate(zip(t, fx, fz)))
    (tmp_path / "force.txt").write_text("# Time-averaged data for fix favg\n# TimeStep v_t v_fx v_fy v_fz\n"
                                        + rows + "\n")
    (tmp_path / "log.liggghts").write_text(
        f"DEMCALIB bed settled {settled} time 0.2 ke 1e-8 atoms 2000\nDEMCALIB pull start {pull_start}\n"
        "DEMCALIB final time 0.8 atoms 2000\n")
    return tmp_path


def test_parser_reads_a_horizontal_pull(tmp_path, campaign):
    """Before the pull the strip carries 0.05 N; drawn along +x, the grains' drag rises to
    a 0.03 N plateau (a peak of 0.032 N on the way) while the load on it eases to 0.045 N."""
    weight = _bed_dump(tmp_path / "bed.dump")
    t = np.arange(0.01, 0.8, 0.02)
    pulling = t > 0.3
    drag = np.where(pulling, 0.03 * (1 - np.exp(-(t - 0.3) / 0.05)), 0.0)
    drag[np.argmin(np.abs(t - 0.45))] = 0.032
    fz = np.where(pulling, -0.045, -0.05)
    r = bench_test("peel").parse(_run_dir(tmp_path, -drag, fz, t), campaign.tests["peel"])
    assert r["peel_force"] == pytest.approx(0.032)
    assert 0.025 < r["peel_force_mean"] < 0.03
    assert r["resting_load"] == pytest.approx(0.05) and r["normal_load"] == pytest.approx(0.045)
    # 10 x 15 columns of 4 grains above the strip, a flat surface 9 mm above it
    assert r["cover_weight"] == pytest.approx(weight) and weight == pytest.approx(600 * G * sphere_mass(R, 1610))
    assert r["cover_depth"] == pytest.approx(0.009)


def test_parser_reads_a_vertical_pull(tmp_path, campaign):
    """Lifted, the strip is held down by the cover it carries and the soil it shears."""
    _bed_dump(tmp_path / "bed.dump")
    t = np.arange(0.01, 0.8, 0.02)
    fz = np.where(t > 0.3, -0.07, -0.05)
    r = bench_test("peel").parse(_run_dir(tmp_path, np.zeros_like(t), fz, t), _settings(campaign, pull_angle_deg=90.0))
    assert r["peel_force"] == pytest.approx(0.07) and r["peel_force_mean"] == pytest.approx(0.07)


@pytest.mark.parametrize("change,kind", [("unsettled", "not_settled"), ("no_force", "missing_output"),
                                         ("bare", "not_buried")])
def test_parser_failure_classes(tmp_path, campaign, change, kind):
    _bed_dump(tmp_path / "bed.dump", top=0.006 if change == "bare" else 0.014)
    t = np.arange(0.01, 0.8, 0.02)
    _run_dir(tmp_path, -0.03 * (t > 0.3), -0.05 + 0 * t, t, settled=0 if change == "unsettled" else 1)
    if change == "no_force":
        (tmp_path / "force.txt").unlink()
    with pytest.raises(RunFailed) as err:
        bench_test("peel").parse(tmp_path, campaign.tests["peel"])
    assert err.value.kind == kind


def test_a_force_still_rising_at_the_end_of_the_pull_is_an_invalid_reading(tmp_path, campaign):
    """The grains' drag grows all through the pull: its peak is the pull's end, not the peel force."""
    _bed_dump(tmp_path / "bed.dump")
    t = np.arange(0.01, 0.8, 0.02)
    drag = np.where(t > 0.3, 0.03 * (t - 0.3) / 0.5, 0.0)
    assert_invalid_reading(bench_test("peel"), _run_dir(tmp_path, -drag, -0.05 + 0 * t, t), campaign.tests["peel"],
                           "steady_force", "over the pull's second half", "lengthen pull_distance")


def test_a_pull_too_short_to_level_off_is_an_invalid_reading(tmp_path, campaign):
    _bed_dump(tmp_path / "bed.dump")
    t = np.arange(0.01, 0.8, 0.02)
    assert_invalid_reading(bench_test("peel"), _run_dir(tmp_path, -0.03 * (t > 0.7), -0.05 + 0 * t, t, pull_start=0.7),
                           campaign.tests["peel"], "steady_force", "5 force samples during the pull, at least 8 needed")
