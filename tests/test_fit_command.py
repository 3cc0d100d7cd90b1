"""`dem-calib fit` on the reference study's Table 5 written in actual units (Fang et al.
2025, Table 4 levels: A restitution 0.4/0.5/0.6, B static friction 0.7/0.75/0.8,
C rolling friction 0.2/0.26/0.32), checked against an independent least-squares ANOVA;
and every bad input exits 2 with one message and no traceback."""

import json
from itertools import combinations

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from dem_calib.cli import main
from dem_calib.doe import to_actual
from test_reference_tables import TABLE5

NAMES = ["restitution", "static_friction", "rolling_friction"]
LOWS, HIGHS = [0.4, 0.7, 0.2], [0.6, 0.8, 0.32]
FACTORS = [f"--factor={n}:{lo}:{hi}" for n, lo, hi in zip(NAMES, LOWS, HIGHS)]
LABELS = ["A", "B", "C", "AB", "AC", "BC", "A^2", "B^2", "C^2"]
ROWS = ["Model", "Residual", "Lack of fit", "Pure error", "Cor total"]


def _write_table5(path, rows=None):
    """Table 5 as a lab would type it: run number, actual values, the angle (not in
    --factor order: rolling friction first)."""
    actual = to_actual(TABLE5[:, :3], LOWS, HIGHS)
    lines = ["run,rolling_friction,restitution,static_friction,angle"]
    for i, (x, y) in enumerate(zip(actual, TABLE5[:, 3]), start=1):
        lines.append(f"{i},{x[2]:g},{x[0]:g},{x[1]:g},{y:g}")
    if rows is not None:
        lines = lines[:rows + 1]
    path.write_text("\n".join(lines) + "\n")
    return path


def _fit(args):
    return CliRunner().invoke(main, ["fit", *map(str, args)])


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    return _write_table5(tmp_path_factory.mktemp("table5") / "table5.csv")


@pytest.fixture(scope="module")
def fitted(table, tmp_path_factory):
    out = tmp_path_factory.mktemp("fit")
    result = _fit([table, *FACTORS, "--response", "angle", "--model", "quadratic",
                   "--target", "42.42", "--out", out])
    assert result.exit_code == 0, result.output
    return result, pd.read_csv(out / "anova.csv"), json.loads((out / "fit.json").read_text())


def _independent_anova(x, y):
    """Term SS as the rise in residual SS when the term alone is dropped (numpy lstsq),
    model/residual/total from the full fit, pure error from groups of identical points."""
    k = x.shape[1]
    terms = [(i,) for i in range(k)] + list(combinations(range(k), 2)) + [(i, i) for i in range(k)]
    full = np.column_stack([np.ones(len(y))] + [np.prod(x[:, list(t)], axis=1) for t in terms])

    def sse(columns):
        beta = np.linalg.lstsq(full[:, columns], y, rcond=None)[0]
        return float(np.sum((y - full[:, columns] @ beta) ** 2))

    everything = list(range(full.shape[1]))
    sse_full = sse(everything)
    ss = {label: sse([c for c in everything if c != j]) - sse_full
          for j, label in enumerate(LABELS, start=1)}
    sst = float(np.sum((y - y.mean()) ** 2))
    group = np.unique(np.round(x, 9), axis=0, return_inverse=True)[1].ravel()
    ss_pe = sum(float(np.sum((y[group == g] - y[group == g].mean()) ** 2)) for g in set(group))
    return ss | {"Model": sst - sse_full, "Residual": sse_full, "Lack of fit": sse_full - ss_pe,
                 "Pure error": ss_pe, "Cor total": sst}


def test_anova_matches_independent_least_squares(fitted):
    _, anova, _ = fitted
    assert list(anova.columns) == ["term", "sum_sq", "df", "mean_sq", "F", "p"]
    assert list(anova["term"]) == LABELS + ROWS
    expected = _independent_anova(TABLE5[:, :3].astype(float), TABLE5[:, 3])
    got = anova.set_index("term")
    for term, ss in expected.items():
        assert got.loc[term, "sum_sq"] == pytest.approx(ss, abs=1e-6), term
    assert dict(got["df"]) == {**{t: 1 for t in LABELS}, "Model": 9, "Residual": 7,
                               "Lack of fit": 3, "Pure error": 4, "Cor total": 16}
    assert got.loc["BC", "p"] == pytest.approx(0.016, abs=5e-4)


def test_fit_json_letters_statistics_and_zero_pure_error_warning(fitted):
    _, _, doc = fitted
    assert doc["factors"] == dict(zip("ABC", NAMES))
    assert doc["model"] == "quadratic"
    assert list(doc["coefficients"]) == ["Intercept"] + LABELS
    assert doc["coefficients"]["Intercept"] == pytest.approx(44.71)
    assert doc["coefficients"]["BC"] == pytest.approx(2.0425)
    assert doc["r2"] == pytest.approx(0.855, abs=5e-4)
    assert doc["adj_r2"] == pytest.approx(0.668, abs=5e-4)
    assert doc["pred_r2"] == pytest.approx(-1.33, abs=5e-3)
    assert doc["adeq_precision"] > 0
    assert isinstance(doc["warnings"], list) and all(isinstance(w, str) for w in doc["warnings"])
    assert any(w.startswith("Pure error is zero") for w in doc["warnings"])


def test_target_is_reachable_and_hit_in_actual_units(fitted):
    result, _, doc = fitted
    t = doc["target"]
    assert t["reachable"] is True and t["direction"] is None
    assert t["predicted"] == pytest.approx(42.42, abs=1e-4)
    assert t["interval"][0] < 42.42 < t["interval"][1]
    assert "nearest the design centre" in t["rule_description"]
    assert set(t["point_coded"]) == set(t["point_actual"]) == set(NAMES)
    for name, lo, hi in zip(NAMES, LOWS, HIGHS):
        coded, actual = t["point_coded"][name], t["point_actual"][name]
        assert -1 <= coded <= 1
        assert actual == pytest.approx((lo + hi) / 2 + coded * (hi - lo) / 2)
        assert lo - 1e-9 <= t["extent"][name][0] <= t["extent"][name][1] <= hi + 1e-9
    # one angle identifies none of the three factors (discrepancy 14 of the reference tests)
    assert t["unidentified"] == NAMES
    assert t["extent"]["static_friction"] == pytest.approx([0.7, 0.8], abs=1e-3)
    # the summary shows the ANOVA, the R2s, the warning and the chosen point
    out = result.output
    for text in ("Lack of fit", "predicted R2", "Pure error is zero", "reachable",
                 f"static_friction = {t['point_actual']['static_friction']:.6g}", "anova.csv"):
        assert text in out, text


def test_letters_follow_factor_order_not_column_order(table, tmp_path):
    order = [FACTORS[2], FACTORS[0], FACTORS[1]]  # C, A, B of the study become A, B, C
    result = _fit([table, *order, "--response", "angle", "--model", "quadratic", "--out", tmp_path])
    assert result.exit_code == 0, result.output
    doc = json.loads((tmp_path / "fit.json").read_text())
    assert doc["factors"] == {"A": "rolling_friction", "B": "restitution", "C": "static_friction"}
    anova = pd.read_csv(tmp_path / "anova.csv").set_index("term")["sum_sq"]
    assert anova["A"] == pytest.approx(11.544, abs=5e-4)   # the study's C
    assert anova["AB"] == pytest.approx(0.7396, abs=5e-5)  # the study's AC
    assert anova["A^2"] == pytest.approx(11.6375, abs=5e-5)  # the study's C^2


def test_unreachable_target_gives_direction(table, tmp_path):
    result = _fit([table, *FACTORS, "--response", "angle", "--target", "50", "--out", tmp_path])
    assert result.exit_code == 1, result.output  # an unmet target, files still written
    t = json.loads((tmp_path / "fit.json").read_text())["target"]
    assert t["reachable"] is False and set(t["direction"]) == set(NAMES)
    assert t["predicted"] == pytest.approx(t["box_range"][1])
    assert "NOT reachable" in result.output


def test_auto_and_reduce(table, tmp_path):
    result = _fit([table, *FACTORS, "--response", "angle", "--reduce", "--out", tmp_path])
    assert result.exit_code == 0, result.output
    doc = json.loads((tmp_path / "fit.json").read_text())
    assert doc["model"] == "reduced quadratic"
    assert [r["model"] for r in doc["fit_summary"]] == ["linear", "2fi", "quadratic"]
    terms = list(pd.read_csv(tmp_path / "anova.csv")["term"])
    assert "A" not in terms and "BC" in terms and terms[-5:] == ROWS


def _bad(args, *expected):
    result = _fit(args)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert isinstance(result.exception, SystemExit)
    message = [line for line in result.output.splitlines() if line.startswith("Error:")]
    assert len(message) == 1, result.output
    for text in expected:
        assert text in message[0], (text, message[0])
    return message[0]


def test_missing_file(tmp_path):
    missing = tmp_path / "nope.csv"
    _bad([missing, *FACTORS, "--response", "angle", "--out", tmp_path / "o"], str(missing), "no such file")


def test_missing_column(table, tmp_path):
    _bad([table, *FACTORS, "--response", "angel", "--out", tmp_path],
         str(table), "line 1", "'angel'", "no such column")
    _bad([table, "--factor", "friction:0.7:0.8", "--response", "angle", "--out", tmp_path],
         str(table), "'friction'")


@pytest.mark.parametrize("spec, text", [
    ("restitution:0.4", "expected NAME:LOW:HIGH"),
    ("restitution", "expected NAME:LOW:HIGH"),
    (":0.4:0.6", "expected NAME:LOW:HIGH"),
    ("restitution:low:0.6", "LOW 'low' is not a finite number"),
    ("restitution:0.4:nan", "HIGH 'nan' is not a finite number"),
    ("restitution:0.6:0.4", "LOW (0.6) must be below HIGH (0.4)"),
    ("restitution:0.5:0.5", "must be below HIGH"),
])
def test_malformed_factor(table, tmp_path, spec, text):
    _bad([table, "--factor", spec, *FACTORS[1:], "--response", "angle", "--out", tmp_path],
         spec, text)


def test_non_numeric_cell_names_line_and_column(tmp_path):
    path = _write_table5(tmp_path / "t.csv")
    lines = path.read_text().splitlines()
    lines[4] = lines[4].replace("39.98", "39,98").replace(",39,98", ',"39,98"')  # run 4
    lines[6] = lines[6].replace("0.6", "o.6")  # run 6 restitution, reported after line 5
    path.write_text("\n".join(lines) + "\n")
    _bad([path, *FACTORS, "--response", "angle", "--out", tmp_path / "o"],
         str(path), "line 5", "column 'angle'", "decimal comma: '39,98'", "write 39.98")
    lines[4] = lines[4].replace('"39,98"', "39.98")
    path.write_text("\n".join(lines) + "\n")
    _bad([path, *FACTORS, "--response", "angle", "--out", tmp_path / "o"],
         "line 7", "column 'restitution'", "'o.6'")
    lines[6] = lines[6].replace("o.6", "")
    path.write_text("\n".join(lines) + "\n")
    _bad([path, *FACTORS, "--response", "angle", "--out", tmp_path / "o"],
         "line 7", "column 'restitution'", "empty cell")


def test_line_numbers_count_blank_lines(tmp_path):
    path = _write_table5(tmp_path / "t.csv")
    lines = path.read_text().splitlines()
    lines.insert(3, "")
    lines[10] += ",x"  # extra fields in other columns do not matter
    lines[12] = lines[12].rsplit(",", 1)[0]  # run 11 lost its angle
    path.write_text("\n".join(lines) + "\n")
    _bad([path, *FACTORS, "--response", "angle", "--out", tmp_path / "o"],
         "line 13", "column 'angle'", "missing value")


def test_too_few_rows_for_the_model(tmp_path):
    path = _write_table5(tmp_path / "t.csv", rows=8)
    _bad([path, *FACTORS, "--response", "angle", "--model", "quadratic", "--out", tmp_path / "o"],
         str(path), "8 data rows", "10 coefficients", "lower --model")
    header_only = _write_table5(tmp_path / "h.csv", rows=0)
    _bad([header_only, *FACTORS, "--response", "angle", "--out", tmp_path / "o"],
         str(header_only), "no data rows")
    # with 8 rows the linear model is fine
    result = _fit([path, *FACTORS, "--response", "angle", "--model", "linear", "--out", tmp_path / "o"])
    assert result.exit_code == 0, result.output


def test_other_user_mistakes(table, tmp_path):
    _bad([table, *FACTORS, FACTORS[0], "--response", "angle", "--out", tmp_path], "more than once")
    _bad([table, *FACTORS, "--response", "restitution", "--out", tmp_path], "also given as a --factor")
    _bad([table, *FACTORS, "--response", "angle", "--target", "nan", "--out", tmp_path], "--target")
    _bad([table, *FACTORS, "--response", "angle", "--model", "cubic", "--out", tmp_path], "cubic")
    _bad([tmp_path, *FACTORS, "--response", "angle", "--out", tmp_path / "o"], "directory")
    constant = tmp_path / "c.csv"
    constant.write_text("a,b,y\n1,0,3\n2,0,4\n3,0,6\n1,0,3.5\n")
    _bad([constant, "--factor", "a:1:3", "--factor", "b:0:1", "--response", "y", "--out", tmp_path],
         str(constant), "column 'b'", "does not vary")
    flat = tmp_path / "f.csv"
    flat.write_text("a,y\n1,3\n2,3\n3,3\n")
    _bad([flat, "--factor", "a:1:3", "--response", "y", "--out", tmp_path],
         str(flat), "column 'y'", "response does not vary")


def test_debug_shows_the_traceback(table, tmp_path):
    result = _fit([table, "--factor", "x:1", "--response", "angle", "--out", tmp_path, "--debug"])
    assert result.exit_code != 0 and result.exception is not None
    assert type(result.exception).__name__ == "TableError"


def test_runs_outside_the_ranges_are_fitted_with_a_warning(table, tmp_path):
    result = _fit([table, "--factor", "restitution:0.45:0.55", *FACTORS[1:], "--response", "angle",
                   "--model", "linear", "--out", tmp_path])
    assert result.exit_code == 0, result.output
    warnings = json.loads((tmp_path / "fit.json").read_text())["warnings"]
    expected = (f"{table}, column 'restitution': 8 of 17 runs lie outside --factor restitution:0.45:0.55 "
                "(data 0.4..0.6; lines 2, 3, 4, 5, 6, 7, 8, 9)")   # runs 1-8 of Table 5
    assert any(w.startswith(expected) for w in warnings), warnings
    assert f"warning: {expected}" in result.stderr           # said on stderr, not an error
