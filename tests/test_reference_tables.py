"""Reproduce the reference study's ANOVA tables from its own run tables.

Fang et al. 2025, Agronomy 15, 955 (the reference study of this project):
Table 3 from Table 2 (film: A = restitution 0.2/0.4/0.6, B = rolling friction 0.4/0.6/0.8,
11 runs) and Table 6 from Table 5 (soil: Box-Behnken, 3 factors, 17 runs, coded). Where the
paper is consistent the tests compare term by term; where a published number does not
follow from the published data, the test asserts what the tool computes and warns instead.

Discrepancies found (published -> computed from the published run table):

Table 3 (film) vs Table 2
 1. B sum of squares: 45.64 -> 145.636 (a leading "1" lost). All other sums of squares
    agree to the printed digits: A 10.437, AB 10.729, A^2 15.051, B^2 36.666,
    Model 191.727, Pure error 0.7792, Cor total 192.506.
 2. F column: the only error term is pure error (0.7792 / 5 df = 0.15584; lack of fit has
    0 df), giving F Model 246.06, A 66.98, B 934.56, AB 68.85, A^2 96.58, B^2 235.29;
    printed 40.55, 29.57, 155.90, 108.66, 24.07 and blank. The printed F values share no
    denominator: SS/df/F = 0.9457 (Model; numerically Table 6's residual SS), 0.3531 (A),
    0.2928 (B; 0.9342 with SS 145.64), 0.0987 (AB), 0.6253 (A^2).
 3. p column follows from the data, not from the printed F: computed A 0.00044, AB 0.00042,
    A^2 0.00019, B, B^2 and Model < 0.0001 match the printed 0.0004, 0.0004, 0.0002,
    <0.0001. The printed F with (1, 5) df would give A 0.0029, AB 0.00014, A^2 0.0045, and
    Model (5, 5 df) 0.00048 (not "< 0.0001").
 4. B^2 row has no F value.
 5. Design: the 11 runs are not a standard two-factor design. A face-centred CCD with
    3 centre points (11 runs) is (+-1,+-1), (+-1,0), (0,+-1), (0,0)x3; Table 2 has
    (-1,-1), (-1,+1), (+1,-1), (0,+1)x2, (+1,0)x2, (0,0)x4 and lacks (+1,+1), (-1,0),
    (0,-1). The printed df (Model 5, Pure error 5, Cor total 10) agree with this runs
    table (the standard design would give pure error 2, lack of fit 3 df). Its 6 distinct
    points equal the 6 quadratic coefficients: lack of fit has 0 df (hence no Residual or
    Lack of fit row), runs 1, 2 and 9 have leverage 1, predicted R2 is undefined, and the
    quadratic form is untested; the fitted surface peaks over the box at 53.7 deg at
    (+1,+1), a corner with no run.
 6. Significance marks: A and AB both p = 0.0004 but marked "*" and "**"; A^2
    (p = 0.0002) unmarked.

Table 6 (soil) vs Table 5
 7. Cor total: 63.34 (16 df) -> 80.758. It depends only on the 17 responses, so no
    reordering of runs reconciles it: Table 6 was not computed from Table 5's responses.
 8. Pure error: 0.3955 (4 df) -> exactly 0 (runs 13-17 are all 44.71: identical
    replicates). Lack of fit: 0.5502 (3 df), F 1.85, p 0.2779 -> 11.740 (3 df), F and p
    undefined (zero pure error); the tool warns that replicates must differ by seed.
 9. Residual: 0.9457 (7 df) -> 11.740. Model: 62.39 (9 df), F 51.31, p < 0.0001 ->
    69.018, F 4.57, p 0.0288.
10. Term sums of squares: A 3.29 -> 0.0946, B 45.03 -> 6.160, C 7.24 -> 11.544,
    AB 1.16 -> 0.3306, AC 0.1296 -> 0.7396, BC 0.3422 -> 16.687, A^2 4.51 -> 4.709,
    B^2 0.3492 -> 13.794, C^2 0.0831 -> 11.638. p values: A 0.0017 -> 0.819,
    B < 0.0001 -> 0.097, C 0.0002 -> 0.034, AB 0.0222 -> 0.670, AC 0.3600 -> 0.528,
    BC 0.1555 -> 0.016, A^2 0.0007 -> 0.138, B^2 0.1519 -> 0.024, C^2 0.4586 -> 0.034.
11. Table 6 is internally consistent (Model + Residual = Cor total, Lack of fit + Pure
    error = Residual, every F = MS / (0.9457 / 7) and every p from its F and df, to
    rounding): it analyses some other 17 responses with non-identical centre runs.
    Only the df (terms 1, Model 9, Residual 7, Lack of fit 3, Pure error 4, Cor total
    16) follow from Table 5.
12. Text claims "all three factors were significant" and "more than 99%": from Table 5
    A (p 0.82) and B (p 0.097) are not significant at 0.05, R2 = 0.855, adjusted
    R2 = 0.668, predicted R2 = -1.33; Table 6's own R2 is 62.39 / 63.34 = 0.985
    (adjusted 0.966).
13. Significance marks: A (p 0.0017) and C (p 0.0002) "*", B (< 0.0001) "**", AB
    (p 0.0222) and A^2 (p 0.0007) unmarked.
14. Optimum: Table 5's quadratic predicts 43.59 deg at A = 0.52, B = 0.74, C = 0.22
    (coded 0.2, -0.2, -0.667), the 43.6 deg the text reports as simulated, not the
    measured 42.42 deg; "2.7% error" is (43.6 - 42.42) / 42.42 = 2.78%. 42.42 deg is
    reachable in the box (model range 35.81-44.93 deg) on a 2-D solution set along which
    every factor spans its whole range: one angle identifies none of the three.

Text, film (Section 3.1)
15. The mean measured stacking angle (ten repeats) is given as 43 deg, then the check as
    "simulation: 43 deg, and experiment: 43.7 deg"; Table 2's quadratic predicts
    43.54 deg at the calibrated A = 0.4, B = 0.57.
"""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from dem_calib.analysis import fit_response_surface, solve_target
from dem_calib.doe import box_behnken, central_composite, to_coded

DATA = Path(__file__).parents[1] / "campaigns" / "data"
# Table 2: restitution, rolling friction, stacking angle (campaigns/data/fang2025-table2.csv).
TABLE2 = pd.read_csv(DATA / "fang2025-table2.csv")[["restitution", "rolling_friction", "angle_deg"]].to_numpy()
# Table 3: term -> (sum of squares, df, F, p as printed; None = blank, 0.0001 = "<0.0001").
TABLE3 = {
    "Model": (191.73, 5, 40.55, 0.0001), "A": (10.44, 1, 29.57, 0.0004),
    "B": (45.64, 1, 155.90, 0.0001), "AB": (10.73, 1, 108.66, 0.0004),
    "A^2": (15.05, 1, 24.07, 0.0002), "B^2": (36.67, 1, None, 0.0001),
    "Pure error": (0.7792, 5, None, None), "Cor total": (192.51, 10, None, None)}
# Table 5: coded A (restitution), B (static friction), C (rolling friction), angle
# (campaigns/data/fang2025-table5.csv, which also holds Table 4's actual values).
TABLE5 = pd.read_csv(DATA / "fang2025-table5.csv")[["A", "B", "C", "angle_deg"]].to_numpy(dtype=float)
TABLE6 = {
    "Model": (62.39, 9, 51.31, 0.0001), "A": (3.29, 1, 24.35, 0.0017),
    "B": (45.03, 1, 333.29, 0.0001), "C": (7.24, 1, 53.58, 0.0002),
    "AB": (1.16, 1, 8.55, 0.0222), "AC": (0.1296, 1, 0.9592, 0.3600),
    "BC": (0.3422, 1, 2.53, 0.1555), "A^2": (4.51, 1, 33.42, 0.0007),
    "B^2": (0.3492, 1, 2.58, 0.1519), "C^2": (0.0831, 1, 0.6152, 0.4586),
    "Residual": (0.9457, 7, None, None), "Lack of fit": (0.5502, 3, 1.85, 0.2779),
    "Pure error": (0.3955, 4, None, None), "Cor total": (63.34, 16, None, None)}


def _printed(value):
    """Tolerance of half a unit in the last printed digit."""
    decimals = len(f"{value}".split(".")[1]) if "." in f"{value}" else 0
    return pytest.approx(value, abs=0.5 * 10 ** -decimals + 1e-12)


@pytest.fixture(scope="module")
def film():
    coded = pd.DataFrame({"restitution": to_coded(TABLE2[:, 0], 0.2, 0.6),
                          "rolling_friction": to_coded(TABLE2[:, 1], 0.4, 0.8)}).round(12)
    return fit_response_surface(coded, TABLE2[:, 2])


@pytest.fixture(scope="module")
def soil():
    coded = pd.DataFrame(TABLE5[:, :3], columns=["restitution", "static_friction",
                                                 "rolling_friction"])
    return fit_response_surface(coded, TABLE5[:, 3])


def _rows(surface):
    return surface.anova.set_index("term")


# ---- Table 3 from Table 2 -------------------------------------------------------------

def test_film_sums_of_squares_and_df_agree_except_b(film):
    rows = _rows(film)
    for term, (ss, df, _, _) in TABLE3.items():
        assert rows.loc[term, "df"] == df, term
        if term != "B":
            assert rows.loc[term, "sum_sq"] == _printed(ss), term
    # Discrepancy 1: the printed 45.64 lost its leading digit.
    assert rows.loc["B", "sum_sq"] == pytest.approx(145.636, abs=5e-4)


def test_film_f_values_follow_from_pure_error_not_the_printed_column(film):
    rows = _rows(film)
    ms_pe = 0.779175 / 5
    assert rows.loc["Residual", "sum_sq"] == pytest.approx(rows.loc["Pure error", "sum_sq"])
    computed = {"Model": 246.06, "A": 66.98, "B": 934.56, "AB": 68.85, "A^2": 96.58, "B^2": 235.29}
    for term, f in computed.items():
        assert rows.loc[term, "F"] == pytest.approx(f, abs=0.01), term
        assert rows.loc[term, "F"] == pytest.approx(rows.loc[term, "mean_sq"] / ms_pe)
    # Discrepancy 2: the printed F values imply different error mean squares per row.
    implied = {t: TABLE3[t][0] / TABLE3[t][1] / TABLE3[t][2] for t in ["Model", "A", "B", "AB", "A^2"]}
    assert implied == pytest.approx({"Model": 0.9457, "A": 0.3531, "B": 0.2928, "AB": 0.0987,
                                     "A^2": 0.6253}, abs=1e-4)


def test_film_p_values_match_the_data_not_the_printed_f(film):
    rows = _rows(film)
    for term, (_, df, printed_f, printed_p) in TABLE3.items():
        if printed_p is None:
            continue
        p = rows.loc[term, "p"]
        if printed_p == 0.0001:  # printed "<0.0001"
            assert p < 0.0001, term
        else:
            assert round(p, 4) == printed_p, term
        # Discrepancy 3: p from the printed F disagrees with the printed p.
        if printed_f is not None and term != "B":
            assert round(stats.f.sf(printed_f, df, 5), 4) != printed_p, term


def test_film_design_is_saturated_on_six_points_not_a_standard_ccd(film):
    points = {tuple(r) for r in film.coded.to_numpy()}
    ccd = {tuple(r) for r in central_composite(2, 3, "face_centred")}
    assert len(points) == 6 and len(film.terms) + 1 == 6
    assert ccd - points == {(1.0, 1.0), (-1.0, 0.0), (0.0, -1.0)}
    assert points - ccd == set()
    rows = _rows(film)
    assert rows.loc["Lack of fit", "df"] == 0 and rows.loc["Pure error", "df"] == 5
    assert film.pred_r2 is None
    assert any("Runs 1, 2, 9 have leverage 1" in w for w in film.warnings)
    assert any("Predicted R2 is undefined" in w for w in film.warnings)
    assert film.predict([1, 1])[0] == pytest.approx(53.72, abs=0.01)  # extrapolated corner
    assert film.predict([0.0, -0.15])[0] == pytest.approx(43.54, abs=0.01)  # calibrated point


# ---- Table 6 from Table 5 -------------------------------------------------------------

def test_soil_design_is_the_box_behnken_with_five_centre_points(soil):
    assert sorted(map(tuple, soil.coded.to_numpy())) == sorted(map(tuple, box_behnken(3, 5)))


def test_soil_only_the_df_follow_from_table_5(soil):
    rows = _rows(soil)
    for term, (_, df, _, _) in TABLE6.items():
        assert rows.loc[term, "df"] == df, term
    # Discrepancy 7: the corrected total depends on the responses alone.
    assert rows.loc["Cor total", "sum_sq"] == pytest.approx(80.758, abs=5e-4)
    assert rows.loc["Cor total", "sum_sq"] != _printed(63.34)


def test_soil_identical_centre_runs_make_pure_error_zero(soil):
    rows = _rows(soil)
    # Discrepancy 8: Table 6 prints pure error 0.3955; five identical 44.71 give 0.
    assert rows.loc["Pure error", "sum_sq"] == 0.0
    assert np.isnan(rows.loc["Lack of fit", "F"]) and np.isnan(rows.loc["Lack of fit", "p"])
    assert rows.loc["Lack of fit", "sum_sq"] == pytest.approx(11.740, abs=5e-4)
    assert any("Pure error is zero" in w for w in soil.warnings)


def test_soil_computed_anova_differs_from_table_6(soil):
    rows = _rows(soil)
    computed = {"A": (0.0946, 0.819), "B": (6.160, 0.097), "C": (11.544, 0.034),
                "AB": (0.3306, 0.670), "AC": (0.7396, 0.528), "BC": (16.687, 0.016),
                "A^2": (4.709, 0.138), "B^2": (13.794, 0.024), "C^2": (11.638, 0.034),
                "Model": (69.018, 0.0288)}
    for term, (ss, p) in computed.items():
        assert rows.loc[term, "sum_sq"] == _printed(ss), term
        assert rows.loc[term, "p"] == _printed(p), term
        assert rows.loc[term, "sum_sq"] != _printed(TABLE6[term][0]), term
    assert rows.loc["Residual", "sum_sq"] == pytest.approx(11.740, abs=5e-4)
    assert rows.loc["Model", "F"] == pytest.approx(4.57, abs=0.005)
    # Discrepancy 12: neither "all three factors significant" nor "> 99%" holds.
    assert rows.loc["A", "p"] > 0.05 and rows.loc["B", "p"] > 0.05
    assert soil.r2 == pytest.approx(0.855, abs=5e-4)
    assert soil.adj_r2 == pytest.approx(0.668, abs=5e-4)
    assert soil.pred_r2 == pytest.approx(-1.33, abs=5e-3)


def test_table_6_is_internally_consistent():
    """Discrepancy 11: Table 6 is a coherent ANOVA, only not of Table 5's data."""
    ss = {t: v[0] for t, v in TABLE6.items()}
    assert ss["Model"] + ss["Residual"] == pytest.approx(ss["Cor total"], abs=0.01)
    assert ss["Lack of fit"] + ss["Pure error"] == pytest.approx(ss["Residual"], abs=1e-4)
    mse = ss["Residual"] / 7
    for term, (s, df, f, p) in TABLE6.items():
        if term in ("Residual", "Pure error", "Cor total"):
            continue
        error, error_df = (ss["Pure error"] / 4, 4) if term == "Lack of fit" else (mse, 7)
        assert s / df / error == pytest.approx(f, rel=0.01), term
        if p == 0.0001:  # printed "<0.0001"
            assert stats.f.sf(f, df, error_df) < 0.0001, term
        else:
            assert stats.f.sf(f, df, error_df) == pytest.approx(p, abs=1e-3), term
    assert ss["Model"] / ss["Cor total"] == pytest.approx(0.985, abs=5e-4)


def test_soil_target_and_published_optimum(soil):
    optimum = to_coded([0.52, 0.74, 0.22], [0.4, 0.7, 0.2], [0.6, 0.8, 0.32])
    assert np.allclose(optimum, [0.2, -0.2, -2 / 3])
    # Discrepancy 14: the model gives the reported simulated 43.6, not the measured 42.42.
    assert soil.predict(optimum)[0] == pytest.approx(43.59, abs=0.005)
    assert (43.6 - 42.42) / 42.42 == pytest.approx(0.0278, abs=5e-5)
    sol = solve_target(soil, 42.42)
    assert sol.reachable and sol.box_range == pytest.approx((35.81, 44.93), abs=0.005)
    assert sol.unidentified == ["restitution", "static_friction", "rolling_friction"]
    assert np.allclose(soil.predict(sol.samples), 42.42, atol=1e-4)
