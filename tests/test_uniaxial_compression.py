"""Unconfined compression without LIGGGHTS: Mohr-Coulomb's unconfined strength, the
column's geometry, the round lid (its grid, its load), the platen's travel, the walls, and
the compression-curve reductions and failure classes on synthetic run folders."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from dem_calib.benchtests import bench_test, lid as dead_load, uniaxial_compression as uc
from dem_calib.benchtests.common import RunFailed
from dem_calib.materials import rayleigh_time
from lid_decks import PP, PW, R, SOIL, deck_line, inputs, vertices
from synthetic import assert_invalid_reading

TEST = bench_test("uniaxial_compression")


def settings(**kw) -> uc.Settings:
    return uc.Settings(template="uniaxial_compression", material="soil", **kw)


def build(s: uc.Settings, **kw) -> tuple[dict, dict[str, str]]:
    return TEST.build(s, inputs(TEST, s, **kw))


def deck(s: uc.Settings, **kw) -> dict[str, str]:
    return TEST.files(s, inputs(TEST, s, **kw))


# --- Mohr-Coulomb ----------------------------------------------------------------------------

@pytest.mark.parametrize("c, phi", [(1000.0, 0.0), (1000.0, 30.0), (2500.0, 35.0), (12.5, 10.0), (5.0e4, 45.0),
                                    (300.0, 60.0)])
def test_mohr_coulomb_strength_is_twice_the_cohesion_times_the_passive_tangent(c, phi):
    # the Mohr circle through the origin that touches tau = c + sigma tan(phi):
    # q_u = 2 c tan(45 deg + phi / 2)
    expected = 2.0 * c * math.tan(math.radians(45.0 + phi / 2.0))
    assert uc.mohr_coulomb_strength(c, phi) == pytest.approx(expected, rel=1e-12)


def test_mohr_coulomb_strength_is_twice_the_cohesion_without_friction_and_grows_with_it():
    for c in (0.0, 1.0, 730.0, 2.0e5):
        assert uc.mohr_coulomb_strength(c, 0.0) == pytest.approx(2.0 * c, rel=1e-15, abs=0.0)
    # 30 degrees: tan(60) = sqrt(3)
    assert uc.mohr_coulomb_strength(1000.0, 30.0) == pytest.approx(2000.0 * math.sqrt(3.0), rel=1e-12)
    # linear in the cohesion, rising with the friction angle
    assert uc.mohr_coulomb_strength(3000.0, 25.0) == pytest.approx(3.0 * uc.mohr_coulomb_strength(1000.0, 25.0))
    qs = [uc.mohr_coulomb_strength(1000.0, phi) for phi in range(0, 80, 5)]
    assert all(b > a for a, b in zip(qs, qs[1:]))


# --- the column ------------------------------------------------------------------------------

def test_build_refuses_a_column_under_6_grain_diameters_across():
    bad = settings(column_diameter=0.0119)
    with pytest.raises(ValueError, match="under 6 of the largest grains across"):
        build(bad)
    assert build(settings(column_diameter=0.0121))[0]["n_particles"] > 0
    # the largest grain counts: at a spread of 0.2 it is 1.2 mm, and a 14 mm column is too narrow
    build(settings(column_diameter=0.014))
    spread = settings(column_diameter=0.014, radius_spread=0.2)
    with pytest.raises(ValueError, match="under 6 of the largest grains across"):
        build(spread)
    build(settings(column_diameter=0.0145, radius_spread=0.2))


def test_build_refuses_a_column_lower_than_its_diameter():
    low = settings(column_diameter=0.02, column_height=0.0199)
    with pytest.raises(ValueError, match="lower than its 0.02 m diameter"):
        build(low)
    square = settings(column_diameter=0.02, column_height=0.02)
    assert build(square)[0]["n_particles"] == dead_load.grain_count(square, R, math.pi * 0.01 ** 2 * 0.02)


def test_the_grain_count_fills_the_moulded_column_at_a_poured_beds_packing():
    for s in (settings(), settings(radius_spread=0.15), settings(column_diameter=0.024, column_height=0.05)):
        volume = math.pi * (s.column_diameter / 2) ** 2 * s.column_height
        n = build(s)[0]["n_particles"]
        grain = 4.0 / 3.0 * math.pi * R ** 3 * (1.0 + 2.0 * s.radius_spread ** 2)
        assert n * grain / volume == pytest.approx(dead_load.PACKING_SETTLED, rel=1e-3)


@pytest.mark.parametrize("spread", [0.0, 0.15])
def test_the_fill_lies_inside_the_mould_and_the_box_holds_mould_and_platen(spread):
    s = settings(radius_spread=spread)
    ctx, files = build(s)
    text = TEST.files(s, inputs(TEST, s))["in.deck"]
    a, r_max = s.column_diameter / 2, R * (1 + spread)
    mould, platen = vertices(files["mould.stl"]), vertices(files["platen.stl"])
    # the mould: a cylinder of the column's diameter from the base plate up
    assert np.hypot(mould[:, 0], mould[:, 1]) == pytest.approx(np.full(len(mould), a))
    assert mould[:, 2].min() == 0.0
    # the fill region, a cylinder whose grains (all_in: wholly inside it) clear the mould by r_max
    words = deck_line(text, "region fill cylinder z")
    x, y, radius, bottom, top = (float(v) for v in words[:5])
    assert (x, y) == (0.0, 0.0)
    assert radius == pytest.approx(a - r_max, rel=1e-12)
    assert bottom == pytest.approx(r_max, rel=1e-12)                     # above the base plate
    assert top + 2.0 * r_max <= mould[:, 2].max()                        # well under the mould's rim
    assert top - bottom > s.column_height                                # it holds the loose grains
    # the platen covers the column; the domain holds the mould and the platen above it
    assert np.hypot(platen[:, 0], platen[:, 1]).max() == pytest.approx(2 * a)
    bx0, bx1, by0, by1, bz0, bz1 = (float(v) for v in deck_line(text, "region          domain block")[:6])
    assert bx0 <= -2 * a and bx1 >= 2 * a and by0 <= -2 * a and by1 >= 2 * a
    assert bz0 < 0.0 and bz1 > mould[:, 2].max() + r_max


# --- the lid ---------------------------------------------------------------------------------

@pytest.mark.parametrize("diameter, spread", [(0.016, 0.0), (0.012, 0.0), (0.0125, 0.0), (0.02, 0.0), (0.03, 0.0),
                                              (0.0171, 0.15), (0.05, 0.1)])
def test_the_round_lid_keeps_every_grain_inside_the_mould_with_clearance(diameter, spread):
    s = settings(column_diameter=diameter, column_height=2 * diameter, radius_spread=spread)
    ctx, _ = build(s)
    a = diameter / 2
    grains = ctx["lid_positions"]
    assert grains == dead_load.lid_grid(a, R, dead_load.LID_CLEARANCE * R, round=True)
    g = np.array(grains)
    # the lid's grains are of the material's radius whatever the spread, and clear the mould
    reach = np.hypot(g[:, 0], g[:, 1]) + R
    assert reach.max() <= a - dead_load.LID_CLEARANCE * R + 1e-15
    # rings from the rim inwards: symmetric about the axis (each ring's grains evenly round it)
    rings = sorted({round(float(np.hypot(x, y)), 12) for x, y in grains})
    assert rings[-1] == pytest.approx(a - dead_load.LID_CLEARANCE * R - R)
    assert all(b - a_ == pytest.approx(2 * R) for a_, b in zip(rings, rings[1:]))
    # no two overlap
    d = np.hypot(g[:, None, 0] - g[None, :, 0], g[:, None, 1] - g[None, :, 1])
    assert d[~np.eye(len(g), dtype=bool)].min() >= 2.0 * R * (1 - 1e-9)


@pytest.mark.parametrize("stress, spread", [(10_000.0, 0.0), (2_500.0, 0.0), (1.0e6, 0.0), (10_000.0, 0.15)])
def test_the_lids_load_and_weight_make_the_compaction_force(stress, spread):
    s = settings(compaction_stress=stress, radius_spread=spread)
    ctx, _ = build(s)
    grains = ctx["lid_positions"]
    area = math.pi * (s.column_diameter / 2) ** 2
    weight = len(grains) * SOIL.density * 4.0 / 3.0 * math.pi * R ** 3 * 9.81
    applied = ctx["load_per_grain"] * len(grains)                       # negative: down
    assert applied - weight == pytest.approx(-stress * area, rel=1e-12)
    assert ctx["load_per_grain"] < 0
    text = deck(s)["in.deck"]
    assert text.count("create_atoms    1 single") == len(grains)
    # the deck ramps that load up on the lid, then back down to none before the lid goes
    loads = [line.split()[3] for line in text.splitlines() if line.startswith("variable load equal")]
    assert loads == [f"{ctx['load_per_grain']}*(v_ramp*(v_ramp<1.0)+(v_ramp>=1.0))",
                     f"{ctx['load_per_grain']}*(1.0-v_down)*(v_down<1.0)"]
    assert "fix             gravi all gravity 9.81 vector 0.0 0.0 -1.0" in text
    assert "set             group lid diameter " + str(2.0 * R) + " density " + str(float(SOIL.density)) in text


# --- the unloading and the platen ------------------------------------------------------------

@pytest.mark.parametrize("kw", [{}, {"radius_spread": 0.15}, {"strain_rate": 1.0, "max_strain": 0.1},
                                {"column_height": 0.05, "strain_rate": 0.05, "max_strain": 0.5},
                                {"timestep_fraction": 0.1, "n_samples": 200}])
def test_the_platen_travels_the_gap_and_max_strain_of_the_column_at_the_strain_rate(kw):
    s = settings(**kw)
    ctx, _ = build(s)
    r_max = R * (1 + s.radius_spread)
    r_min = R * (1 - s.radius_spread)
    dt = s.timestep_fraction * rayleigh_time(r_min, SOIL.density, SOIL.shear_modulus, SOIL.poisson)
    assert ctx["timestep"] == pytest.approx(dt, rel=1e-12)
    speed = s.strain_rate * s.column_height
    assert ctx["platen_speed"] == pytest.approx(speed, rel=1e-12)
    travel = ctx["press_steps"] * ctx["timestep"] * ctx["platen_speed"]
    assert travel == pytest.approx(2.0 * r_max + s.max_strain * s.column_height, abs=speed * dt)
    assert ctx["press_steps"] // ctx["sample_steps"] == pytest.approx(s.n_samples, abs=1)
    text = deck(s)["in.deck"]
    assert deck_line(text, "fix press all move/mesh mesh platen linear") == ["0.0", "0.0", str(-speed)]
    assert f"run             {ctx['press_steps']}" in text.splitlines()
    assert deck_line(text, "fix samples all ave/time")[:3] == ["1", str(ctx["sample_steps"]), str(ctx["sample_steps"])]
    # the platen starts two largest diameters above the standing column's top centre
    assert deck_line(text, "variable platen_z equal") == [f"${{h_stood}}+{2.0 * r_max}"]


@pytest.mark.parametrize("kw", [{}, {"radius_spread": 0.2}, {"timestep_fraction": 0.05}])
def test_the_lid_is_unloaded_over_the_lids_ramp_time(kw):
    ctx, _ = build(settings(**kw))
    assert ctx["ramp_time"] == dead_load.RAMP_TIME
    assert ctx["unload_steps"] * ctx["timestep"] == pytest.approx(dead_load.RAMP_TIME, abs=ctx["timestep"] / 2)
    text = deck(settings(**kw))["in.deck"]
    assert f"run             {ctx['unload_steps']}" in text.splitlines()
    assert deck_line(text, "variable down equal") == [f"(time-${{t_unload}})/{dead_load.RAMP_TIME}"]


def test_the_deck_skips_the_compression_of_a_column_that_fell_by_collapsed():
    text = deck(settings())["in.deck"]
    assert deck_line(text, "variable h_fallen equal") == [f"{1.0 - uc.COLLAPSED}*${{h_mould}}"]
    assert 'if "${h_stood} < ${h_fallen}" then "jump SELF fallen"' in text
    lines = text.splitlines()
    assert lines.index("label fallen") > lines.index(f"run             {build(settings())[0]['press_steps']}")


# --- the walls -------------------------------------------------------------------------------

FRICTION = "fix m4 all property/global coefficientFriction peratomtypepair 2"
ROLLING = "fix m5 all property/global coefficientRollingFriction peratomtypepair 2"
RESTITUTION = "fix m3 all property/global coefficientRestitution peratomtypepair 2"
COHESION = "fix m6 all property/global cohesionEnergyDensity peratomtypepair 2"


def test_the_walls_carry_the_declared_pair_by_default_and_none_when_frictionless():
    assert settings().wall_friction == "declared"
    declared = deck(settings())["in.deck"]
    none = deck(settings(wall_friction="none"))["in.deck"]
    # entries 11 12 21 22: particle-particle, particle-wall twice, wall-wall
    assert [float(v) for v in deck_line(declared, FRICTION)[:3]] == [0.5, 0.4, 0.4]
    assert [float(v) for v in deck_line(declared, ROLLING)[:3]] == [0.2, 0.1, 0.1]
    assert [float(v) for v in deck_line(none, FRICTION)[:3]] == [0.5, 0.0, 0.0]
    assert [float(v) for v in deck_line(none, ROLLING)[:3]] == [0.2, 0.0, 0.0]
    assert build(settings())[0]["friction"][1] == 0.4
    assert build(settings(wall_friction="none"))[0]["friction"][1] == 0.0
    # the restitution is the pair's either way
    assert [float(v) for v in deck_line(none, RESTITUTION)[:3]] == [0.5, 0.6, 0.6]
    assert deck_line(none, RESTITUTION) == deck_line(declared, RESTITUTION)


def test_frictionless_walls_drop_the_wall_pairs_cohesion_and_keep_the_grains():
    moist, sticky = PP | {"cohesion": 50000.0}, PW | {"cohesion": 20000.0}
    declared = deck(settings(), pp=moist, pw=sticky)["in.deck"]
    none = deck(settings(wall_friction="none"), pp=moist, pw=sticky)["in.deck"]
    assert [float(v) for v in deck_line(declared, COHESION)[:3]] == [50000.0, 20000.0, 20000.0]
    assert [float(v) for v in deck_line(none, COHESION)[:3]] == [50000.0, 0.0, 0.0]
    for text in (declared, none):
        assert "cohesion sjkr" in " ".join(deck_line(text, "pair_style"))
    # dry grains against a frictionless sticky wall: SJKR stays off
    dry = deck(settings(wall_friction="none"), pw=sticky)["in.deck"]
    assert "cohesion sjkr" not in dry and "cohesionEnergyDensity" not in dry


def test_contact_roles_include_the_wall_only_when_it_has_friction():
    roles = TEST.contact_roles(settings())
    assert ("material", "material") in roles and ("material", "wall") in roles
    assert TEST.contact_roles(settings(wall_friction="declared")) == roles
    assert TEST.contact_roles(settings(wall_friction="none")) == [("material", "material")]


# --- parse: synthetic runs -------------------------------------------------------------------

S = settings()
A0 = math.pi * (S.column_diameter / 2) ** 2
N = dead_load.grain_count(S, R, A0 * S.column_height)
MASS = N * SOIL.density * 4.0 / 3.0 * math.pi * R ** 3
MOULDED = 0.0305                    # the top grain's centre in the mould, m
STANDING = 0.0298                   # and once the mould is gone, m
PRESS = 2.0 * R + S.max_strain * S.column_height
TRAVEL = PRESS * (np.arange(60) + 0.5) / 60          # each sample's mean travel


def write_run(run_dir, force, travel=TRAVEL, moulded=MOULDED, standing=STANDING, stood=1, done=1, inserted=N,
              radius=R, compression=True):
    """A run folder as the template leaves it: the DEMCALIB marks and compression.txt."""
    platen = standing + 2.0 * radius
    (run_dir / "log.liggghts").write_text(
        "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n"
        f"DEMCALIB inserted atoms {inserted}\n"
        f"DEMCALIB settled filled 1 time 0.31 ke 1.2e-09 mass {MASS} atoms {inserted} top 0.0312\n"
        f"DEMCALIB consolidated done {done} time 0.47 force {S.compaction_stress * A0} lid 0.0326 "
        f"speed -0.0003 ke 4.1e-08 mass {MASS} radius {radius}\n"
        f"DEMCALIB stood done {stood} time 0.62 moulded {moulded} standing {standing} platen {platen} "
        "ke 3.0e-09\n"
        f"DEMCALIB final time 2.2 atoms {inserted}\n"
        "DEMCALIB done\n")
    if compression:
        steps = 400000 + 966 * np.arange(1, len(travel) + 1)
        rows = [f"{k} {u:.10g} {f:.10g}" for k, u, f in zip(steps, travel, force)]
        (run_dir / "compression.txt").write_text(
            "# Time-averaged data for fix samples\n"
            "# TimeStep v_travel f_platen[3]\n" + "\n".join(rows) + "\n")
    return run_dir


def strain_of(travel, standing=STANDING, radius=R):
    """The column's axial strain: the platen's travel past its gap to the top grain's top."""
    height = standing + radius
    gap = (standing + 2.0 * radius) - height
    return np.array([max(u - gap, 0.0) / height for u in travel])


def peak_force(travel, q_peak=40_000.0, eps_peak=0.08):
    """A cohesive column's platen force: the axial stress rising to its peak at eps_peak and
    softening after, the area growing as A0 / (1 - strain)."""
    eps = strain_of(travel)
    q = q_peak * (eps / eps_peak) * np.exp(1.0 - eps / eps_peak)
    return q * A0 / (1.0 - eps)


def peak_of(force, travel=TRAVEL, n=5):
    """(the highest n-sample mean of the corrected stress, the strain at its window's centre)."""
    eps = strain_of(travel)
    stress = [f * (1.0 - e) / A0 for f, e in zip(force, eps)]
    means = [sum(stress[i:i + n]) / n for i in range(len(stress) - n + 1)]
    i = max(range(len(means)), key=means.__getitem__)
    return means[i], eps[i + n // 2]


def test_a_peak_then_softening_curve_reads_its_strength_strain_height_slump_and_density(tmp_path):
    noise = np.random.default_rng(7).normal(0.0, 0.04, TRAVEL.size) * A0 * 40_000.0
    force = peak_force(TRAVEL) + noise
    out = TEST.read(write_run(tmp_path, force), S)
    strength, at_peak = peak_of(force)
    assert out["unconfined_strength"] == pytest.approx(strength, rel=1e-9)
    assert out["strain_at_peak"] == pytest.approx(at_peak, rel=1e-9)
    assert out["unconfined_strength"] == pytest.approx(40_000.0, rel=0.03)
    assert out["strain_at_peak"] == pytest.approx(0.08, abs=0.02)
    # smoothed: under the noisiest sample; corrected: under the uncorrected force over A0
    eps = strain_of(TRAVEL)
    assert out["unconfined_strength"] < (force * (1 - eps) / A0).max()
    assert out["unconfined_strength"] < np.convolve(force / A0, np.ones(5) / 5, mode="valid").max()
    height = STANDING + R
    assert out["column_height"] == pytest.approx(height, rel=1e-12)
    assert out["slump"] == pytest.approx((MOULDED - STANDING) / MOULDED, rel=1e-9)
    assert out["bulk_density"] == pytest.approx(MASS / (A0 * (MOULDED + R)), rel=1e-9)
    assert set(out) == set(TEST.responses)


def test_the_strain_counts_from_the_platens_touch_of_the_column(tmp_path):
    """Samples before the platen reaches the column's top are at no strain and no area
    correction; a column that stands lower has a strain of the same travel higher."""
    assert strain_of(TRAVEL)[:2].max() == 0.0 and strain_of(TRAVEL)[10] > 0.0
    force = peak_force(TRAVEL)
    force[:3] = [5.0, 0.0, 3.0]                                          # touching air
    out = TEST.read(write_run(tmp_path, force), S)
    assert (out["unconfined_strength"], out["strain_at_peak"]) == pytest.approx(peak_of(force), rel=1e-9)
    low = 0.028
    out = TEST.read(write_run(tmp_path, force, standing=low), S)
    eps = strain_of(TRAVEL, standing=low)
    stress = force * (1 - eps) / A0
    i = int(np.argmax(np.convolve(stress, np.ones(5) / 5, mode="valid")))
    assert out["strain_at_peak"] == pytest.approx(eps[i + 2], rel=1e-9)
    assert out["column_height"] == pytest.approx(low + R)
    assert out["slump"] == pytest.approx(1.0 - low / MOULDED)


def test_a_column_that_slumps_over_a_fifth_collapsed(tmp_path):
    # the template skips the compression of a fallen column: no compression.txt
    fallen = write_run(tmp_path, [], moulded=0.0305, standing=0.020, compression=False)
    with pytest.raises(RunFailed) as err:
        bench_test("uniaxial_compression").read(fallen, S)
    assert err.value.kind == "column_collapsed"
    assert "31.5 to 21.0 mm" in err.value.reason and "34%" in err.value.reason
    # collapsed whether or not it came to rest
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, [], standing=0.020, stood=0, compression=False), S)
    assert err.value.kind == "column_collapsed"
    # just under a fifth of its height (highest centres, as the deck judges) lost: it stands, and is read
    standing = 0.81 * MOULDED
    out = TEST.read(write_run(tmp_path, peak_force(TRAVEL), standing=standing), S)
    assert out["slump"] == pytest.approx(0.19, rel=1e-9)


def test_a_column_still_moving_at_max_time_is_not_standing(tmp_path):
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, peak_force(TRAVEL), stood=0), S)
    assert err.value.kind == "not_standing"
    assert "0.62 s" in err.value.reason


def test_a_curve_still_rising_at_the_end_is_not_compressed_to_failure(tmp_path):
    eps = strain_of(TRAVEL)
    force = 2.0e5 * eps * A0 / (1.0 - eps)                             # the stress rises to the last sample
    e = assert_invalid_reading(TEST, write_run(tmp_path, force), S, "compressed_to_failure")
    assert isinstance(e, RunFailed) and e.kind == "invalid_reading"
    assert f"of {eps[-1]:.3f}" in e.reason
    # a peak in the last fifth of the strain is no peak either
    late = peak_force(TRAVEL, eps_peak=0.9 * eps[-1])
    assert_invalid_reading(TEST, write_run(tmp_path, late), S, "compressed_to_failure")
    # one well before it is
    assert TEST.read(write_run(tmp_path, peak_force(TRAVEL, eps_peak=0.5 * eps[-1])), S)["strain_at_peak"] < \
        0.8 * eps[-1]


def test_a_short_insertion_fails(tmp_path):
    assert N == 890
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, peak_force(TRAVEL), inserted=int(0.94 * N)), S)
    assert err.value.kind == "short_insertion"
    assert f"of {N} grains" in err.value.reason
    out = TEST.read(write_run(tmp_path, peak_force(TRAVEL), inserted=math.ceil(0.95 * N)), S)
    assert out["unconfined_strength"] > 0


def test_a_lid_still_moving_at_max_time_is_not_consolidated(tmp_path):
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, peak_force(TRAVEL), done=0), S)
    assert err.value.kind == "not_consolidated"
    assert "0.3 mm/s" in err.value.reason


@pytest.mark.parametrize("mark", ["consolidated", "stood", "final"])
def test_a_log_without_a_mark_is_missing_output(tmp_path, mark):
    write_run(tmp_path, peak_force(TRAVEL))
    log = tmp_path / "log.liggghts"
    log.write_text(re.sub(rf"DEMCALIB {mark}.*\n", "", log.read_text()))
    with pytest.raises(RunFailed) as err:
        TEST.read(tmp_path, S)
    assert err.value.kind == "missing_output"


def test_a_standing_column_without_its_curve_is_missing_output(tmp_path):
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, [], compression=False), S)
    assert err.value.kind == "missing_output"
    with pytest.raises(RunFailed) as err:                              # under 2 x 5 samples
        TEST.read(write_run(tmp_path, peak_force(TRAVEL[:9]), travel=TRAVEL[:9]), S)
    assert err.value.kind == "missing_output" and "9 samples" in err.value.reason


# --- found while writing these tests (product behaviour, not fixed here) ---------------------

def test_a_column_the_deck_judges_fallen_is_read_as_collapsed(tmp_path):
    standing = 0.0239                              # under 0.8 x 30.0 mm: the deck jumps to `fallen`
    assert standing < (1.0 - uc.COLLAPSED) * 0.0300
    with pytest.raises(RunFailed) as err:
        TEST.read(write_run(tmp_path, [], moulded=0.0300, standing=standing, compression=False), S)
    assert err.value.kind == "column_collapsed"


def largest_hole(grains: np.ndarray, wall: float, n: int = 321) -> float:
    """The radius of the largest disk inside a circular wall that no lid grain (radius R)
    overlaps, searched on an n x n grid (a lower bound of the true one)."""
    xs = np.linspace(-wall, wall, n)
    p = np.stack(np.meshgrid(xs, xs), axis=-1).reshape(-1, 2)
    to_wall = wall - np.hypot(p[:, 0], p[:, 1])
    to_grains = np.hypot(p[:, None, 0] - grains[None, :, 0], p[:, None, 1] - grains[None, :, 1]).min(axis=1) - R
    return float(np.minimum(to_wall, to_grains).max())


@pytest.mark.parametrize("diameter", [0.012, 0.016, 0.03])
def test_no_grain_of_the_material_passes_the_round_lid(diameter):
    grains = np.array(build(settings(column_diameter=diameter, column_height=2 * diameter))[0]["lid_positions"])
    assert largest_hole(grains, diameter / 2) <= R
