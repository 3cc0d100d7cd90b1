"""`dem-calib measure shear`: direct shear rows to a Mohr-Coulomb line, against a known
line, the closed-form least squares and the CLI's rows; bad input exits 2."""

import json
import math
import re

import numpy as np
import pytest
from click.testing import CliRunner

from dem_calib.campaign import lab_readings as measure
from dem_calib.cli import main
from dem_calib.responses import mohr_coulomb

# the 2023 EDEM calibration's soil: c = 33 kPa, phi = 27.6 deg; tau = c + sigma tan(phi)
# at 50, 100, 200, 300 kPa is 59.14, 85.29, 137.57, 189.86 kPa, read to 0.1 kPa
SIGMA = [50e3, 100e3, 200e3, 300e3]
TAU = [59.1e3, 85.3e3, 137.6e3, 189.9e3]


def _args(sigma, tau):
    return [a for s, t in zip(sigma, tau) for a in ("--normal-stress", str(s), "--shear-stress", str(t))]


def _run(*args):
    return CliRunner().invoke(main, ["measure", "shear", *map(str, args)])


def test_fit_recovers_a_known_line_within_its_standard_errors():
    rng = np.random.default_rng(7)
    sigma = np.repeat([50e3, 100e3, 200e3, 300e3], 3)
    tau = 33e3 + sigma * math.tan(math.radians(27.6)) + rng.normal(0, 1500, sigma.size)
    f = mohr_coulomb.fit(sigma, tau)
    assert abs(f.cohesion_pa - 33e3) < 3 * f.cohesion_se_pa
    assert abs(f.friction_angle_deg - 27.6) < 3 * f.friction_angle_se_deg
    assert f.n == 12 and 0 < f.cohesion_se_pa < 3000 and 0 < f.friction_angle_se_deg < 1
    assert f.residual_sd_pa == pytest.approx(1500, rel=0.5) and f.warnings == ()


def test_fit_matches_the_closed_form_least_squares_and_the_delta_method():
    sigma = np.array([5e3, 5e3, 10e3, 20e3, 20e3, 40e3])
    tau = np.array([4.1e3, 4.6e3, 7.0e3, 12.9e3, 12.2e3, 23.8e3])
    sxx = ((sigma - sigma.mean()) ** 2).sum()
    b = ((sigma - sigma.mean()) * (tau - tau.mean())).sum() / sxx
    c = tau.mean() - b * sigma.mean()
    s = math.sqrt(((tau - c - b * sigma) ** 2).sum() / (sigma.size - 2))
    b_se, c_se = s / math.sqrt(sxx), s * math.sqrt(1 / sigma.size + sigma.mean() ** 2 / sxx)
    r2 = 1 - ((tau - c - b * sigma) ** 2).sum() / ((tau - tau.mean()) ** 2).sum()
    f = mohr_coulomb.fit(sigma, tau)
    assert f.cohesion_pa == pytest.approx(c) and f.cohesion_se_pa == pytest.approx(c_se)
    assert f.slope == pytest.approx(b) and f.slope_se == pytest.approx(b_se)
    assert f.friction_angle_deg == pytest.approx(math.degrees(math.atan(b)))
    assert f.friction_angle_se_deg == pytest.approx(math.degrees(b_se / (1 + b * b)))
    assert f.residual_sd_pa == pytest.approx(s) and f.r_squared == pytest.approx(r2)


@pytest.mark.parametrize("sigma,tau,fragment", [
    ([50e3, 100e3, 200e3], [20e3, 48e3, 101e3], "below zero by more than two standard errors"),
    ([50e3, 100e3, 200e3], [29e3, 57e3, 116e3], "cohesionless"),
    ([50e3, 100e3, 200e3], [60e3, 30e3, 10e3], "outside 0-60 deg"),
])
def test_fit_warns_of_a_negative_cohesion_and_an_implausible_angle(sigma, tau, fragment):
    f = mohr_coulomb.fit(sigma, tau)
    assert any(fragment in w for w in f.warnings), f.warnings


def test_rows_are_the_mean_std_and_count_at_each_normal_stress():
    r = measure.shear([5e3, 5e3, 12.5e3, 20e3], [4.0e3, 4.4e3, 8.0e3, 11.9e3], test_prefix="soil_box")
    assert [row["test"] for row in r.rows] == ["soil_box_5kpa", "soil_box_12p5kpa", "soil_box_20kpa"]
    assert all(re.fullmatch(r"[A-Za-z0-9_]+", row["test"]) for row in r.rows)   # the schema's test names
    assert r.rows[0] == {"test": "soil_box_5kpa", "response": "shear_strength", "value": pytest.approx(4.2e3),
                         "std": pytest.approx(math.sqrt(2) * 200), "n": 2}
    assert r.rows[1]["std"] == pytest.approx(r.fit.residual_sd_pa) and r.rows[1]["n"] == 1
    assert any("soil_box_12p5kpa, soil_box_20kpa: one row each" in n for n in r.notes)
    assert r.tests["soil_box_12p5kpa"] == {"template": "direct_shear", "material": "soil", "normal_stress": 12.5e3}


def test_text_gives_c_phi_rows_and_test_blocks():
    result = _run(*_args(SIGMA, TAU))
    assert result.exit_code == 0, result.output
    out = result.output
    assert "cohesion c: 32.963 +- 0.022 kPa" in out
    assert "friction angle phi: 27.6 +- 0.005 deg" in out
    assert "test,response,value,std,n" in out and "shear_50kpa,shear_strength,59100,22.5,1" in out
    assert "shear_300kpa: {template: direct_shear, material: soil, normal_stress: 300000}" in out
    assert "placeholder" in out and "warning" not in out


def test_json_result():
    result = _run(*_args(SIGMA, TAU), "--json")
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["cohesion"]["unit"] == "Pa" and out["cohesion"]["value"] == pytest.approx(33e3, abs=100)
    assert out["friction_angle"]["unit"] == "deg" and out["friction_angle"]["value"] == pytest.approx(27.6, abs=0.05)
    assert out["friction_angle"]["standard_error"] > 0 and out["cohesion"]["standard_error"] > 0
    assert out["n"] == 4 and out["r_squared"] > 0.999 and out["warnings"] == []
    assert [r["value"] for r in out["rows"]] == TAU
    assert [r["std"] for r in out["rows"]] == pytest.approx([out["residual_sd"]] * 4)
    assert out["tests"]["shear_100kpa"]["normal_stress"] == 100e3


def test_kpa_typed_as_pa_is_a_warning():
    result = _run(*_args([50, 100, 200], [59.1, 85.3, 137.6]))
    assert result.exit_code == 0 and "warning: every --normal-stress is below 1 kPa" in result.output


@pytest.mark.parametrize("args,message", [
    (_args(SIGMA, TAU) + ["--normal-stress", "400000"], "--normal-stress given 5 times but --shear-stress 4 times"),
    (_args(SIGMA[:2], TAU[:2]), "2 rows: give at least 3"),
    (_args([100e3] * 3, TAU[:3]), "every row has --normal-stress 100000 Pa"),
    (_args(["abc", *SIGMA[1:]], TAU), "--normal-stress 'abc' is not a number (Pa)"),
    (_args(SIGMA, ["nan", *TAU[1:]]), "finite"),
    (_args([-50e3, *SIGMA[1:]], TAU), "--normal-stress -50000 Pa is negative"),
    (_args(SIGMA, TAU) + ["--test-prefix", "shear-box"], "--test-prefix 'shear-box' must be letters"),
    ([], "no rows"),
])
def test_bad_input_exits_2_with_a_message(args, message):
    result = _run(*args)
    assert result.exit_code == 2, result.output
    assert message in result.stderr and "Traceback" not in result.output and result.stdout == ""


def test_bad_input_with_json_prints_the_error_as_json_too():
    result = _run(*_args(SIGMA[:2], TAU[:2]), "--json")
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "2 rows: give at least 3" in json.loads(result.stdout)["error"]
    assert "2 rows: give at least 3" in result.stderr
