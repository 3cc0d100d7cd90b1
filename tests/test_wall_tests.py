"""The single-particle wall tests without LIGGGHTS: decks render clean with the campaign's
values, and the parsers read synthetic trajectories of known physics."""

import math

import numpy as np
import pytest

from campaign_text import write_campaign
from dem_calib.benchtests import bench_test, collision
from dem_calib.benchtests.common import RunFailed
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run, deck_inputs
from dem_calib.decks.render import DeckError, lint, render
from dem_calib.responses import lab
from synthetic import assert_invalid_reading
from wall_campaign import WALL_CAMPAIGN

G = 9.81
R = 0.001


@pytest.fixture
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, WALL_CAMPAIGN))


@pytest.mark.parametrize("test,key,line", [
    ("collision", "soil-steel.restitution", "coefficientRestitution peratomtypepair 2 0.5 0.61 0.61 0.61"),
    ("roll", "soil-steel.rolling_friction", "coefficientRollingFriction peratomtypepair 2 0.5 0.61 0.61 0.61"),
    ("slip", "soil-steel.static_friction", "coefficientFriction peratomtypepair 2 0.75 0.61 0.61 0.61"),
])
def test_decks_carry_the_wall_values_and_are_lint_clean(campaign, test, key, line):
    spec = build_run(campaign, test, {key: 0.61}, 0, "test")
    deck = spec.files["in.deck"]
    lint(deck)
    assert line in deck
    assert "soft_particles  yes" in deck and "hard_particles  yes" in deck


def test_collision_timestep_resolves_the_contact(campaign):
    s = campaign.tests["collision"]
    inputs = deck_inputs(campaign, s, {}, 0)
    table = inputs.contact()
    ctx, files = bench_test("collision").build(s, inputs)
    t_c = collision.hertz_contact_time(R, 1610, table.youngs, table.poisson, math.sqrt(2 * G * 0.2) * math.cos(math.pi / 4))
    assert 1e-4 < t_c < 5e-4                      # soft soil on steel: a fraction of a millisecond
    assert ctx["timestep"] <= t_c / 60 * 1.0001
    assert "plate.stl" in files and "facet normal 7.07" in files["plate.stl"]   # outward (sin 45, 0, cos 45)


@pytest.mark.parametrize("key,bad", [("rolling_model", "epsd2\nshell touch PWNED"), ("timestep", "1e-5\nshell x"),
                                     ("radius", float("nan"))])
def test_wall_decks_take_only_numbers_and_words(campaign, key, bad):
    for name in ("collision", "roll", "slip"):
        s = campaign.tests[name]
        ctx = bench_test(s.template).build(s, deck_inputs(campaign, s, {}, 0))[0]
        with pytest.raises(DeckError):
            render(campaign.tests[name].template, ctx | {key: bad})


def _write(run_dir, rows, title, marks):
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "trajectory.txt").write_text(title + "\n" + "\n".join(" ".join(f"{v:.12g}" for v in r) for r in rows) + "\n")
    (run_dir / "log.liggghts").write_text("\n".join(f"DEMCALIB {m}" for m in marks) + "\n")


def _rebound(run_dir, e=0.55, kt=0.6, dt=2e-6, contact=2e-4, speed=math.sqrt(2 * G * 0.2)):
    """A sphere falls (from `speed` m/s) onto the 45-degree plane through the origin, is in
    contact for `contact` s (normal velocity turning linearly from -vn to e vn, tangential
    from vt to kt vt), then flies off ballistically; printed every `dt` s."""
    a = math.radians(45.0)
    n, tng, g = np.array([math.sin(a), math.cos(a)]), np.array([math.cos(a), -math.sin(a)]), np.array([0.0, -G])
    c, v = np.array([0.0, R / math.cos(a) + 2e-3]), np.array([0.0, -speed])
    rows, t, t_touch = [], 0.0, None
    while t < 4e-3:
        rows.append([t, c[0], c[1], v[0], 0.0, v[1], 0.0])
        if t_touch is None and c @ n < R:
            t_touch, vn, vt = t, -(v @ n), v @ tng
        if t_touch is not None and t - t_touch < contact:
            f = min(1.0, (t - t_touch + dt) / contact)
            v = ((1 - f) + f * kt) * vt * tng + ((1 - f) * -vn + f * e * vn) * n
        else:
            v = v + g * dt
        c = c + v * dt
        t += dt
    _write(run_dir, rows, "t x z vx vy vz omegay", [f"particle radius {R}", "final time 0.004 atoms 1"])
    return run_dir


def test_collision_parser_reads_a_synthetic_rebound(tmp_path, campaign):
    e, kt = 0.55, 0.6
    r = bench_test("collision").read(_rebound(tmp_path, e, kt), campaign.tests["collision"])
    assert r["restitution"] == pytest.approx(e, rel=0.02)
    assert r["tangential_ratio"] == pytest.approx(kt, rel=0.02)
    s1, t2, clears = lab.collision_landing(e, kt, 0.2, 0.17)
    assert r["landing_distance"] == pytest.approx(s1, abs=0.003)
    assert r["flight_time"] == pytest.approx(t2, rel=0.02)
    assert r["clears_plate"] == float(clears)


def test_collision_parser_refuses_a_particle_that_never_arrives(tmp_path, campaign):
    rows = [[i * 1e-5, 0.0, 0.01 - i * 1e-6, 0.0, 0.0, -0.1, 0.0] for i in range(50)]
    _write(tmp_path, rows, "t x z vx vy vz omegay", [f"particle radius {R}", "final time 0.0005 atoms 1"])
    with pytest.raises(RunFailed, match="never touched"):
        bench_test("collision").parse(tmp_path, campaign.tests["collision"])


def test_roll_parser_reads_a_synthetic_roll(tmp_path, campaign):
    """Down a 45-degree slope rolling, then on the flat decelerating at 5/7 g mu_r."""
    mu_r, dt = 0.2, 1e-3
    th = math.radians(45.0)
    a_slope = 5 / 7 * G * (math.sin(th) - mu_r * math.cos(th))
    t_slope = math.sqrt(2 * 0.1 / a_slope)
    v_foot = 0.8 * a_slope * t_slope                     # the foot takes 20 % of the speed
    a_flat = 5 / 7 * G * mu_r
    rows, t = [], 0.0
    while True:
        if t < t_slope:
            s = 0.1 - 0.5 * a_slope * t * t            # contact point's distance up the slope
            v = a_slope * t
            x, z = -s * math.cos(th) + R * math.sin(th), s * math.sin(th) + R * math.cos(th)
            rows.append([t, x, z, v * math.cos(th), -v * math.sin(th), v / R])
        else:
            tf = t - t_slope
            v = v_foot - a_flat * tf
            if v <= 0:
                break
            x = 3 * R + v_foot * tf - 0.5 * a_flat * tf * tf
            rows.append([t, x, R - 1e-7, v, 0.0, v / R])
        t += dt
    stop_x = rows[-1][1]
    _write(tmp_path, rows, "t x z vx vz omegay",
           [f"ball radius {R}", f"final state 1 time {t} x {stop_x} z {R} speed 0.0 atoms 1"])
    r = bench_test("incline_roll").parse(tmp_path, campaign.tests["roll"])
    assert r["rolling_friction"] == pytest.approx(mu_r, rel=1e-3)
    assert r["roll_distance"] == stop_x and r["rolled"] == 1.0
    assert r["rolling_friction_eq12"] == pytest.approx(lab.rolling_friction(0.1, 45.0, stop_x))


@pytest.mark.parametrize("state,kind", [(2, "ran_off"), (0, "not_stopped")])
def test_roll_parser_fails_a_ball_that_did_not_stop(tmp_path, campaign, state, kind):
    rows = [[i * 1e-3, 0.0, R, 0.0, 0.0, 0.0] for i in range(10)]
    _write(tmp_path, rows, "t x z vx vz omegay",
           [f"ball radius {R}", f"final state {state} time 8.0 x 0.5 z {R} speed 0.3 atoms 1"])
    with pytest.raises(RunFailed) as exc:
        bench_test("incline_roll").parse(tmp_path, campaign.tests["roll"])
    assert exc.value.kind == kind


def test_slip_parser_reads_a_synthetic_slip(tmp_path, campaign):
    """At rest (a little spring creep) until tan(phi) = 0.5, then sliding from rest."""
    mu, rate = 0.5, math.radians(5.0)
    phi_s = math.atan(mu)
    rows = []
    for i in range(6000):
        t = i * 1e-3
        phi = rate * t
        if phi < phi_s:
            s = 1e-7 * phi / phi_s
        else:
            tau = (phi - phi_s) / rate
            s = 1e-7 + G * math.cos(phi_s) * (1 + mu * mu) * rate * tau ** 3 / 6
        rows.append([t, phi, s])
        if s > 2 * R:
            break
    _write(tmp_path, rows, "t phi s", [f"raft radius {R} particles 4", f"final state 1 time {t} phi {phi} s {s} atoms 4"])
    r = bench_test("incline_slip").parse(tmp_path, campaign.tests["slip"])
    assert r["slip_angle"] == pytest.approx(math.degrees(phi_s), abs=0.25)   # 0.01 R detection lag
    assert r["slip_angle"] > math.degrees(phi_s)
    assert r["static_friction"] == pytest.approx(mu, rel=0.01)


def test_slip_parser_fails_a_sample_that_never_slid(tmp_path, campaign):
    rows = [[i * 1e-2, i * 1e-3, 0.0] for i in range(100)]
    _write(tmp_path, rows, "t phi s", [f"raft radius {R} particles 4", "final state 0 time 1 phi 1.396 s 0 atoms 4"])
    with pytest.raises(RunFailed, match="had not slid"):
        bench_test("incline_slip").parse(tmp_path, campaign.tests["slip"])


# --- validity of the readings -------------------------------------------------------------

def test_a_contact_too_short_for_its_samples_is_an_invalid_reading(tmp_path, campaign):
    """Printed every 50 us, a 0.2 ms contact is a few samples: no rebound velocity to read."""
    assert_invalid_reading(bench_test("collision"), _rebound(tmp_path, dt=5e-5), campaign.tests["collision"],
                           "contact_resolved", "spans 6 printed timesteps, at least 10 needed", "steps_per_contact")


def test_an_impact_slower_than_the_drop_is_an_invalid_reading(tmp_path, campaign):
    """Hitting at 1.5 m/s, the particle did not fall the 0.2 m the lab drops it."""
    assert_invalid_reading(bench_test("collision"), _rebound(tmp_path, speed=1.5), campaign.tests["collision"],
                           "impact_speed", "from the 1.981 m/s of a 0.2 m fall", "set drop_height above")


def test_a_sample_that_stopped_on_the_slope_is_an_invalid_reading(tmp_path, campaign):
    rows = [[i * 1e-3, -0.05 + i * 1e-4, 0.05, 0.0, 0.0, 0.0] for i in range(20)]
    _write(tmp_path, rows, "t x z vx vz omegay",
           [f"ball radius {R}", f"final state 1 time 1.0 x -0.0481 z 0.05 speed 0.0 atoms 1"])
    assert_invalid_reading(bench_test("incline_roll"), tmp_path, campaign.tests["roll"], "on_flat",
                           "48.1 mm (horizontally) short of its foot", "use a steeper slope")


@pytest.mark.parametrize("creep, words", [
    (lambda t: 2e-4 * t, "into the tilt, under the 0.5 degree at rest needed"),     # sliding as the tilt starts
    (lambda t: -1e-4 * t, "radii up the plate"),                                     # pushed up the plate
])
def test_a_slip_that_did_not_start_from_rest_is_an_invalid_reading(tmp_path, campaign, creep, words):
    rate = math.radians(5.0)
    rows = [[i * 1e-3, rate * i * 1e-3, creep(i * 1e-3)] for i in range(2000)]
    _write(tmp_path, rows, "t phi s", [f"raft radius {R} particles 4", "final state 1 time 2 phi 0.17 s 0.002 atoms 4"])
    assert_invalid_reading(bench_test("incline_slip"), tmp_path, campaign.tests["slip"], "at_rest", words,
                           "lengthen settle_time")


def test_a_plate_of_the_grains_own_material_takes_the_grain_on_grain_rolling_torque(tmp_path):
    """A drop on a plate of soil: the plate (a wall, torque limit mu_r |Fn| R) takes half
    the soil-soil pair's LIGGGHTS rolling value (whose limit between two equal grains is
    mu_r |Fn| R/2), so the torque is a grain's on grains; the pair itself keeps its value."""
    from campaign_text import CAMPAIGN
    text = CAMPAIGN.replace("  funnel: {template: funnel", "  drop: {template: collision, material: soil, wall: soil}\n"
                                                              "  funnel: {template: funnel")
    campaign = load_campaign(write_campaign(tmp_path, text))
    deck = build_run(campaign, "drop", {"soil-soil.rolling_friction": 0.5}, 0, "fake").files["in.deck"]
    line = next(ln for ln in deck.splitlines() if "coefficientRollingFriction" in ln)
    r11, r12, r21, r22 = (float(v) for v in line.split()[-4:])
    assert r11 == 0.5 and r12 == r21 == 0.25
