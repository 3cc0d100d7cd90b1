"""Cylinder-lift deck and parser without LIGGGHTS: geometry, lift, and the failure classes."""

import math

import numpy as np
import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.benchtests import bench_test, cylinder_lift
from dem_calib.benchtests.common import RunFailed
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.decks.render import lint
from synthetic import BASE_Z, assert_invalid_reading, dump_text, make_heap

LIFT = CAMPAIGN.replace("n_particles: 1500}\n", "n_particles: 1500}\n  lift: {template: cylinder_lift, "
                        "material: soil, wall: steel, cylinder_radius: 0.01, lift_speed: 0.02}\n")


@pytest.fixture
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, LIFT))


def _stl_extent(text):
    v = np.array([[float(x) for x in line.split()[1:]] for line in text.splitlines()
                  if line.strip().startswith("vertex")])
    return v.min(axis=0), v.max(axis=0)


def test_deck_lifts_the_tube_and_meshes_fit_the_box(campaign):
    spec = build_run(campaign, "lift", {}, 0, "test")
    deck = spec.files["in.deck"]
    lint(deck)
    assert "move/mesh mesh tube linear 0.0 0.0 0.02" in deck
    lo, hi = _stl_extent(spec.files["tube.stl"])
    assert np.hypot(hi[0], 0) == pytest.approx(0.01) and lo[2] == 0.0
    tube_h = hi[2]
    # the fill region fits in the tube; the box holds the tube lifted by its height
    fill_top = float(deck.split("region fill cylinder z")[1].split()[4])
    assert fill_top <= tube_h
    box_top = float(deck.split("region          domain block")[1].split()[5])
    assert box_top > 2 * tube_h
    # the default plate holds a 10-degree cone of the settled column's volume
    plate = _stl_extent(spec.files["plate.stl"])[1][0]
    volume = 1500 * 4 / 3 * math.pi * 0.001 ** 3 / cylinder_lift.PACKING_SETTLED
    assert math.pi * plate ** 3 * math.tan(math.radians(10)) / 3 > volume and plate > 0.03


def test_build_refuses_impossible_geometry(campaign):
    with pytest.raises(ValueError, match="4 grain diameters"):
        build_run(campaign, "lift", {}, 0, "test", settings_override={"cylinder_radius": 0.005})
    with pytest.raises(ValueError, match="cylinder height"):
        build_run(campaign, "lift", {}, 0, "test", settings_override={"cylinder_height": 0.02})


def _run_dir(tmp_path, x, y, z, column_height=0.04, settled=1, inserted=None):
    z = np.asarray(z) - BASE_Z                      # the synthetic plate is at BASE_Z; ours at 0
    (tmp_path / "final.dump").write_text(dump_text(1000, x, y, z, range(1, len(x) + 1)))
    n = len(x) if inserted is None else inserted
    (tmp_path / "log.liggghts").write_text(
        f"DEMCALIB inserted atoms {n}\nDEMCALIB column filled 1 time 0.25 height {column_height} ke 1e-10\n"
        f"DEMCALIB final settled {settled} time 1.45 start 0.25 ke 1e-12 atoms {n}\n")
    return tmp_path


def _settings(campaign, **kw):
    return type(campaign.tests["lift"]).model_validate(campaign.tests["lift"].model_dump() | kw)


def test_parser_reads_a_synthetic_heap(tmp_path, campaign):
    x, y, z = make_heap(30.0, r_foot=0.03)
    s = _settings(campaign, n_particles=len(x))
    r = bench_test("cylinder_lift").parse(_run_dir(tmp_path, x, y, z), s)
    assert r["angle_of_repose"] == pytest.approx(30.0, abs=2.0)
    assert r["runout"] == pytest.approx(r["r98"] / 0.01) and 2.2 < r["runout"] < 3.0
    assert r["particles_on_plate"] == len(x) and r["settle_time"] == pytest.approx(1.2)


def test_standing_column_fails(tmp_path, campaign):
    rng = np.random.default_rng(1)
    g = np.arange(-0.009, 0.0091, 0.002)
    X, Y, Z = (a.ravel() for a in np.meshgrid(g, g, np.arange(0.001, 0.04, 0.002), indexing="ij"))
    keep = np.hypot(X, Y) < 0.009
    x, y, z = X[keep] + rng.uniform(-1e-4, 1e-4, keep.sum()), Y[keep], Z[keep] + BASE_Z
    s = _settings(campaign, n_particles=len(x))
    with pytest.raises(RunFailed) as err:
        bench_test("cylinder_lift").parse(_run_dir(tmp_path, x, y, z, column_height=0.04), s)
    assert err.value.kind == "column_stands", err.value


@pytest.mark.parametrize("change,kind", [({"settled": 0}, "not_settled"), ({"inserted": 100}, "short_insertion")])
def test_parser_failure_classes(tmp_path, campaign, change, kind):
    x, y, z = make_heap(30.0, r_foot=0.03)
    s = _settings(campaign, n_particles=len(x))
    with pytest.raises(RunFailed) as err:
        bench_test("cylinder_lift").parse(_run_dir(tmp_path, x, y, z, **change), s)
    assert err.value.kind == kind


def test_heap_reaching_the_plate_edge_fails(tmp_path, campaign):
    x, y, z = make_heap(30.0, r_foot=0.03, base_radius=0.025)
    s = _settings(campaign, n_particles=len(x), plate_radius=0.025)
    with pytest.raises(RunFailed) as err:
        bench_test("cylinder_lift").parse(_run_dir(tmp_path, x, y, z), s)
    assert err.value.kind == "heap_truncated"


# --- validity of the readings -------------------------------------------------------------

def test_a_heap_on_a_quarter_of_the_plate_is_an_invalid_reading(tmp_path, campaign):
    x, y, z = make_heap(30.0, r_foot=0.03)
    q = (x > 0.002) & (y > 0.002)
    s = _settings(campaign, n_particles=int(q.sum()), plate_radius=0.05)
    assert_invalid_reading(bench_test("cylinder_lift"), _run_dir(tmp_path, x[q], y[q], z[q]), s, "sectors",
                           "a slope fitted in 2 of 8 sectors, at least 4 needed")


def test_too_few_grains_for_a_heap_is_an_invalid_reading(tmp_path, campaign):
    """200 grains inserted, 150 left on the plate."""
    x, y, z = (a[:150] for a in make_heap(30.0, r_foot=0.03))
    s = _settings(campaign, n_particles=200, plate_radius=0.05)
    assert_invalid_reading(bench_test("cylinder_lift"), _run_dir(tmp_path, x, y, z, inserted=200), s, "heap_grains",
                           "150 spheres on the plate, at least 200 needed")
