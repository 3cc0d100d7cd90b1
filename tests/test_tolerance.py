"""A tolerance is in the units of the reading it judges (issue 25): a measurement's own
before the stage's, never under the measurement's std, and printed with its unit. The
refusal of one absolute tolerance over readings in two units is in test_input_slips."""

import pytest

from dem_calib.measurements import Measurement
from dem_calib.numbers import fmt_difference
from dem_calib.stages.verify import VerifyStage
from dem_calib.stages.common import target_tolerance

ONE_DEGREE = VerifyStage(kind="verify", tolerance=1.0)
NONE_STATED = VerifyStage(kind="verify")


def landing(**kw):
    """The drop's landing distance, 12.3 mm (the reading issue 25 judged at 1.0 m)."""
    return Measurement(test="drop", response="landing_distance", value=0.0123, **kw)


@pytest.mark.parametrize("m, stage, expected", [
    (landing(std=1e-4, tolerance=2e-4), ONE_DEGREE, 2e-4),          # its own, not the stage's 1.0
    (landing(std=1e-5, tolerance_percent=5), ONE_DEGREE, 0.000615),  # its own percent of 12.3 mm
    (landing(std=5e-4, tolerance=2e-4), ONE_DEGREE, 5e-4),           # never under its std
    (Measurement(test="lift", response="height_angle", value=22.08, std=0.5), ONE_DEGREE, 1.0),
    (landing(std=3e-4), NONE_STATED, 3e-4),                          # nothing stated: its std
    (landing(), NONE_STATED, 0.000123),                              # nor a std: 1 % of its value
    (landing(std=1e-5), VerifyStage(kind="verify", tolerance_percent=3), 0.000369),
])
def test_the_tolerance_of_a_reading_is_in_its_units(m, stage, expected):
    assert target_tolerance(m, stage) == pytest.approx(expected)


def test_a_tolerance_prints_with_its_unit():
    assert fmt_difference(0.0005, "m", True) == "0.00050 m"
    assert fmt_difference(1.0, "deg", True) == "1.0 deg"
    assert fmt_difference(8.0, "kg/m3", True) == "8.0 kg/m3"
    assert fmt_difference(0.05, "1", True) == "0.050"
    assert fmt_difference(0.0005, "m") == "0.00050"


def test_met_rests_on_findings_each_said_in_a_sentence():
    """The verified heap beside a checked landing distance 16 % short (issue 25's miss, said
    as a miss, not met) and a rolling friction on its range's low bound (said, not a miss)."""
    from dem_calib.report.closing import met_findings
    from dem_calib.space import on_bound
    from dem_calib.stages.verify import findings
    assert (on_bound(1.0), on_bound(-1.0), on_bound(0.99), on_bound(None)) == ("high", "low", None, None)
    checks = [{"test": "lift", "response": "height_angle", "target": True, "held_out": False, "met": True},
              {"test": "drop", "response": "landing_distance", "target": False, "held_out": False, "met": False,
               "simulated_mean": 0.0103, "simulated_std": 0.0002, "n": 3, "measured": 0.0123, "tolerance": 0.0002,
               "unit": "m"},
              {"test": "drop", "response": "flight_time", "target": False, "held_out": True, "met": False}]
    params = {"soil-soil.rolling_friction": {"value": 0.05, "on_bound": "low", "screened_out": False},
              "soil-soil.restitution": {"value": 0.5, "on_bound": None, "screened_out": False},
              "soil-steel.static_friction": {"value": 0.9, "on_bound": "high", "screened_out": True}}
    found = findings(checks, params, {})
    assert found == [{"finding": "missed", "test": "drop", "response": "landing_distance", "target": False},
                     {"finding": "on_bound", "parameter": "soil-soil.rolling_friction", "bound": "low", "value": 0.05}]
    (miss_breaks, miss), (bound_breaks, bound) = met_findings(None, {"verification": checks, "findings": found})
    assert miss_breaks and not bound_breaks
    assert miss == ("drop.landing_distance (checked reading) not met: simulated 0.01030 +- 0.00020 m (n=3) "
                    "against 0.0123 m measured, outside its tolerance of 0.00020 m")
    assert bound.startswith("soil-soil.rolling_friction is on the low bound of its range (0.05")
    assert "interval is cut by it" in bound
    why = "reachable alone, so the other targets pull the point away (the surfaces disagree)"
    (unreachable,) = findings(checks[:1], {}, {"lift.height_angle": why})
    assert unreachable == {"finding": "unreachable", "target": "lift.height_angle", "reason": why}
    ((breaks, said),) = met_findings(None, {"verification": checks[:1], "findings": [unreachable]})
    assert breaks and said.startswith(f"lift.height_angle cannot be met on the surfaces inside the parameter ranges: {why}")
