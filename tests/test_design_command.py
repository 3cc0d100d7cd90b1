"""`dem-calib design`: the first design stage's matrix in the campaign's factor space."""

import numpy as np
import pandas as pd
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main

SCREENING = CAMPAIGN.replace(
    "  - {kind: box_behnken, centre_points: 1}\n",
    "  - {kind: plackett_burman, replicates: 2}\n  - {kind: steepest_ascent}\n  - {kind: box_behnken, centre_points: 1}\n")


def _design(tmp_path, text):
    path = write_campaign(tmp_path, text)
    result = CliRunner().invoke(main, ["design", str(path), "--out", str(tmp_path / "out")])
    return result


def test_box_behnken_matrix_coded_and_actual(tmp_path):
    result = _design(tmp_path, CAMPAIGN)
    assert result.exit_code == 0, result.output
    table = pd.read_csv(tmp_path / "out" / "design_1-box_behnken.csv")
    # 3 factors: 12 edge midpoints + 1 centre point
    assert len(table) == 13
    assert sorted(table.std_order) == list(range(1, 14)) and sorted(table.run_order) == list(range(1, 14))
    coded = table[[f"soil-soil.{p}_coded" for p in ("restitution", "static_friction", "rolling_friction")]].to_numpy()
    assert ((np.abs(coded) > 0).sum(axis=1) == 2).sum() == 12          # edges: two factors off centre
    assert (np.abs(coded).sum(axis=1) == 0).sum() == 1
    # actual = centre + coded * half range, with the campaign's ranges
    for name, lo, hi in [("restitution", 0.4, 0.6), ("static_friction", 0.5, 1.0), ("rolling_friction", 0.2, 0.9)]:
        col = f"soil-soil.{name}"
        np.testing.assert_allclose(table[col], (lo + hi) / 2 + table[f"{col}_coded"] * (hi - lo) / 2)
    assert "1-box_behnken: Box-Behnken, 13 points" in result.output
    assert "2-verify: its design depends on the results of the stages before it (1-box_behnken)" in result.output


def test_screening_first_later_stages_depend_on_it(tmp_path):
    result = _design(tmp_path, SCREENING)
    assert result.exit_code == 0, result.output
    table = pd.read_csv(tmp_path / "out" / "design_1-plackett_burman.csv")
    assert len(table) == 24 and set(table.replicate) == {0, 1}         # 12 runs x 2 seed replicates
    coded = table[table.replicate == 0].filter(like="_coded").to_numpy()
    assert set(np.unique(coded)) == {-1.0, 1.0}
    np.testing.assert_allclose(coded.T @ coded, 12 * np.eye(3))          # orthogonal columns
    assert not (tmp_path / "out" / "design_2-steepest_ascent.csv").exists()
    for stage in ("2-steepest_ascent", "3-box_behnken", "4-verify"):
        assert f"{stage}: its design depends on the results" in result.output


def test_bad_campaign_exits_2(tmp_path):
    result = _design(tmp_path, CAMPAIGN.replace("low: 0.4, high: 0.6", "low: 0.6, high: 0.4"))
    assert result.exit_code == 2 and "Traceback" not in result.output


def test_the_design_reads_as_typed_and_fits_a_terminal(tmp_path):
    """The written and printed numbers are the values meant (0.2, not 0.19999999999999996),
    and no printed line but a path is wider than 100 characters (factors named by letter)."""
    result = _design(tmp_path, CAMPAIGN.replace("{low: 0.2, high: 0.9}", "{low: 0.1, high: 0.3}"))
    assert result.exit_code == 0, result.output
    text = (tmp_path / "out" / "design_1-box_behnken.csv").read_text()
    assert "0.2," in text and "9999" not in text and "0000001" not in text
    lines = [x for x in result.output.splitlines() if str(tmp_path) not in x]   # a path is not wrapped
    assert max(map(len, lines)) <= 100, result.output
    assert "C = soil-soil.rolling_friction" in result.output
