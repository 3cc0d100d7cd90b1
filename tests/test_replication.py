"""`dem-calib replicate`: the reference study's published values beside dem-calib's outputs.

The outputs are small folders written by hand (a calibration.json with known values,
result.json of `simulate` runs), so every difference is known; the ANOVA rows are checked
against an independent statsmodels OLS of the shipped Table 5; outputs not given leave
empty values with their source named; bad study files exit 2 with file, line and field.
"""

import json
import math
from itertools import combinations
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import statsmodels.api as sm
from click.testing import CliRunner
from scipy import stats

from dem_calib.cli import main
from dem_calib.manifest import write_manifest
from dem_calib.report.replication import fit_tables, load_outputs, replication_table
from dem_calib.study import load_study

STUDY = Path(__file__).parents[1] / "campaigns" / "fang2025-study.yaml"
TABLE5 = STUDY.parent / "data" / "fang2025-table5.csv"


def _calibration(folder: Path, campaign: str, parameters: dict, fixed: dict, verification: list) -> Path:
    folder.mkdir(parents=True)
    (folder / "calibration.json").write_text(json.dumps(
        {"campaign": campaign, "parameters": parameters, "fixed": fixed, "verification": verification}))
    write_manifest(folder, [folder / "calibration.json"])
    return folder


def _check(test, response, measured, simulated):
    error = float(np.mean(simulated)) - measured
    return {"test": test, "response": response, "conditions": {}, "measured": measured,
            "simulated_mean": float(np.mean(simulated)), "simulated_std": float(np.std(simulated, ddof=1)),
            "n": len(simulated), "error": error, "error_percent": 100 * error / measured}


def _result(folder: Path, test: str, status: str, **responses) -> Path:
    folder.mkdir(parents=True)
    (folder / "result.json").write_text(json.dumps({"test": test, "status": status, "responses": responses}))
    write_manifest(folder, [folder / "result.json"])
    return folder


@pytest.fixture()
def outputs(tmp_path):
    """fang2025-soil calibrated in LIGGGHTS' convention (soil-steel held fixed), two picking
    seeds and a failed one; no film, peel or soil-steel-wall output."""
    soil = _calibration(
        tmp_path / "soil", "fang2025-soil",
        {"soil-soil.restitution": {"value": 0.6, "convention": None},
         "soil-soil.static_friction": {"value": 0.8, "convention": None},
         "soil-soil.rolling_friction": {"value": 0.5, "convention": "liggghts", "value_liggghts": 0.5}},
        {"soil-steel": {"restitution": 0.4, "static_friction": 0.49, "rolling_friction": 0.17, "cohesion": 0.0}},
        [_check("funnel", "height_angle", 43.6, [40.0, 42.0, 41.0])])
    picks = [_result(tmp_path / f"pick{i}", "picking", "done", torque_mean=t, tooth_torque_root_mean=t / 20,
                     pick_rate=r)
             for i, (t, r) in enumerate([(120.0, 1.0), (130.0, 0.875)])]
    failed = _result(tmp_path / "pick-failed", "picking", "failed", torque_mean=1e6, pick_rate=0.0)
    return [soil, *picks, failed]


@pytest.fixture()
def table(outputs):
    study = load_study(STUDY)
    return replication_table(study, load_outputs(outputs), fit_tables(study, STUDY)).set_index("quantity")


def test_calibrated_values_beside_the_study_in_its_rolling_friction_convention(table):
    e = table.loc["soil-soil restitution"]
    assert e.dem_calib == 0.6 and e.difference == pytest.approx(0.08)
    assert e.difference_percent == pytest.approx(100 * 0.08 / 0.52)
    assert "calibrated" in e.source and "fang2025-soil" in e.source
    # LIGGGHTS 0.5 for two equal spheres is EDEM's 0.25, the study's convention
    r = table.loc["soil-soil rolling friction (EDEM convention)"]
    assert (r.dem_calib, r.dem_calib_liggghts) == (0.25, 0.5)
    assert r.difference_percent == pytest.approx(100 * (0.25 - 0.22) / 0.22)
    # a wall contact held fixed: the same in both conventions
    w = table.loc["soil-steel rolling friction"]
    assert (w.dem_calib, w.dem_calib_liggghts) == (0.17, 0.17) and "held fixed" in w.source
    assert math.isnan(table.loc["soil-steel static friction"].dem_calib_liggghts)


def test_verified_angles_and_errors(table):
    assert table.loc["soil angle of repose, measured (funnel)"].dem_calib == 43.6
    called = table.loc["soil angle of repose called 'experiment' (abstract, Section 3.2)"]
    assert called.difference == pytest.approx(43.6 - 42.42)
    sim = table.loc["soil angle of repose, simulated at the calibrated point"]
    assert sim.dem_calib == pytest.approx(41.0) and "n=3" in sim.source and "sd 1" in sim.source
    err = table.loc["soil angle error, simulation vs experiment"]
    assert err.dem_calib == pytest.approx(100 * 2.6 / 43.6)


def test_simulated_responses_pool_the_finished_runs_of_one_test(table):
    # the study's 5-6 N m on a tooth beside one tooth's torque about its root; the wheel's apart
    torque = table.loc["picking torque, one tooth about its root, simulated"]
    assert torque.dem_calib == pytest.approx(6.25) and "mean of 2 run(s)" in torque.source
    assert torque.printed == "5-6" and torque.study == 5.5
    # the mean's 95 % interval of 2 runs (6.0, 6.5): t(0.975, 1) = 12.71 times sd / sqrt(2)
    half = 12.706 * 0.35355 / 2 ** 0.5
    assert f"95 % interval {6.25 - half:.3g} to {6.25 + half:.3g}" in torque.source
    wheel = table.loc["picking torque, whole wheel about its axle, simulated"]
    assert wheel.dem_calib == pytest.approx(125.0) and math.isnan(wheel.study)
    assert table.loc["pick rate, experiment"].difference == pytest.approx(0.9375 - 0.92)


def test_outputs_not_given_leave_empty_values_and_name_their_source(table):
    for quantity, source in [
            ("film-film restitution", "fang2025-film: calibration.json film-film.restitution (fang2025-film not run yet)"),
            ("film peel force, experiment", "peel: result.json peel_force (peel not run yet)"),
            ("soil-steel slip angle, simulated at the calibrated point",     # given, but without it
             "fang2025-soil or soil-steel-wall: calibration.json verification slip.slip_angle "
             "(not in fang2025-soil; soil-steel-wall not run yet)")]:
        row = table.loc[quantity]
        assert math.isnan(row.dem_calib) and math.isnan(row.difference), quantity
        assert row.source == source
    row = table.loc["soil-film static friction"]     # the wall campaigns' rows name their outputs
    assert math.isnan(row.dem_calib) and row.source == ("soil-film-wall: calibration.json "
                                                        "soil-film.static_friction (soil-film-wall not run yet)")


def _terms(coded: pd.DataFrame) -> pd.DataFrame:
    """Columns of the full quadratic in coded A, B, C, with a constant."""
    cols = {**{k: coded[k] for k in "ABC"}, **{a + b: coded[a] * coded[b] for a, b in combinations("ABC", 2)},
            **{f"{k}^2": coded[k] ** 2 for k in "ABC"}}
    return sm.add_constant(pd.DataFrame(cols), has_constant="add")


def _ols(coded: pd.DataFrame, y: np.ndarray, drop=None):
    """Statsmodels OLS of the full quadratic, without the term `drop`."""
    x = _terms(coded)
    return sm.OLS(y, x.drop(columns=[drop]) if drop else x).fit()


def test_table_6_rows_equal_an_independent_ols_of_the_shipped_table_5(table):
    data = pd.read_csv(TABLE5)
    y = data.angle_deg.to_numpy()
    full = _ols(data, y)
    mse = full.ssr / full.df_resid
    for term in ["A", "B", "C", "AB", "AC", "BC", "A^2", "B^2", "C^2"]:
        ss = _ols(data, y, drop=term).ssr - full.ssr                   # partial (type III) SS
        assert table.loc[f"Table 6 {term} sum_sq"].dem_calib == pytest.approx(ss, rel=1e-9), term
        assert table.loc[f"Table 6 {term} F"].dem_calib == pytest.approx(ss / mse, rel=1e-9), term
        assert table.loc[f"Table 6 {term} p"].dem_calib == pytest.approx(stats.f.sf(ss / mse, 1, 7), rel=1e-9)
    model = table.loc["Table 6 Model p"]
    assert model.dem_calib == pytest.approx(full.f_pvalue, rel=1e-9)
    assert model.study == 0.0001 and model.printed == "<0.0001"
    assert table.loc["Table 6 Cor total sum_sq"].dem_calib == pytest.approx(full.centered_tss)
    assert table.loc["Table 6 Residual sum_sq"].dem_calib == pytest.approx(full.ssr)
    assert table.loc["Table 6 Residual df"].dem_calib == full.df_resid == 7
    assert table.loc["Table 6 Pure error sum_sq"].dem_calib == 0.0          # five identical 44.71
    assert math.isnan(table.loc["Table 6 Lack of fit F"].dem_calib)
    assert table.loc["Table 5 quadratic R2"].dem_calib == pytest.approx(full.rsquared)
    h = full.get_influence().hat_matrix_diag
    press = np.sum((full.resid / (1 - h)) ** 2)
    assert table.loc["Table 5 quadratic predicted R2"].dem_calib == pytest.approx(1 - press / full.centered_tss)
    coded = pd.DataFrame({"A": [0.2], "B": [-0.2], "C": [(0.22 - 0.26) / 0.06]})   # Table 4 levels
    optimum = table.loc["soil angle by Table 5's quadratic at the study's optimum"]
    assert optimum.dem_calib == pytest.approx(float(full.predict(_terms(coded))[0]))


def test_shipped_table_5_holds_table_4_levels_of_its_coded_runs():
    data = pd.read_csv(TABLE5)
    for coded, actual, levels in [("A", "restitution", (0.4, 0.5, 0.6)), ("B", "static_friction", (0.7, 0.75, 0.8)),
                                  ("C", "rolling_friction", (0.2, 0.26, 0.32))]:
        assert np.allclose(data[actual], np.asarray(levels)[data[coded] + 1]), actual


def test_every_printed_anova_cell_is_a_row(table):
    study = load_study(STUDY)
    cells = sum(len(c) for a in study.anova for c in a.terms.values())
    assert len(table) == len(study.replication) + len(study.validation) + cells
    b2 = table.loc["Table 3 B^2 F"]
    assert b2.printed == "blank" and math.isnan(b2.study) and b2.dem_calib > 0


# ---- the command ------------------------------------------------------------------------

def _replicate(*args):
    return CliRunner().invoke(main, ["replicate", *map(str, args)])


def test_command_writes_the_csv_and_the_pdf(outputs, tmp_path):
    film = _result(tmp_path / "p", "peel", "done", peel_force=0.03)
    result = _replicate(STUDY, *outputs, f"peel={film}", "--out", tmp_path / "rep")
    assert result.exit_code == 0, result.output
    written = pd.read_csv(tmp_path / "rep" / "replication.csv").set_index("quantity")
    assert written.loc["film peel force, simulated"].dem_calib == pytest.approx(0.03)
    assert written.loc["soil-soil restitution"].difference == pytest.approx(0.08)
    assert (tmp_path / "rep" / "replication.pdf").read_bytes().startswith(b"%PDF")
    assert ("outputs not given (their values are empty): fang2025-film, film-steel-wall, picking_100rpm, "
            "picking_d2p5mm, picking_elastic, picking_one_row, picking_shallow, picking_sheets, "
            "picking_sheets_shallow, soil-film-wall, soil-steel-wall\n") in result.output


STUDY_ROWS = """study: test
rolling_friction_convention: edem
tables:
  t5: {file: t5.csv, response: angle_deg, factors: {restitution: [0.4, 0.6], static_friction: [0.7, 0.8], rolling_friction: [0.2, 0.32]}}
replication:
  - quantity: q
    section: "1"
    study: 1.0
    source: SOURCE
"""


def _study(tmp_path, source: str, table: bool = True) -> Path:
    if table:
        (tmp_path / "t5.csv").write_text(TABLE5.read_text())
    path = tmp_path / "study.yaml"
    path.write_text(STUDY_ROWS.replace("SOURCE", source))
    return path


@pytest.mark.parametrize("source, table, line, message", [
    ("{kind: parameter, output: x, name: soil.bogus}", True, 9, "replication.0.source.parameter.name: String should match"),
    ("{kind: fit, table: t9, term: A, column: p}", True, 9, "replication.0.source: table 't9' is not one of ['t5']"),
    ("{kind: fit, table: t5, term: D, column: p}", True, 9, "replication.0.source: term 'D' is not one of"),
    ("{kind: fit, table: t5, statistic: r2, term: A, column: p}", True, 9, "give exactly one of"),
    ("{kind: guess}", True, 9, "replication.0.source"),
    ("{kind: fit, table: t5, statistic: r2}", False, 4, "tables.t5.file: no such file"),
])
def test_bad_study_file_exits_2_with_file_line_and_field(tmp_path, source, table, line, message):
    path = _study(tmp_path, source, table)
    result = _replicate(path, "--out", tmp_path / "rep")
    assert result.exit_code == 2, result.output
    assert f"{path}:{line}: " in result.output and message in result.output
    assert "Traceback" not in result.output and not (tmp_path / "rep").exists()


def test_missing_study_and_bad_output_folders_exit_2(tmp_path, outputs):
    result = _replicate(tmp_path / "none.yaml", "--out", tmp_path / "rep")
    assert result.exit_code == 2 and "cannot read study file" in result.output
    result = _replicate(STUDY, tmp_path / "nowhere", "--out", tmp_path / "rep")
    assert result.exit_code == 2 and "nowhere: OUT_DIR: no such folder" in result.output
    (tmp_path / "empty").mkdir()
    result = _replicate(STUDY, tmp_path / "empty", "--out", tmp_path / "rep")
    assert result.exit_code == 2 and "not a dem-calib output folder" in result.output
    twice = _calibration(tmp_path / "soil2", "fang2025-soil", {}, {}, [])
    result = _replicate(STUDY, outputs[0], twice, "--out", tmp_path / "rep")
    assert result.exit_code == 2 and "a second output of campaign 'fang2025-soil'" in result.output
    assert "Traceback" not in result.output


def test_a_run_table_without_its_response_column_exits_2(tmp_path):
    path = _study(tmp_path, "{kind: fit, table: t5, statistic: r2}")
    path.write_text(path.read_text().replace("response: angle_deg", "response: angle"))
    result = _replicate(path, "--out", tmp_path / "rep")
    assert result.exit_code == 2 and "t5.csv:1: angle: no such column" in result.output
