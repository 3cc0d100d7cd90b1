"""Each bench test estimates before any run whether its geometry can give its readings
(issue 30, item 3), and `validate` warns with the numbers at the setting's line. Fast:
nothing is launched."""

import math

import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.benchtests import REGISTRY
from dem_calib.benchtests.geometry import MIN_HEAP_DIAMETERS, POURED_PACKING, heap_estimate
from dem_calib.cli import main
from dem_calib.campaign.loading import check_campaign
from dem_calib.campaign.schema import Material

SOIL = Material(density=1610, poisson=0.36, shear_modulus=1.0e6, radius=0.001)
GRAIN = 4.0 / 3.0 * math.pi * 0.001 ** 3


def warnings(name, **settings):
    test = REGISTRY[name]
    return test.geometry_warnings(test.Settings.model_validate({"template": name, "material": "soil"} | settings),
                                  SOIL)


def only(found, field):
    assert [f for f, _ in found] == [field], found
    return found[0][1]


def test_the_issue_funnel_on_a_20_mm_plate_is_a_layer_three_grains_high():
    """1,500 grains on a 20 mm plate (10 mm radius): the plate's cone at 30 degrees,
    R tan 30 = 5.77 mm, is 2.9 grain diameters high; the plate holds 87 of the grains."""
    height = 0.010 * math.tan(math.radians(30)) / 0.002
    assert height == pytest.approx(2.89, abs=0.01)
    msg = only(warnings("funnel", plate_radius=0.010, n_particles=1500), "plate_radius")
    assert "stands at most 2.9 grain diameters high at a 30-degree angle of repose" in msg
    assert "the plate's cone holds 87 of the 1500 grains" in msg
    # the remedy: R tan 30 = 5 d gives 17.3 mm, and its 45-degree cone holds 779 grains
    assert "plate radius of at least 17.3 mm, with at least 779 grains" in msg


def test_the_test_campaign_funnel_clears_the_height_by_little():
    """tests/campaign_text.py's 1,500 grains on a 20 mm-radius plate overfill the plate's
    30-degree cone (693 grains): the heap is 5.8 grain diameters high, over the 5; and
    they fill its 45-degree cone (1,200), so the heap reaches the edge. No warning."""
    bulk = 1500 * GRAIN / POURED_PACKING
    low = heap_estimate(bulk, 30.0, 0.020, GRAIN, POURED_PACKING)
    assert low.full and low.capacity == pytest.approx(693, abs=1)
    assert low.height / 0.002 == pytest.approx(5.77, abs=0.01) and low.height / 0.002 > MIN_HEAP_DIAMETERS
    assert heap_estimate(bulk, 45.0, 0.020, GRAIN, POURED_PACKING).capacity == pytest.approx(1200, abs=1)
    assert warnings("funnel", plate_radius=0.020, n_particles=1500) == []


def test_too_few_grains_for_a_funnel_heap():
    """300 grains: a free cone V = pi h^3 / (3 tan^2 30) of 2.09e-6 m3 is 8.7 mm high."""
    h = (3.0 * 300 * GRAIN / POURED_PACKING * math.tan(math.radians(30)) ** 2 / math.pi) ** (1 / 3)
    assert h / 0.002 == pytest.approx(4.37, abs=0.01)
    msg = only(warnings("funnel", n_particles=300), "n_particles")
    assert "make a heap about 4.4 grain diameters high" in msg and "pour at least 450 grains" in msg


def test_a_free_funnel_heap_is_no_warning():
    """2,000 grains on the 30 mm plate stop short of its edge at 45 degrees: a free heap,
    read as one (the advisor proposes larger plates on purpose)."""
    assert warnings("funnel", n_particles=2000) == []


def test_a_funnel_outlet_that_may_jam():
    msg = only(warnings("funnel", outlet_radius=0.005), "outlet_radius")
    assert "10 mm outlet is 5.0 grain diameters wide" in msg and "at least 6 mm" in msg


def test_cylinder_lift_column_and_heap():
    found = dict(warnings("cylinder_lift", n_particles=200))
    # 200 grains at 0.55 in a 10 mm tube: 4.85 mm high, 0.48 of its radius; their cone: 3.9 d
    assert "a column 4.85 mm high in the 10 mm-radius tube, 0.48 of its radius" in found["cylinder_radius"]
    assert "a heap about 3.9 grain diameters high" in found["n_particles"]
    msg = only(warnings("cylinder_lift", plate_radius=0.03), "plate_radius")
    assert "reaches 26.6 mm out at a 30-degree angle of repose" in msg and "heap_truncated" in msg


def test_drum_fill_and_size():
    msg = only(warnings("drum", fill_fraction=0.1), "fill_fraction")
    assert "fills 10% of the drum (480 grains), under the 20%" in msg
    msg = only(warnings("drum", drum_radius=0.02), "drum_radius")
    assert "the 40 mm drum is 20 grain diameters across" in msg and "at least 30 mm" in msg


def test_discharge_orifice_and_flow():
    msg = only(warnings("discharge", orifice_diameter=0.010), "orifice_diameter")
    assert "the 10 mm orifice is 5.0 grain diameters wide" in msg and "at least 12 mm" in msg
    # Beverloo: 0.58 x 966 kg/m3 x sqrt(9.81) x (16 - 3 mm)^2.5 = 33.8 g/s for the 20.2 g bed
    msg = only(warnings("discharge", sample_time=0.05), "sample_time")
    assert "Beverloo's 33.8 g/s the 20.2 g bed" in msg and "7.2 samples of 0.05 s, under the 8" in msg
    msg = only(warnings("discharge", max_time=0.3), "max_time")
    assert "about 0.598 s to drain, over max_time (0.3 s)" in msg


def test_shear_box_and_column_against_astm():
    msg = only(warnings("direct_shear", box_width=0.018), "box_width")
    assert "the 18 mm box is 9.0 of the largest grains (2 mm) wide, under ASTM D3080's 10" in msg
    msg = only(warnings("uniaxial_compression", column_diameter=0.020, column_height=0.06), "column_height")
    assert "the 60 mm column is 3.00 times as high as its 20 mm diameter, outside ASTM D2166's 2 to 2.5" in msg
    assert "use a column height of 40 to 50 mm" in msg
    assert warnings("uniaxial_compression", column_diameter=0.020, column_height=0.040) == []


def test_peel_samples():
    msg = only(warnings("peel", sample_distance=0.001), "sample_distance")
    assert "gives 5 force samples, under the 8" in msg


def _validate(path):
    return CliRunner().invoke(main, ["validate", str(path)])


def test_validate_warns_at_the_plate_radius_line_and_exits_0(tmp_path):
    path = write_campaign(tmp_path, CAMPAIGN.replace("plate_radius: 0.02", "plate_radius: 0.01"))
    result = _validate(path)
    assert result.exit_code == 0, result.output
    assert "warning: " in result.output and "campaign.yaml:13: tests.funnel.plate_radius: a heap on the 10 mm " \
        "plate stands at most 2.9 grain diameters high" in result.output
    assert "ok (" in result.output and "1 warning)" in result.output and "Traceback" not in result.output


def test_a_default_setting_is_warned_at_its_test(tmp_path):
    """A setting the file leaves at its default is named, at the test's line."""
    path = write_campaign(tmp_path, CAMPAIGN.replace("plate_radius: 0.02, n_particles: 1500", "n_particles: 300"))
    _, errors, found = check_campaign(path)
    assert errors == [] and len(found) == 1 and ":13: tests.funnel.n_particles: 300 grains" in found[0]


def test_a_measurement_at_other_conditions_is_warned_at_its_condition(tmp_path):
    text = CAMPAIGN.replace("stages:", "  - {test: funnel, response: height_angle, value: 33.0, std: 1.0, "
                            "plate_radius: 0.01, target: false}\n"
                            "  - {test: funnel, response: heap_height, value: 0.006, std: 0.001, plate_radius: 0.01, "
                            "target: false, tolerance: 0.001}\nstages:")
    _, errors, found = check_campaign(write_campaign(tmp_path, text))
    assert errors == [] and len(found) == 1, found           # once per case, not per response
    assert ":16: measurements.1.plate_radius: funnel at these conditions: a heap on the 10 mm plate" in found[0]


def test_the_test_campaign_gives_no_geometry_warning(tmp_path):
    assert check_campaign(write_campaign(tmp_path))[2] == []
