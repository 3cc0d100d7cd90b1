"""Direct shear box without LIGGGHTS: the quasi-static speed, the lid (its grid, its load),
the frictionless walls, the box's geometry, and the shear-curve reductions and failure
classes on synthetic run folders."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from dem_calib.benchtests import bench_test, direct_shear as ds, lid as dead_load
from dem_calib.benchtests.common import Contact, RunFailed
from lid_decks import PP, PW, R, SOIL, deck_line, inputs, vertices
from synthetic import assert_invalid_reading

TEST = bench_test("direct_shear")


def settings(**kw) -> ds.Settings:
    return ds.Settings(template="direct_shear", material="soil", **kw)


def deck(s: ds.Settings, **kw) -> dict[str, str]:
    return TEST.files(s, inputs(TEST, s, **kw))


# --- the shear's speed ---------------------------------------------------------------------

def test_the_default_speed_has_the_quasi_static_inertial_number():
    for sigma, rho in ((5000.0, 1610.0), (2500.0, 2650.0), (3.0e5, 920.0)):
        v = ds.quasi_static_speed(sigma, rho)
        assert ds.inertial_number(v, sigma, rho) == pytest.approx(ds.QUASI_STATIC, rel=1e-12)
        # the definition: I = gamma_dot d / sqrt(sigma / rho), gamma_dot = v / (10 d), for any d
        for d in (1e-4, 2e-3):
            assert (v / (10.0 * d)) * d / math.sqrt(sigma / rho) == pytest.approx(ds.QUASI_STATIC, rel=1e-12)
        # and the two are inverse at any inertial number
        assert ds.inertial_number(ds.quasi_static_speed(sigma, rho, 4e-3), sigma, rho) == pytest.approx(4e-3)


def test_the_quasi_static_speed_scales_with_the_root_of_stress_over_density():
    v = ds.quasi_static_speed(5000.0, 1610.0)
    assert ds.quasi_static_speed(20000.0, 1610.0) == pytest.approx(2.0 * v)
    assert ds.quasi_static_speed(45000.0, 1610.0) == pytest.approx(3.0 * v)
    assert ds.quasi_static_speed(5000.0, 4 * 1610.0) == pytest.approx(v / 2.0)
    # the inertial number of a given speed falls as the stress rises
    assert ds.inertial_number(v, 20000.0, 1610.0) == pytest.approx(ds.QUASI_STATIC / 2.0)


def test_the_deck_shears_at_the_default_or_the_given_speed_over_the_travel():
    s = settings()
    ctx = TEST.build(s, inputs(TEST, s))[0]
    v = ds.quasi_static_speed(s.normal_stress, SOIL.density)
    assert ctx["shear_speed"] == pytest.approx(v)
    assert ctx["travel"] == pytest.approx(s.shear_travel * s.box_width)
    # the shear's steps cover the travel at that speed, in about n_samples samples
    assert ctx["shear_steps"] * ctx["timestep"] * v == pytest.approx(ctx["travel"], rel=1e-3)
    assert ctx["shear_steps"] // ctx["sample_steps"] == pytest.approx(s.n_samples, abs=1)
    slow = settings(shear_speed=0.005)
    ctx = TEST.build(slow, inputs(TEST, slow))[0]
    assert ctx["shear_speed"] == 0.005
    assert ctx["shear_steps"] * ctx["timestep"] * 0.005 == pytest.approx(ctx["travel"], rel=1e-3)


def test_build_refuses_a_shear_that_is_not_quasi_static():
    v_max = ds.quasi_static_speed(5000.0, SOIL.density, ds.MAX_INERTIAL)       # 0.18 m/s
    fast = settings(shear_speed=1.1 * v_max)
    with pytest.raises(ValueError, match="not quasi-static"):
        TEST.build(fast, inputs(TEST, fast))
    ok = settings(shear_speed=0.9 * v_max)
    assert TEST.build(ok, inputs(TEST, ok))[0]["shear_speed"] == 0.9 * v_max
    # the same speed is quasi-static enough under a stress four times higher
    loaded = settings(shear_speed=1.1 * v_max, normal_stress=20000.0)
    assert TEST.build(loaded, inputs(TEST, loaded))[0]["shear_speed"] == 1.1 * v_max


def test_build_refuses_a_box_under_10_and_a_sample_under_6_grain_diameters():
    for bad, match in ((settings(box_width=0.0199), "10 of the largest grains wide"),
                       (settings(sample_height=0.0119), "6 of the largest grains high")):
        with pytest.raises(ValueError, match=match):
            TEST.build(bad, inputs(TEST, bad))
    for ok in (settings(box_width=0.0201), settings(sample_height=0.0121)):
        TEST.build(ok, inputs(TEST, ok))
    # the largest grain counts: at a spread of 0.2 it is 1.2 mm, and a 23 mm box is too narrow
    TEST.build(settings(box_width=0.023), inputs(TEST, settings(box_width=0.023)))
    spread = settings(box_width=0.023, radius_spread=0.2)
    with pytest.raises(ValueError, match="10 of the largest grains wide"):
        TEST.build(spread, inputs(TEST, spread))
    tall = settings(sample_height=0.0135, radius_spread=0.2)           # under 6 x 2.4 mm
    with pytest.raises(ValueError, match="6 of the largest grains high"):
        TEST.build(tall, inputs(TEST, tall))


# --- the lid -------------------------------------------------------------------------------

LID_CASES = [(0.012, 0.001, 0.0001), (0.010, 0.001, 0.0001), (0.0105, 0.001, 0.0001),
             (0.01099, 0.001, 0.0001), (0.05, 0.0015, 0.00015), (0.0137, 0.0005, 0.0002)]


@pytest.mark.parametrize("half_width, radius, clearance", LID_CASES)
def test_lid_grid_is_a_square_grid_clear_of_the_walls_that_no_grain_passes(half_width, radius, clearance):
    grid = np.array(dead_load.lid_grid(half_width, radius, clearance))
    xs, ys = np.unique(grid[:, 0]), np.unique(grid[:, 1])
    # a square grid: every (x, y) of the same columns and rows, centred on the box's axis
    assert np.allclose(xs, ys) and len(grid) == len(xs) ** 2
    assert {(round(x, 12), round(y, 12)) for x, y in grid} == {(round(x, 12), round(y, 12)) for x in xs for y in xs}
    assert np.allclose(xs, -xs[::-1])
    # every grain at least clearance + radius from the walls, the outermost just that
    limit = half_width - clearance - radius
    assert np.abs(grid).max() <= limit * (1 + 1e-12)
    assert np.abs(grid).max() == pytest.approx(limit)
    # evenly spread, no two overlapping, the holes between four too small for a grain
    spacing = np.diff(xs)
    assert np.allclose(spacing, spacing[0])
    assert spacing.min() >= 2.0 * radius * (1 - 1e-9)
    assert spacing.max() <= 2.0 * math.sqrt(2.0) * radius
    assert spacing.max() / math.sqrt(2.0) - radius <= radius      # the hole's radius, at most a grain's
    # as many as fit: one more column would overlap
    assert 2.0 * limit / len(xs) < 2.0 * radius


def test_lid_grid_is_tight_at_every_width_a_box_may_have():
    """From the narrowest box build accepts (10 diameters) up, in fine steps."""
    worst = 0.0
    for width in np.linspace(0.020, 0.06, 801):
        xs = np.unique(np.array(dead_load.lid_grid(width / 2, R, 0.1 * R))[:, 0])
        spacing = np.diff(xs)
        assert spacing.min() >= 2.0 * R * (1 - 1e-9), width
        worst = max(worst, spacing.max())
    assert worst <= 2.0 * math.sqrt(2.0) * R


@pytest.mark.parametrize("normal_stress, spread", [(5000.0, 0.0), (2500.0, 0.0), (1.0e5, 0.0), (5000.0, 0.15)])
def test_the_lids_load_and_weight_make_the_normal_force(normal_stress, spread):
    s = settings(normal_stress=normal_stress, radius_spread=spread)
    ctx, _ = TEST.build(s, inputs(TEST, s))
    grains = ctx["lid_positions"]
    assert grains == dead_load.lid_grid(s.box_width / 2, R, dead_load.LID_CLEARANCE * R)
    assert np.abs(np.array(grains)).max() <= s.box_width / 2 - dead_load.LID_CLEARANCE * R - R + 1e-15
    # the lid grains are of the material's radius and density, whatever the spread
    weight = len(grains) * SOIL.density * 4.0 / 3.0 * math.pi * R ** 3 * 9.81
    applied = ctx["load_per_grain"] * len(grains)
    assert applied - weight == pytest.approx(-normal_stress * s.box_width ** 2, rel=1e-12)
    assert ctx["load_per_grain"] < 0                                    # pushing down
    text = TEST.files(s, inputs(TEST, s))["in.deck"]
    # the deck creates those grains, at that load, under the same gravity
    assert text.count("create_atoms    1 single") == len(grains)
    assert deck_line(text, "variable load equal")[0].startswith(f"{ctx['load_per_grain']}*")
    assert "fix             gravi all gravity 9.81 vector 0.0 0.0 -1.0" in text
    assert "set             group lid diameter " + str(2.0 * R) + " density " + str(float(SOIL.density)) in text


@pytest.mark.parametrize("spread", [0.0, 0.15])
def test_the_fill_region_lies_inside_the_box_and_the_box_holds_the_travel(spread):
    s = settings(radius_spread=spread)
    files = deck(s)
    text = files["in.deck"]
    a = s.box_width / 2
    lower, upper = vertices(files["lower.stl"]), vertices(files["upper.stl"])
    floor = lower[lower[:, 2] == 0.0]
    assert np.abs(floor[:, :2]).max() == pytest.approx(a)               # the floor is the box's width
    x0, x1, y0, y1, z0, z1 = (float(v) for v in deck_line(text, "region fill block")[:6])
    assert -a <= x0 < x1 <= a and -a <= y0 < y1 <= a
    assert 0.0 <= z0 < z1 <= upper[:, 2].max()                        # above the floor, under the upper walls' top
    assert z1 - z0 > s.sample_height                                  # it holds more than the settled sample
    # the halves split at the sample's half height, a small gap between them
    split = s.sample_height / 2
    assert lower[:, 2].max() == pytest.approx(split) and split < upper[:, 2].min() < split + 0.2 * R
    # the domain holds both meshes, and the lower one after its travel
    bx0, bx1, by0, by1, bz0, bz1 = (float(v) for v in deck_line(text, "region          domain block")[:6])
    travel = s.shear_travel * s.box_width
    assert bx1 >= lower[:, 0].max() + travel and bx0 <= lower[:, 0].min()
    assert by1 >= max(lower[:, 1].max(), upper[:, 1].max()) and bz0 < 0.0 and bz1 >= upper[:, 2].max()
    # the rims close the opening the travel leaves on both sides
    rim = lower[np.isclose(lower[:, 2], split)]
    assert rim[:, 0].min() + travel <= -a and upper[:, 0].max() >= a + travel


# --- the walls -----------------------------------------------------------------------------

def test_frictionless_walls_zero_the_particle_wall_and_wall_wall_entries():
    c = Contact(youngs=(5.0e6, 2.0e11), poisson=(0.36, 0.30), restitution=(0.5, 0.6, 0.7),
                friction=(0.5, 0.4, 0.3), rolling=(0.2, 0.1, 0.05), cohesion_ed=(1000.0, 2000.0, 3000.0))
    f = dead_load.frictionless_walls(c)
    assert (f.friction, f.rolling, f.cohesion_ed) == ((0.5, 0.0, 0.0), (0.2, 0.0, 0.0), (1000.0, 0.0, 0.0))
    assert (f.youngs, f.poisson, f.restitution) == (c.youngs, c.poisson, c.restitution)
    assert c.friction == (0.5, 0.4, 0.3)                                # the original untouched


def test_walls_are_frictionless_by_default_and_carry_the_pair_when_declared():
    none = deck(settings())["in.deck"]
    declared = deck(settings(wall_friction="declared"))["in.deck"]
    friction = "fix m4 all property/global coefficientFriction peratomtypepair 2"
    rolling = "fix m5 all property/global coefficientRollingFriction peratomtypepair 2"
    restitution = "fix m3 all property/global coefficientRestitution peratomtypepair 2"
    # entries 11 12 21 22: particle-particle, particle-wall twice, wall-wall
    assert [float(v) for v in deck_line(none, friction)[:3]] == [0.5, 0.0, 0.0]
    assert [float(v) for v in deck_line(none, rolling)[:3]] == [0.2, 0.0, 0.0]
    assert [float(v) for v in deck_line(declared, friction)[:3]] == [0.5, 0.4, 0.4]
    assert [float(v) for v in deck_line(declared, rolling)[:3]] == [0.2, 0.1, 0.1]
    # the restitution is the pair's either way
    assert [float(v) for v in deck_line(none, restitution)[:3]] == [0.5, 0.6, 0.6]
    assert deck_line(none, restitution) == deck_line(declared, restitution)


def test_frictionless_walls_drop_the_wall_pairs_cohesion_and_keep_the_grains():
    moist_pp, sticky_pw = PP | {"cohesion": 50000.0}, PW | {"cohesion": 20000.0}
    line = "fix m6 all property/global cohesionEnergyDensity peratomtypepair 2"
    none = deck(settings(), pp=moist_pp, pw=sticky_pw)["in.deck"]
    declared = deck(settings(wall_friction="declared"), pp=moist_pp, pw=sticky_pw)["in.deck"]
    assert [float(v) for v in deck_line(none, line)[:3]] == [50000.0, 0.0, 0.0]
    assert [float(v) for v in deck_line(declared, line)[:3]] == [50000.0, 20000.0, 20000.0]
    assert "cohesion sjkr" in " ".join(deck_line(none, "pair_style"))


def test_a_wall_pairs_cohesion_leaves_a_dry_sample_dry():
    """Frictionless walls take no cohesion, nor do the walls among themselves: SJKR stays off."""
    d = deck(settings(), pw=PW | {"cohesion": 5000.0})["in.deck"]
    assert "cohesion sjkr" not in d and "cohesionEnergyDensity" not in d


def test_contact_roles_include_the_wall_only_when_it_has_friction():
    assert TEST.contact_roles(settings()) == [("material", "material")]
    roles = TEST.contact_roles(settings(wall_friction="declared"))
    assert ("material", "material") in roles and ("material", "wall") in roles


# --- parse: synthetic runs -----------------------------------------------------------------

S = settings()
AREA = S.box_width ** 2
SIGMA = S.normal_stress
N = dead_load.grain_count(S, R, S.box_width ** 2 * S.sample_height)
MASS = N * SOIL.density * 4.0 / 3.0 * math.pi * R ** 3
LID = 0.0165                                             # the lid's centre once consolidated, m
TRAVEL = S.shear_travel * S.box_width
U = np.linspace(TRAVEL / 60, TRAVEL, 60)


def write_run(run_dir, tau, lid_force=None, lid_z=None, u=U, done=1, lid=LID, inserted=N, radius=R):
    """A run folder as the template leaves it: the DEMCALIB marks and shear.txt."""
    lid_force = np.full_like(u, SIGMA * AREA) if lid_force is None else lid_force
    lid_z = np.full_like(u, lid) if lid_z is None else lid_z
    n_lid = len(dead_load.lid_grid(S.box_width / 2, radius, dead_load.LID_CLEARANCE * radius))
    (run_dir / "log.liggghts").write_text(
        "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n"
        f"DEMCALIB inserted atoms {inserted}\n"
        f"DEMCALIB settled filled 1 time 0.31 ke 1.2e-09 mass {MASS} atoms {inserted} top 0.0151\n"
        f"DEMCALIB consolidated done {done} time 0.47 force {SIGMA * AREA} lid {lid} speed -0.0003 "
        f"ke 4.1e-08 mass {MASS} radius {radius}\n"
        f"DEMCALIB final time 0.75 lid {lid_z[-1]} atoms {inserted + n_lid}\n"
        "DEMCALIB done\n")
    steps = 200000 + 168 * np.arange(1, len(u) + 1)
    rows = [f"{k} {a:.10g} {-t * AREA:.10g} {0.97 * t * AREA:.10g} {f:.10g} {z:.10g}"
            for k, a, t, f, z in zip(steps, u, tau, lid_force, lid_z)]
    (run_dir / "shear.txt").write_text(
        "# Time-averaged data for fix samples\n"
        "# TimeStep v_u f_lower[1] f_upper[1] v_lidf v_lidz\n" + "\n".join(rows) + "\n")
    return run_dir


def peak_curve(u, peak=4000.0, residual=3000.0, u_peak=0.25 * TRAVEL, decay=0.1 * TRAVEL):
    """A dense sample's shear stress: a parabola up to its peak, softening to a residual."""
    rising = peak * (1.0 - (1.0 - u / u_peak) ** 2)
    return np.where(u < u_peak, rising, residual + (peak - residual) * np.exp(-(u - u_peak) / decay))


def max_running_mean(tau, n=5):
    return max(sum(tau[i:i + n]) / n for i in range(len(tau) - n + 1))


def test_a_peak_then_softening_curve_reads_its_peak_residual_ratio_and_dilation(tmp_path):
    noise = np.random.default_rng(3).normal(0.0, 60.0, U.size)
    tau = peak_curve(U) + noise
    lid_z = LID + 2.0e-4 * U / TRAVEL                      # the dense sample dilates 0.2 mm
    out = TEST.read(write_run(tmp_path, tau, lid_z=lid_z), S)
    strength = max_running_mean(list(tau))
    assert out["shear_strength"] == pytest.approx(strength, rel=1e-6)
    assert out["shear_strength"] < tau.max()               # smoothed: not the noisiest sample
    assert out["shear_strength"] == pytest.approx(4000.0, rel=0.05)
    last = U >= 0.8 * U[-1]
    assert last.sum() == 13
    assert out["residual_shear_stress"] == pytest.approx(tau[last].mean(), rel=1e-6)
    assert out["residual_shear_stress"] == pytest.approx(3000.0, rel=0.03)
    assert out["normal_stress"] == pytest.approx(SIGMA, rel=1e-6)
    assert out["stress_ratio"] == pytest.approx(strength / SIGMA, rel=1e-6)
    assert out["dilation"] == pytest.approx(lid_z[-1] - lid_z[0], rel=1e-6)
    assert out["dilation"] > 0
    assert out["bulk_density"] == pytest.approx(MASS / (AREA * (LID - R)), rel=1e-6)
    assert out["peak_found"] == 1.0
    assert set(out) == set(TEST.responses)


def test_a_contracting_sample_reads_a_negative_dilation(tmp_path):
    lid_z = LID - 1.5e-4 * U / TRAVEL
    out = TEST.read(write_run(tmp_path, peak_curve(U), lid_z=lid_z), S)
    assert out["dilation"] == pytest.approx(-1.5e-4 * (1.0 - U[0] / TRAVEL), rel=1e-6)


def test_a_curve_that_levels_off_has_its_strength_at_the_end_and_no_peak(tmp_path):
    tau = 3500.0 * (1.0 - np.exp(-U / (0.08 * TRAVEL)))     # a loose sample: rises and levels
    out = TEST.read(write_run(tmp_path, tau), S)
    assert out["shear_strength"] == pytest.approx(tau[-5:].mean(), rel=1e-9)
    assert out["shear_strength"] == pytest.approx(3500.0, rel=1e-3)
    assert out["residual_shear_stress"] == pytest.approx(3500.0, rel=1e-3)
    assert out["peak_found"] == 0.0


def test_a_peak_under_5_percent_above_the_residual_is_no_peak(tmp_path):
    out = TEST.read(write_run(tmp_path, peak_curve(U, peak=3090.0, residual=3000.0)), S)
    assert out["shear_strength"] > out["residual_shear_stress"]
    assert out["shear_strength"] < 1.05 * out["residual_shear_stress"]
    assert out["peak_found"] == 0.0
    out = TEST.read(write_run(tmp_path, peak_curve(U, peak=3300.0, residual=3000.0)), S)
    assert out["peak_found"] == 1.0


def test_a_curve_still_rising_at_the_end_reads_its_stress_at_the_travel_not_levelled(tmp_path):
    tau = 1000.0 + 3000.0 * U / TRAVEL                      # a loose sample hardening to the last sample
    out = TEST.read(write_run(tmp_path, tau), S)
    assert out["levelled"] == 0.0 and out["peak_found"] == 0.0
    assert out["shear_strength"] == pytest.approx(tau[-5:].mean(), rel=1e-9)   # the stress at the travel
    # a gentle creep in the last fifths (under 10 % of the strength) is levelled
    creep = 3000.0 + 100.0 * U / TRAVEL
    out = TEST.read(write_run(tmp_path, creep), S)
    assert out["levelled"] == 1.0 and out["peak_found"] == 0.0


@pytest.mark.parametrize("factor, sign", [(1.2, "+20%"), (0.8, "-20%")])
def test_a_lid_off_its_stress_is_an_invalid_reading(tmp_path, factor, sign):
    force = np.full_like(U, factor * SIGMA * AREA)
    assert_invalid_reading(TEST, write_run(tmp_path, peak_curve(U), lid_force=force), S,
                           "normal_stress_held", sign)


def test_a_lid_within_the_band_gives_the_stress_the_sample_felt(tmp_path):
    force = SIGMA * AREA * (0.95 + 0.02 * np.sin(np.linspace(0, 6, U.size)))
    out = TEST.read(write_run(tmp_path, peak_curve(U), lid_force=force), S)
    assert out["normal_stress"] == pytest.approx(force.mean() / AREA, rel=1e-6)
    assert out["stress_ratio"] == pytest.approx(out["shear_strength"] / out["normal_stress"], rel=1e-9)


def test_a_lid_under_four_radii_above_the_shear_plane_is_an_invalid_reading(tmp_path):
    low = S.sample_height / 2 + 3.9 * R
    assert_invalid_reading(TEST, write_run(tmp_path, peak_curve(U), lid=low), S, "sample_height", "3.9 mm")
    high = S.sample_height / 2 + 4.1 * R
    assert TEST.read(write_run(tmp_path, peak_curve(U), lid=high), S)["bulk_density"] == pytest.approx(
        MASS / (AREA * (high - R)), rel=1e-6)


def test_a_lid_still_moving_at_max_time_is_not_consolidated(tmp_path):
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, peak_curve(U), done=0), S)
    assert err.value.kind == "not_consolidated"
    assert "0.3 mm/s" in err.value.reason


def test_a_short_insertion_fails(tmp_path):
    assert N == 1276
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, peak_curve(U), inserted=int(0.94 * N)), S)
    assert err.value.kind == "short_insertion"
    assert f"of {N} grains" in err.value.reason
    out = TEST.read(write_run(tmp_path, peak_curve(U), inserted=math.ceil(0.95 * N)), S)
    assert out["peak_found"] == 1.0


def test_the_grain_count_fills_the_sample_at_a_poured_beds_packing():
    for s in (S, settings(radius_spread=0.15), settings(box_width=0.03, sample_height=0.02)):
        n = dead_load.grain_count(s, R, s.box_width ** 2 * s.sample_height)
        grain = 4.0 / 3.0 * math.pi * R ** 3 * (1.0 + 2.0 * s.radius_spread ** 2)
        assert n * grain / (s.box_width ** 2 * s.sample_height) == pytest.approx(dead_load.PACKING_SETTLED, rel=1e-3)
        assert TEST.build(s, inputs(TEST, s))[0]["n_particles"] == n


def test_a_log_without_the_consolidated_mark_is_missing_output(tmp_path):
    write_run(tmp_path, peak_curve(U))
    log = tmp_path / "log.liggghts"
    log.write_text(re.sub(r"DEMCALIB consolidated.*\n", "", log.read_text()))
    with pytest.raises(RunFailed) as err:
        TEST.read(tmp_path, S)
    assert err.value.kind == "missing_output"
