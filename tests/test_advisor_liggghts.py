"""The advisor's promise on the real binary (slow tier): a heap at a hidden truth, its
advice, the first candidate measured at the same truth (the mean of 5 seeds), and the two
solved jointly in the same folder, as `bench/advisor.py` does for five truths."""

import importlib.util
from pathlib import Path

import pytest

pytestmark = [pytest.mark.liggghts, pytest.mark.slow]

_spec = importlib.util.spec_from_file_location("advisor", Path(__file__).parents[1] / "bench" / "advisor.py")
advisor = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(advisor)


def test_the_advised_measurement_narrows_what_it_promised(tmp_path):
    rows = {r["parameter"]: r for r in advisor.one_truth(tmp_path, 1, advisor.TRUTHS[1])}
    assert all(r["alone_in"] and r["joint_in"] for r in rows.values()), rows
    pinned = [r for r in rows.values() if r["predicted"] < 0.5 * r["width_before"]]
    assert pinned, rows                                  # the first candidate promises to pin something
    for r in pinned:                                     # and does, about as far as it said
        assert r["achieved"] < 0.5 * r["width_before"] and r["as_predicted"], r
    check = (tmp_path / "levels" / "truth1" / "calibration.json").read_text()
    assert '"advice_check"' in check
