"""Tooth-tip kinematics of the picking wheel (reference study Section 2.1, Eqs. 1-10).

Physics first (derivatives, speeds, loops, the junction of adjacent teeth found on the
drawn paths), then the study's numbers for v0 = 1.38 m/s, n = 80 rpm, R = 0.30 m, z = 6:
asserted where they follow, the computed value asserted (and the study's shown not to
follow) where they do not; see the module docstring of dem_calib.kinematics. Then the CLI.
"""

import json
import math

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from dem_calib import kinematics as k
from dem_calib.cli import main

V0, RPM, R, Z, DEPTH = 1.38, 80.0, 0.30, 6, 0.15
W = 2 * math.pi * RPM / 60
SENSES = [k.UP_CUT, k.DOWN_CUT]


def _crossings(xa, ya, xb, yb, same=False):
    """Points (x, y) where polyline a crosses polyline b (a with itself if `same`,
    neighbouring segments excluded)."""
    p, r = np.c_[xa[:-1], ya[:-1]], np.c_[np.diff(xa), np.diff(ya)]
    q, s = np.c_[xb[:-1], yb[:-1]], np.c_[np.diff(xb), np.diff(yb)]
    cross = lambda u, v: u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
    d = q[None, :, :] - p[:, None, :]
    den = cross(r[:, None, :], s[None, :, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        t, u = cross(d, s[None, :, :]) / den, cross(d, r[:, None, :]) / den
    hit = (den != 0) & (t >= 0) & (t < 1) & (u >= 0) & (u < 1)
    if same:
        i, j = np.indices(hit.shape)
        hit &= np.abs(i - j) > 1
    i, j = np.nonzero(hit)
    return p[i] + t[i, j][:, None] * r[i]


@pytest.mark.parametrize("sense", SENSES)
def test_velocity_and_acceleration_are_the_derivatives_of_the_trajectory(sense):
    t = np.linspace(-0.4, 0.4, 8001)
    x, y = k.tip_position(t, V0, W, R, sense)
    vx, vy = k.tip_velocity(t, V0, W, R, sense)
    ax, ay = k.tip_acceleration(t, V0, W, R, sense)
    inner = slice(1, -1)
    assert np.gradient(x, t)[inner] == pytest.approx(vx[inner], abs=1e-5)
    assert np.gradient(y, t)[inner] == pytest.approx(vy[inner], abs=1e-5)
    assert np.gradient(vx, t)[inner] == pytest.approx(ax[inner], abs=1e-4)
    assert np.gradient(vy, t)[inner] == pytest.approx(ay[inner], abs=1e-4)


@pytest.mark.parametrize("sense", SENSES)
def test_tip_turns_at_omega_r_about_the_hub_with_centripetal_acceleration(sense):
    t = np.linspace(0, 1.5, 1001)
    vx, vy = k.tip_velocity(t, V0, W, R, sense)
    ax, ay = k.tip_acceleration(t, V0, W, R, sense)
    x, y = k.tip_position(t, V0, W, R, sense)
    assert np.hypot(vx - V0, vy) == pytest.approx(W * R)            # relative to the hub
    assert np.hypot(ax, ay) == pytest.approx(R * W ** 2)             # |a| = R omega^2
    hub = np.c_[V0 * t, np.full_like(t, R)]                          # hub R above the lowest point
    assert np.hypot(x - hub[:, 0], y - hub[:, 1]) == pytest.approx(R)
    assert np.c_[ax, ay] / (R * W ** 2) == pytest.approx((hub - np.c_[x, y]) / R)  # towards the hub
    assert k.tip_speed(t, V0, W, R, sense) == pytest.approx(np.hypot(vx, vy))       # Eq. 4
    # the lowest point at t = 0 moves forward (up-cut, Eq. 1) or backward (down-cut) about the hub
    assert np.sign(k.tip_velocity(0.0, V0, W, R, sense)[0] - V0) == sense


@pytest.mark.parametrize("sense", SENSES)
@pytest.mark.parametrize("lam", [0.5, 0.95, 1.05, 1.82, 3.0])
def test_the_path_loops_iff_lambda_exceeds_one(sense, lam):
    omega = lam * V0 / R
    t = np.linspace(0, 2 * 2 * math.pi / omega, 721)
    x, y = k.tip_position(t, V0, omega, R, sense)
    loops = len(_crossings(x, y, x, y, same=True)) > 0
    assert loops == (lam > 1)
    assert (np.min(k.tip_velocity(t, V0, omega, R, sense)[0]) < 0) == (lam > 1)  # moves backward
    assert k.design(V0, lam * V0 / R * 60 / (2 * math.pi), R, Z, DEPTH).loops == (lam > 1)


@pytest.mark.parametrize("rotation", ["up-cut", "down-cut"])
@pytest.mark.parametrize("rpm, teeth", [(80, 6), (50, 6), (80, 3), (120, 8), (30, 4)])
def test_h0_is_the_lowest_crossing_of_two_adjacent_teeth_paths(rotation, rpm, teeth):
    d = k.design(V0, rpm, R, teeth, DEPTH, rotation=rotation)
    tr = k.trajectories(d, turns=1.0, points_per_turn=1500)  # half a turn either side of tooth 1's lowest point
    pts = _crossings(tr["x1_m"], tr["y1_m"], tr["x2_m"], tr["y2_m"])
    assert len(pts)
    lowest = pts[np.argmin(pts[:, 1])]
    assert lowest[1] == pytest.approx(d.protrusion_height_m, abs=2e-5)
    assert lowest[0] == pytest.approx(d.tooth_pitch_m / 2, abs=2e-5)
    # tooth 2 follows tooth 1's path, S further forward and t later
    x1, y1 = k.tip_position(tr["t_s"] - d.tooth_interval_s, V0, d.omega_rad_s, R, d.sense)
    assert tr["x2_m"] == pytest.approx(x1 + d.tooth_pitch_m) and tr["y2_m"] == pytest.approx(y1)
    assert d.required_penetration_m == pytest.approx(DEPTH + d.protrusion_height_m)


def test_eq9_is_the_small_angle_form_for_a_down_cut_wheel_not_for_eq1():
    """With many teeth (small junction angles) the exact down-cut h0 tends to Eq. 9's
    R (1 - cos(pi / (z (lambda - 1)))); Eq. 1's sense tends to pi / (z (lambda + 1))."""
    lam, z = 3.0, 200
    down = k.protrusion_height(R, lam, z, k.DOWN_CUT)
    up = k.protrusion_height(R, lam, z, k.UP_CUT)
    assert down == pytest.approx(k.protrusion_height_eq9(R, lam, z), rel=1e-3)
    assert up == pytest.approx(R * (1 - math.cos(math.pi / (z * (lam + 1)))), rel=1e-3)
    assert up < down / 3
    assert math.isnan(k.protrusion_height_eq9(R, 0.9, z))


# --- the study's numbers (Section 2.1) ---------------------------------------------

@pytest.fixture(scope="module")
def up():
    return k.design(V0, RPM, R, Z, DEPTH)


@pytest.fixture(scope="module")
def down():
    return k.design(V0, RPM, R, Z, DEPTH, rotation="down-cut")


def test_omega_follows_to_the_printed_digits_truncated(up):
    assert up.omega_rad_s == pytest.approx(8.3776, abs=5e-5)
    assert math.floor(up.omega_rad_s * 100) / 100 == 8.37   # study: 8.37 (rounding gives 8.38)


def test_lambda_161_does_not_follow_from_the_stated_inputs(up):
    assert up.speed_ratio == pytest.approx(1.8212, abs=5e-5)  # omega R / v0
    assert round(up.speed_ratio, 2) != 1.61
    # what 1.61 would need, one input at a time
    assert 1.61 * V0 / W == pytest.approx(0.2652, abs=5e-5)                   # R, m
    assert W * R / 1.61 == pytest.approx(1.5610, abs=5e-5)                    # v0, m/s
    assert 1.61 * V0 / R * 60 / (2 * math.pi) == pytest.approx(70.72, abs=5e-3)  # n, rpm
    # nor is it a mean of Eq. 4's |v| / v0 over a turn
    t = np.linspace(0, 2 * math.pi / W, 10001)
    assert np.mean(k.tip_speed(t, V0, W, R)) / V0 == pytest.approx(1.961, abs=1e-3)


def test_eqs_2_and_4_as_printed_miss_an_omega(up):
    t = np.linspace(0, 0.75, 301)
    vy = k.tip_velocity(t, V0, W, R)[1]
    printed_vy = R * np.sin(W * t)                       # Eq. 2 as printed
    assert vy == pytest.approx(W * printed_vy)           # off by the factor omega
    assert up.tip_acceleration_m_s2 == pytest.approx(21.055, abs=5e-4)
    assert up.tip_acceleration_m_s2 not in (pytest.approx(R ** 2 * W ** 2), pytest.approx(R * W))  # Eq. 4's a
    assert (up.tip_speed_min_m_s, up.tip_speed_max_m_s) == pytest.approx((W * R - V0, W * R + V0))


def test_interval_and_pitch_follow_but_eq8_as_printed_is_not_a_length(up):
    assert up.tooth_interval_s == pytest.approx(0.125)          # Eq. 7: 0.75 s per turn / 6
    assert up.tooth_pitch_m == pytest.approx(0.1725)             # Eqs. 6, 8: v0 t
    assert up.tooth_pitch_m == pytest.approx(2 * math.pi * R / (Z * up.speed_ratio))
    assert 2 * math.pi * R / (Z * W) == pytest.approx(0.0375)    # Eq. 8 as printed, m s
    assert 2 * math.pi * R / Z == pytest.approx(0.3142, abs=1e-4)  # the circumferential pitch


def test_h0_min_10_mm_follows_from_no_reading(up, down):
    assert up.protrusion_height_m == pytest.approx(0.00519, abs=5e-6)       # Eq. 1's sense, exact
    assert down.protrusion_height_m == pytest.approx(0.10874, abs=5e-6)     # down-cut, exact
    assert up.protrusion_height_eq9_m == pytest.approx(0.05894, abs=5e-6)   # Eq. 9, lambda 1.821
    eq9_study_lambda = k.protrusion_height_eq9(R, 1.61, Z)
    assert eq9_study_lambda == pytest.approx(0.10390, abs=5e-6)              # Eq. 9, lambda 1.61
    assert k.protrusion_height(R, 1.61, Z) == pytest.approx(0.00607, abs=5e-6)            # exact, 1.61
    assert k.protrusion_height(R, 1.61, Z, k.DOWN_CUT) == pytest.approx(0.42280, abs=5e-6)  # loops apart
    for h0 in (up.protrusion_height_m, down.protrusion_height_m, up.protrusion_height_eq9_m,
               eq9_study_lambda, k.protrusion_height(R, 1.61, Z), k.protrusion_height(R, 1.61, Z, k.DOWN_CUT)):
        assert round(h0 * 1e3) != 10   # the study's "h0 min = 10 mm"


def test_eq10_depth_check(up, down):
    assert up.required_penetration_m == pytest.approx(0.15519, abs=5e-6)
    assert down.required_penetration_m == pytest.approx(0.25874, abs=5e-6)
    assert k.design(V0, RPM, R, Z, DEPTH, penetration_m=0.16).depth_ok is True
    assert k.design(V0, RPM, R, Z, DEPTH, penetration_m=0.155).depth_ok is False
    assert k.design(V0, RPM, R, Z, DEPTH, penetration_m=0.2, rotation="down-cut").depth_ok is False
    assert k.design(V0, RPM, R, Z, 0.28, rotation="down-cut").warnings   # the hub would be buried


@pytest.mark.parametrize("kwargs, word", [
    ({"rpm": -80}, "rpm"), ({"rpm": 0}, "rpm"), ({"teeth": 0}, "teeth"), ({"teeth": 2.5}, "teeth"),
    ({"radius_m": 0}, "radius"), ({"forward_speed_m_s": -1}, "forward speed"),
    ({"depth_m": float("nan")}, "depth"), ({"penetration_m": -0.1}, "penetration"),
    ({"rotation": "sideways"}, "rotation")])
def test_design_refuses_inputs_that_describe_no_wheel(kwargs, word):
    args = {"forward_speed_m_s": V0, "rpm": RPM, "radius_m": R, "teeth": Z, "depth_m": DEPTH, **kwargs}
    with pytest.raises(ValueError, match=word):
        k.design(**args)


# --- CLI ------------------------------------------------------------------------------

STUDY = ["kinematics", "--forward-speed", "1.38", "--rpm", "80", "--radius", "0.30", "--teeth", "6",
         "--depth", "0.15"]


def _run(*args):
    return CliRunner().invoke(main, [*args])


def test_cli_prints_the_table_and_writes_numbers_trajectory_and_figure(tmp_path, up):
    result = _run(*STUDY, "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    for text in ("8.3776", "1.8212", "0.1250", "172.50", "5.19", "58.94", "155.19", "up-cut",
                 "Eq. 10 not checked"):
        assert text in result.output
    numbers = json.loads((tmp_path / "kinematics.json").read_text())
    expected = up.as_dict()
    assert numbers.pop("warnings") == expected.pop("warnings") == []
    assert numbers == pytest.approx(expected)
    tr = pd.read_csv(tmp_path / "trajectory.csv")
    assert {"t_s", "x1_m", "y1_m", "x2_m", "y2_m", "vx1_m_s", "ax1_m_s2"} <= set(tr.columns)
    assert tr["y1_m"].min() == pytest.approx(0, abs=1e-6) and tr["y1_m"].max() == pytest.approx(2 * R)
    assert (tmp_path / "trajectories.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_down_cut_and_the_depth_check_sets_the_exit_status(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                           # the default --out is ./out/kinematics
    ok = _run(*STUDY, "--penetration", "0.16")
    assert ok.exit_code == 0 and "ok" in ok.output
    fails = _run(*STUDY, "--rotation", "down-cut", "--penetration", "0.2")
    assert fails.exit_code == 1 and "108.74" in fails.output and "FAILS" in fails.output


@pytest.mark.parametrize("option, value, word", [
    ("--rpm", "-80", "rpm"), ("--teeth", "0", "teeth"), ("--radius", "0", "radius"),
    ("--forward-speed", "-1.38", "forward speed"), ("--depth", "nan", "depth"),
    ("--teeth", "6.5", "teeth"), ("--rotation", "sideways", "rotation")])
def test_cli_bad_input_exits_2_with_a_message(option, value, word):
    args = list(STUDY)
    if option in args:
        i = args.index(option)
        args[i + 1] = value
    else:
        args += [option, value]
    result = _run(*args)
    assert result.exit_code == 2, result.output
    assert "Error" in result.output and word in result.output
    assert "Traceback" not in result.output and isinstance(result.exception, SystemExit)


def test_cli_out_that_is_a_file_exits_2(tmp_path):
    (tmp_path / "taken").write_text("")
    result = _run(*STUDY, "--out", str(tmp_path / "taken" / "sub"))
    assert result.exit_code == 2 and "--out" in result.output and "Traceback" not in result.output
