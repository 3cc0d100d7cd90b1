"""`dem-calib fit` on the tables people have: a sniffed separator (comma, semicolon, tab),
decimal commas, factor ranges that do not fit the data (warned on stderr), the fitted
equation in coded and actual units (Design-Expert's 'Final Equation'), and the Cor total
row's mean square left blank."""

import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from dem_calib.analysis.table_fit import (Factor, actual_equation, coded_equation, fit_table,
                                          predict_actual, read_table, sniff_separator)
from dem_calib.cli import main
from test_fit_command import FACTORS, NAMES, _write_table5

# a 2-factor face-centred table: mu_s 0.2/0.5/0.8, mu_r 0.1/0.2/0.3, angle in degrees
ROWS = [(0.2, 0.1, 30.5), (0.8, 0.1, 35.1), (0.2, 0.3, 33.0), (0.8, 0.3, 39.9), (0.5, 0.2, 35.2),
        (0.5, 0.2, 35.6), (0.2, 0.2, 31.9), (0.8, 0.2, 37.4), (0.5, 0.1, 33.1), (0.5, 0.3, 36.8)]


def _write(path, sep=",", decimal="."):
    lines = [sep.join(["run", "mu_s", "mu_r", "angle"])]
    for i, row in enumerate(ROWS, start=1):
        lines.append(sep.join([str(i)] + [f"{v:g}".replace(".", decimal) for v in row]))
    path.write_text("\n".join(lines) + "\n")
    return path


def _fit(*args):
    return CliRunner().invoke(main, ["fit", *map(str, args)])


@pytest.mark.parametrize("sep, decimal", [(",", "."), (";", "."), (";", ","), ("\t", "."), ("\t", ",")])
def test_separator_is_sniffed_and_decimal_commas_read(tmp_path, sep, decimal):
    path = _write(tmp_path / "t.csv", sep, decimal)
    assert sniff_separator(path.read_text()) == sep
    table = read_table(path, ["mu_s", "mu_r", "angle"])
    assert list(table["mu_s"]) == [r[0] for r in ROWS]          # 0,2 read as 0.2
    assert list(table["angle"]) == [r[2] for r in ROWS]
    assert list(table.index) == list(range(2, 12))
    result = _fit(path, "--factor", "mu_s:0.2:0.8", "--factor", "mu_r:0.1:0.3", "--response", "angle",
                  "--out", tmp_path / "o")
    assert result.exit_code == 0, result.output
    doc = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert doc["runs"] == 10
    assert doc["table_format"] == {"separator": {",": "comma", ";": "semicolon", "\t": "tab"}[sep],
                                   "decimal": decimal}


def test_decimal_comma_in_a_comma_separated_file_says_the_fix(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text('mu_s,angle\n0.2,30\n"0,5",31\n0.8,35\n')
    result = _fit(path, "--factor", "mu_s:0.2:0.8", "--response", "angle", "--out", tmp_path / "o")
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert (f"Error: {path}, line 3, column 'mu_s': decimal comma: '0,5' is not a number in a "
            "comma-separated file; write 0.5, or separate the fields with ';'") in result.output


def test_a_bad_cell_of_a_semicolon_file_names_line_and_column(tmp_path):
    path = _write(tmp_path / "t.csv", ";", ",")
    lines = path.read_text().splitlines()
    lines[3] = lines[3].replace("33", "3x3")
    path.write_text("\n".join(lines) + "\n")
    result = _fit(path, "--factor", "mu_s:0.2:0.8", "--factor", "mu_r:0.1:0.3", "--response", "angle",
                  "--out", tmp_path / "o")
    assert result.exit_code == 2
    assert f"{path}, line 4, column 'angle': '3x3' is not a finite number" in result.output


def test_a_range_wider_than_the_data_is_warned_on_stderr(tmp_path):
    path = _write(tmp_path / "t.csv")
    result = _fit(path, "--factor", "mu_s:-1:1", "--factor", "mu_r:0.1:0.3", "--response", "angle",
                  "--out", tmp_path / "o")
    assert result.exit_code == 0, result.output                  # a warning, not an error
    expected = (f"warning: {path}, column 'mu_s': the data (0.2..0.8) cover 30% of --factor mu_s:-1:1; "
                "is the range right?")
    assert expected in result.stderr and expected not in result.stdout
    assert "mu_r" not in result.stderr                          # its data span its whole range
    warnings = json.loads((tmp_path / "o" / "fit.json").read_text())["warnings"]
    assert any("cover 30% of --factor mu_s:-1:1" in w for w in warnings)


def test_data_outside_the_range_is_warned_with_its_lines(tmp_path):
    path = _write(tmp_path / "t.csv")
    result = _fit(path, "--factor", "mu_s:0.2:0.8", "--factor", "mu_r:0.15:0.3", "--response", "angle",
                  "--out", tmp_path / "o")
    assert result.exit_code == 0, result.output
    assert (f"warning: {path}, column 'mu_r': 3 of 10 runs lie outside --factor mu_r:0.15:0.3 "
            "(data 0.1..0.3; lines 2, 3, 10)") in result.stderr
    assert "mu_s" not in result.stderr


def test_no_warning_when_the_ranges_fit(tmp_path):
    result = _fit(_write(tmp_path / "t.csv"), "--factor", "mu_s:0.2:0.8", "--factor", "mu_r:0.1:0.3",
                  "--response", "angle", "--out", tmp_path / "o")
    assert result.exit_code == 0 and "warning:" not in result.stderr


@pytest.mark.parametrize("model", ["linear", "2fi", "quadratic"])
def test_actual_equation_equals_the_coded_one_at_any_point(tmp_path, model):
    table = _write_table5(tmp_path / "t5.csv")
    lows, highs = [0.4, 0.7, 0.2], [0.6, 0.8, 0.32]
    fit = fit_table(table, [Factor(n, lo, hi) for n, lo, hi in zip(NAMES, lows, highs)], "angle", model=model)
    coded = dict(coded_equation(fit))
    actual = dict(actual_equation(fit))
    assert list(coded)[0] == list(actual)[0] == "Intercept"
    assert len(actual) == len(coded)                            # a hierarchical model: same terms
    for point in ([0.45, 0.72, 0.3], [0.6, 0.8, 0.2], [0.5, 0.75, 0.26], [0.3, 0.9, 0.1]):
        x = dict(zip(NAMES, point))
        xc = [(v - (lo + hi) / 2) / ((hi - lo) / 2) for v, lo, hi in zip(point, lows, highs)]
        expected = float(fit.surface.predict(np.array([xc]))[0])
        assert predict_actual(fit, x) == pytest.approx(expected, rel=1e-10)
        # evaluate the printed labels of the actual equation by hand
        total = 0.0
        for label, c in actual.items():
            value = 1.0
            if label != "Intercept":
                for part in label.split(" * "):
                    name, _, power = part.partition("^")
                    value *= x[name] ** int(power or 1)
            total += c * value
        assert total == pytest.approx(expected, rel=1e-10)


def test_final_equations_printed_and_in_fit_json(tmp_path):
    table = _write_table5(tmp_path / "t5.csv")
    result = _fit(table, *FACTORS, "--response", "angle", "--model", "quadratic", "--out", tmp_path / "o")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert "Final Equation in Terms of Coded Factors:" in out
    assert "Final Equation in Terms of Actual Factors:" in out
    assert "+44.71" in out and "* B^2" in out                    # coded: intercept 44.71, letters
    assert "* static_friction * rolling_friction" in out and "* restitution^2" in out
    doc = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert doc["equation_coded"]["Intercept"] == pytest.approx(44.71)
    assert doc["equation_coded"]["BC"] == pytest.approx(2.0425)
    # the actual BC coefficient is the coded one over the two half ranges
    assert doc["equation_actual"]["static_friction * rolling_friction"] == pytest.approx(2.0425 / (0.05 * 0.06))
    assert list(doc["equation_actual"])[:4] == ["Intercept", *NAMES]


def test_cor_total_mean_square_is_blank(tmp_path):
    table = _write_table5(tmp_path / "t5.csv")
    result = _fit(table, *FACTORS, "--response", "angle", "--model", "quadratic", "--out", tmp_path / "o")
    assert result.exit_code == 0, result.output
    anova = pd.read_csv(tmp_path / "o" / "anova.csv").set_index("term")
    assert np.isnan(anova.loc["Cor total", "mean_sq"]) and anova.loc["Cor total", "df"] == 16
    assert anova.loc["Cor total", "sum_sq"] > 0 and anova.loc["Residual", "mean_sq"] > 0
    raw = (tmp_path / "o" / "anova.csv").read_text().splitlines()
    assert [line for line in raw if line.startswith("Cor total,")][0].endswith(",16,,,")
    printed = [line for line in result.stdout.splitlines() if line.strip().startswith("Cor total")][0]
    assert printed.split() == ["Cor", "total", printed.split()[2], "16"]   # SS and df, nothing after
