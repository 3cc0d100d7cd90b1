"""Silo-discharge deck and parser without LIGGGHTS: geometry, the flow-rate and bulk-density
reductions on synthetic data, and the failure classes."""

import math

import numpy as np
import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.benchtests import bench_test, discharge
from dem_calib.benchtests.common import RunFailed
from dem_calib.execution.build import build_run, deck_inputs
from dem_calib.campaign.loading import load_campaign
from dem_calib.decks.render import DeckError, lint, render
from synthetic import assert_invalid_reading

DISCHARGE = CAMPAIGN.replace("n_particles: 1500}\n", "n_particles: 1500}\n  silo: {template: discharge, "
                             "material: soil, wall: steel, silo_radius: 0.015, orifice_diameter: 0.012, "
                             "n_particles: 2000}\n")
GRAIN_MASS = 1610 * 4 / 3 * math.pi * 0.001 ** 3


@pytest.fixture
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, DISCHARGE))


def _vertices(text):
    return np.array([[float(x) for x in line.split()[1:]] for line in text.splitlines()
                     if line.strip().startswith("vertex")])


def test_deck_has_the_silo_orifice_and_fill(campaign):
    spec = build_run(campaign, "silo", {}, 0, "test")
    deck = spec.files["in.deck"]
    lint(deck)
    # one mesh wall holds floor, tube and gate; the gate drops away before the discharge
    assert "mesh n_meshes 3 meshes floor tube gate" in deck and deck.count("wall/gran") == 2
    assert "move/mesh mesh gate linear 0.0 0.0 -1.0" in deck
    assert "particles_in_region 2000" in deck and "soft_particles  yes" in deck and "hard_particles  yes" in deck
    floor, tube, gate = (_vertices(spec.files[f]) for f in ("floor.stl", "tube.stl", "gate.stl"))
    r_floor = np.hypot(floor[:, 0], floor[:, 1])
    assert r_floor.min() == pytest.approx(0.006) and r_floor.max() > 0.015 and np.all(floor[:, 2] == 0)
    assert np.hypot(gate[:, 0], gate[:, 1]).max() == pytest.approx(0.006) and np.all(gate[:, 2] == 0)
    assert np.hypot(tube[:, 0], tube[:, 1]) == pytest.approx(0.015) and tube[:, 2].min() == 0
    # the fill region fits in the tube, the meshes and the dropped gate in the box
    fill = deck.split("region fill cylinder z")[1].split()
    assert float(fill[2]) + 0.001 <= 0.015 and float(fill[4]) <= tube[:, 2].max()
    box = [float(v) for v in deck.split("region          domain block")[1].split()[:6]]
    assert box[1] >= r_floor.max() and box[5] >= tube[:, 2].max() and box[4] < -0.05
    # the fill region holds the grains at insertion's packing
    volume = math.pi * (float(fill[2]) - 0.001) ** 2 * (float(fill[4]) - float(fill[3]) - 0.002)
    assert 2000 * 4 / 3 * math.pi * 0.001 ** 3 / volume == pytest.approx(discharge.PACKING_AT_INSERTION, rel=0.01)


def test_annulus_meets_the_gate_edge_to_edge():
    ring = discharge.meshes.annulus(0.006, 0.02, 0.0, segments=32)
    disk = discharge.meshes.disk(0.006, 0.0, segments=32)
    inner = {tuple(np.round(v, 12)) for v in ring.reshape(-1, 3) if np.hypot(v[0], v[1]) < 0.0061}
    rim = {tuple(np.round(v, 12)) for v in disk.reshape(-1, 3) if np.hypot(v[0], v[1]) > 0.001}
    assert inner == rim
    normals = np.cross(ring[:, 1] - ring[:, 0], ring[:, 2] - ring[:, 0])
    assert np.all(normals[:, 2] > 0)
    area = 0.5 * np.linalg.norm(normals, axis=1).sum()
    assert area == pytest.approx(math.pi * (0.02 ** 2 - 0.006 ** 2), rel=0.01)


def test_build_refuses_an_orifice_that_would_jam_or_does_not_fit(campaign):
    with pytest.raises(ValueError, match="4 grain diameters"):
        build_run(campaign, "silo", {}, 0, "test", settings_override={"orifice_diameter": 0.007})
    with pytest.raises(ValueError, match="orifice diameter"):
        build_run(campaign, "silo", {}, 0, "test", settings_override={"orifice_diameter": 0.03})
    with pytest.raises(ValueError, match="grain diameter wide"):
        build_run(campaign, "silo", {}, 0, "test", settings_override={"orifice_diameter": 0.028})


def test_deck_takes_only_numbers_and_words(campaign):
    s = campaign.tests["silo"]
    ctx = bench_test("discharge").build(s, deck_inputs(campaign, s, {}, 0))[0]
    render("discharge", ctx)
    for key, bad in (("rolling_model", "epsd2\nshell touch PWNED"), ("gate_speed", float("nan")),
                     ("stall_fraction", "${shell touch PWNED}")):
        with pytest.raises(DeckError):
            render("discharge", ctx | {key: bad})


def _curve(rate=0.012, total=0.013, t_start=0.03, dt=0.005, noise=2e-5, seed=0):
    """A discharge curve: a start-up, a steady `rate` (kg/s) and a slowing tail to `total`."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 2.0, dt)
    steady = np.clip(rate * (t - t_start), 0, None)
    knee = 0.85 * total                                   # the tail: exponential approach
    tail = knee + (total - knee) * (1 - np.exp(-(steady - knee) / (total - knee)))
    m = np.where(steady < knee, steady, tail) + rng.normal(0, noise, t.size)
    return t, np.maximum.accumulate(np.clip(m, 0, None))


def test_flow_rate_of_a_synthetic_discharge():
    t, m = _curve()
    flow = discharge.flow_rate(t, m)
    assert flow.rate == pytest.approx(0.012, rel=0.01)
    assert flow.spread < 0.05 * flow.rate
    # the window is the steady part: 20 % to 80 % of the final discharged mass
    assert flow.window[0] == pytest.approx(0.03 + 0.2 * m[-1] / 0.012, abs=0.01)
    assert flow.window[1] == pytest.approx(0.03 + 0.8 * m[-1] / 0.012, abs=0.01)
    assert flow.window[1] < flow.discharge_time < 2.0


def test_flow_rate_spread_sees_an_unsteady_flow():
    t = np.arange(0.0, 1.0, 0.005)
    m = 0.01 * t + 0.0005 * np.sin(2 * np.pi * 3 * t)       # pulsing flow around 0.01 kg/s
    flow = discharge.flow_rate(t, m)
    assert flow.rate == pytest.approx(0.01, rel=0.1)
    assert flow.spread > 0.1 * flow.rate


def test_flow_rate_needs_a_flow():
    t = np.arange(0.0, 1.0, 0.005)
    with pytest.raises(ValueError, match="too few"):
        discharge.flow_rate(t, np.zeros_like(t))


def _bed(radius=0.015, height=0.02, phi=0.58, seed=0):
    """Grains of 1 mm at random in a cylinder, solid fraction `phi`, tops at most `height`."""
    rng = np.random.default_rng(seed)
    n = int(phi * math.pi * radius ** 2 * height / (4 / 3 * math.pi * 0.001 ** 3))
    rr = (radius - 0.001) * np.sqrt(rng.uniform(0, 1, n))
    a = rng.uniform(0, 2 * math.pi, n)
    return rr * np.cos(a), rr * np.sin(a), rng.uniform(0.001, height - 0.001, n)


def test_bed_height_and_bulk_density_of_a_synthetic_bed():
    x, y, z = _bed()
    h = discharge.bed_height(x, y, z + 0.001, 0.015, 0.004)
    assert h == pytest.approx(0.02, abs=0.0005)      # ~45 random grains a column: tops just under 20 mm
    rho = len(x) * GRAIN_MASS / (math.pi * 0.015 ** 2 * h)
    assert rho == pytest.approx(0.58 * 1610, rel=0.03)


def _run_dir(folder, rate=0.012, total_mass=0.0135, inserted=2000, filled=1, stopped=1, fraction=0.75,
             dt=0.005, stall=0.0):
    """A finished discharge run sampled every `dt` s; its flow stops for `stall` s when half
    of it has left."""
    t, m = _curve(rate=rate, total=fraction * total_mass, dt=dt)
    if stall:
        ts = t[np.argmax(m >= 0.5 * m[-1])]
        m = np.interp(np.where(t < ts, t, np.maximum(t - stall, ts)), t, m)
    x, y, z = _bed()
    lines = ["ITEM: TIMESTEP", "6000", "ITEM: NUMBER OF ATOMS", str(len(x)), "ITEM: BOX BOUNDS ff ff ff",
             "-0.02 0.02", "-0.02 0.02", "-0.07 0.05", "ITEM: ATOMS id type x y z radius mass"]
    lines += [f"{i + 1} 1 {a:.6e} {b:.6e} {c:.6e} 0.001 {GRAIN_MASS:.6e}" for i, (a, b, c) in enumerate(zip(x, y, z))]
    (folder / "settled.dump").write_text("\n".join(lines) + "\n")
    rows = "\n".join(f"{6000 + 124 * i} {a} {b}" for i, (a, b) in enumerate(zip(t, m)))
    (folder / "discharge.txt").write_text("# Time-averaged data for fix flow\n# TimeStep v_dt_open v_discharged\n"
                                          + rows + "\n")
    (folder / "log.liggghts").write_text(
        f"DEMCALIB inserted atoms {inserted}\n"
        f"DEMCALIB settled filled {filled} time 0.25 ke 1e-9 mass {total_mass} atoms {inserted}\n"
        f"DEMCALIB final stopped {stopped} time 2.25 open 0.25 discharged {m[-1]} mass {total_mass} left 500\n")
    return folder


def _settings(campaign, **kw):
    return type(campaign.tests["silo"]).model_validate(campaign.tests["silo"].model_dump() | kw)


def test_parser_reads_a_synthetic_run(tmp_path, campaign):
    test = bench_test("discharge")
    r = test.parse(_run_dir(tmp_path), campaign.tests["silo"])
    assert set(r) == set(test.responses)
    assert r["mass_flow_rate"] == pytest.approx(0.012, rel=0.02)
    assert r["discharged_fraction"] == pytest.approx(0.75, rel=0.01)
    assert r["bed_height"] == pytest.approx(0.02, abs=0.0005)
    # the synthetic grains' centres fill r < 14 mm, 1 < z < 19 mm evenly: the measuring
    # cylinder sees that density, the whole silo's (to the bed top) 0.58 of 1610 kg/m3
    n = len(_bed()[0])
    # (about 800 centres in the measuring cylinder: 4 % counting noise)
    assert r["solid_fraction"] == pytest.approx(n * 4 / 3 * math.pi * 1e-9 / (math.pi * 0.014 ** 2 * 0.018), rel=0.1)
    assert r["bulk_density"] == pytest.approx(r["solid_fraction"] * 1610, rel=1e-6)
    assert r["fill_density"] == pytest.approx(0.58 * 1610, rel=0.03)
    assert 0.7 < r["discharge_time"] < 1.0


@pytest.mark.parametrize("kw,kind", [({"inserted": 1800}, "short_insertion"), ({"filled": 0}, "not_settled"),
                                     ({"fraction": 0.3}, "jammed"), ({"stopped": 0}, "still_flowing")])
def test_failures_are_named(tmp_path, campaign, kw, kind):
    test = bench_test("discharge")
    with pytest.raises(RunFailed) as err:
        test.parse(_run_dir(tmp_path, **kw), campaign.tests["silo"])
    assert err.value.kind == kind and kind in test.failures


def test_an_empty_run_folder_is_missing_output(tmp_path, campaign):
    with pytest.raises(RunFailed) as err:
        bench_test("discharge").parse(tmp_path, campaign.tests["silo"])
    assert err.value.kind == "missing_output"
    # the marks without the files the parser reads are missing output too
    _run_dir(tmp_path)
    (tmp_path / "discharge.txt").unlink()
    with pytest.raises(RunFailed) as err:
        bench_test("discharge").parse(tmp_path, campaign.tests["silo"])
    assert err.value.kind == "missing_output"


def test_defaults_build_a_deck_from_template_and_material(campaign):
    s = discharge.Settings(template="discharge", material="soil")
    assert s.wall == "steel" and s.orifice_diameter == pytest.approx(8 * 0.002)
    files = bench_test("discharge").files(s, deck_inputs(campaign, s, {}, 0))
    lint(files["in.deck"])
    assert set(files) == {"in.deck", "floor.stl", "tube.stl", "gate.stl"}


def test_beverloo_rate():
    # W = C rho_b sqrt(g) (D - k d)^2.5
    assert discharge.beverloo_rate(900, 0.014, 0.002, c=0.58, k=1.5) == pytest.approx(
        0.58 * 900 * math.sqrt(9.81) * 0.011 ** 2.5)
    assert discharge.beverloo_rate(900, 0.002, 0.002) == 0.0


def test_a_garbled_run_folder_is_missing_output(tmp_path, campaign):
    _run_dir(tmp_path)
    log = tmp_path / "log.liggghts"
    log.write_text(log.read_text().replace("discharged", "disch"))
    with pytest.raises(RunFailed) as err:
        bench_test("discharge").parse(tmp_path, campaign.tests["silo"])
    assert err.value.kind == "missing_output"
    _run_dir(tmp_path)
    (tmp_path / "discharge.txt").write_text((tmp_path / "discharge.txt").read_text() + "99999 0.1\n")
    with pytest.raises(RunFailed) as err:
        bench_test("discharge").parse(tmp_path, campaign.tests["silo"])
    assert err.value.kind == "missing_output"


def test_a_flow_sampled_too_coarsely_for_its_window_is_an_invalid_reading(tmp_path, campaign):
    """Sampled every 0.1 s, the 20-80 % window of a 0.8 s discharge holds 5 samples."""
    assert_invalid_reading(bench_test("discharge"), _run_dir(tmp_path, dt=0.1), campaign.tests["silo"],
                           "steady_flow", "samples between 20% and 80%", "at least 8 needed", "shorten sample_time")


def test_a_flow_that_stalls_in_its_window_is_an_invalid_reading(tmp_path, campaign):
    """An arch holds the flow for 0.2 s halfway: one quarter of the window barely flows."""
    assert_invalid_reading(bench_test("discharge"), _run_dir(tmp_path, stall=0.2), campaign.tests["silo"],
                           "steady_flow", "59% of its 0.00702 kg/s, at most 40% allowed", "widen the orifice")
