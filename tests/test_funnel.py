"""The funnel parser without LIGGGHTS, on synthetic heaps: a heap reads, and a heap too
small or too patchy to read is an invalid reading, never a result."""

import numpy as np
import pytest

from dem_calib.benchtests import bench_test, funnel
from synthetic import BASE_Z, assert_invalid_reading, dump_text, make_heap

TEST = bench_test("funnel")


def _run_dir(folder, x, y, z):
    """A finished funnel run of the grains x, y, z (the synthetic plate at BASE_Z; ours at 0)."""
    (folder / "final.dump").write_text(dump_text(1000, x, y, np.asarray(z) - BASE_Z, range(1, len(x) + 1)))
    (folder / "log.liggghts").write_text(f"DEMCALIB inserted atoms {len(x)}\n"
                                         f"DEMCALIB final settled 1 time 0.9 ke 1e-9 atoms {len(x)}\nDEMCALIB done\n")
    return folder


def _settings(n, **kw):
    return funnel.Settings(template="funnel", material="soil", plate_radius=0.03, n_particles=n, **kw)


def test_a_heap_reads(tmp_path):
    x, y, z = make_heap(30.0, r_foot=0.03)
    r = TEST.read(_run_dir(tmp_path, x, y, z), _settings(len(x)))
    assert r["angle_of_repose"] == pytest.approx(30.0, abs=2.0) and set(r) == set(TEST.responses)
    assert r["heap_height"] > 3 * 0.002


def test_too_few_grains_on_the_plate_is_an_invalid_reading(tmp_path):
    """600 grains poured, 450 of them rolled off the plate onto the catch floor."""
    x, y, z = (a[:150] for a in make_heap(30.0, r_foot=0.03))
    off = np.linspace(0, 2 * np.pi, 450, endpoint=False)
    x, y, z = np.r_[x, 0.04 * np.cos(off)], np.r_[y, 0.04 * np.sin(off)], np.r_[z, np.full(450, BASE_Z - 0.019)]
    assert_invalid_reading(TEST, _run_dir(tmp_path, x, y, z), _settings(600), "heap_grains",
                           "150 grains on the plate, at least 200 needed", "pour more grains")


def test_a_heap_covering_a_quarter_of_the_plate_has_no_mean_slope(tmp_path):
    x, y, z = make_heap(30.0, r_foot=0.04)
    quarter = (x > 0.002) & (y > 0.002)
    assert_invalid_reading(TEST, _run_dir(tmp_path, x[quarter], y[quarter], z[quarter]), _settings(int(quarter.sum())),
                           "sectors", "of 8 sectors, at least 4 needed", "fewer n_sectors")
