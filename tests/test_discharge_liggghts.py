"""The discharge test on the real LIGGGHTS binary: 3,000 grains of 1 mm radius in a 40 mm
flat-bottomed silo. The flow rate through 12 and 16 mm orifices
scales as Beverloo's law says, its coefficient is Beverloo's, it falls when the grains'
friction rises, and the settled bed packs as poured spheres do."""

import math
import shutil
from pathlib import Path

import pytest

from campaign_text import write_campaign
from dem_calib.benchtests import discharge
from dem_calib.campaign.loading import load_campaign
from real_runs import run_points

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

EXAMPLE = Path(__file__).resolve().parents[1] / "campaigns" / "discharge-example.yaml"
SETTINGS = {"silo_radius": 0.02, "n_particles": 3000}
SMOOTH = {"soil-soil.static_friction": 0.3, "soil-soil.rolling_friction": 0.05}   # EDEM convention
POINTS = {
    "d12": (SMOOTH, {"orifice_diameter": 0.012}),
    "d16": (SMOOTH, {"orifice_diameter": 0.016}),
    "d16_rough": ({"soil-soil.static_friction": 0.9, "soil-soil.rolling_friction": 0.05}, {"orifice_diameter": 0.016}),
}
GRAIN_DIAMETER, GRAIN_DENSITY = 0.002, 1610.0


@pytest.fixture(scope="module")
def flows(tmp_path_factory):
    """Responses of one real run per point."""
    tmp = tmp_path_factory.mktemp("discharge")
    campaign = load_campaign(write_campaign(tmp, EXAMPLE.read_text()))
    points = {name: ("discharge", values, settings) for name, (values, settings) in POINTS.items()}
    out = {name: r for name, (r, _) in run_points(campaign, None, points, tmp, settings=SETTINGS).items()}
    for name, r in out.items():
        print(f"\n{name}:", {k: f"{v:.4g}" for k, v in r.items()})
    return out


def _beverloo_c(r, diameter, k):
    return r["mass_flow_rate"] / discharge.beverloo_rate(r["bulk_density"], diameter, GRAIN_DIAMETER, c=1.0, k=k)


def test_flow_rate_scales_as_beverloo(flows):
    """W ~ (D - k d)^2.5: with k 1.3-1.6 the 12 mm orifice passes 0.39-0.41 of the 16 mm's
    flow (0.49 if k were 0, i.e. W ~ D^2.5); the measured ratio is within 10 % of 0.40."""
    small, large = flows["d12"], flows["d16"]
    ratio = small["mass_flow_rate"] / large["mass_flow_rate"]
    predicted = [((0.012 - k * GRAIN_DIAMETER) / (0.016 - k * GRAIN_DIAMETER)) ** 2.5 for k in (1.3, 1.6)]
    assert 0.9 * min(predicted) < ratio < 1.1 * max(predicted), (ratio, predicted, small, large)
    # k from the two rates (W^0.4 is linear in D) and C at it are Beverloo's
    a, b = small["mass_flow_rate"] ** 0.4, large["mass_flow_rate"] ** 0.4
    k = (0.012 - a * (0.016 - 0.012) / (b - a)) / GRAIN_DIAMETER
    assert 0.5 < k < 2.5, (k, small, large)
    for r, diameter in ((small, 0.012), (large, 0.016)):
        assert 0.4 < _beverloo_c(r, diameter, 1.5) < 0.7, (r, diameter)


def test_flow_rate_falls_with_friction(flows):
    smooth, rough = flows["d16"], flows["d16_rough"]
    assert rough["mass_flow_rate"] < 0.95 * smooth["mass_flow_rate"], (smooth, rough)
    assert rough["discharge_time"] > smooth["discharge_time"], (smooth, rough)


def test_bed_packs_as_poured_spheres(flows):
    for name, r in flows.items():
        # the measuring region's packing is a poured bed's; the whole silo's is lower (wall layer, rough top)
        assert 0.55 < r["solid_fraction"] < 0.64, (name, r)
        assert r["bulk_density"] == pytest.approx(r["solid_fraction"] * GRAIN_DENSITY, rel=1e-6)
        assert 0.8 * r["bulk_density"] < r["fill_density"] < r["bulk_density"], (name, r)
        # 3,000 grains at that packing fill the 40 mm silo to the measured height
        volume = 3000 * 4 / 3 * math.pi * (GRAIN_DIAMETER / 2) ** 3
        assert r["bed_height"] == pytest.approx(volume / (math.pi * 0.02 ** 2 * r["fill_density"] / GRAIN_DENSITY),
                                                rel=1e-3)
    assert flows["d16_rough"]["solid_fraction"] < flows["d16"]["solid_fraction"]


def test_the_flat_floor_keeps_its_dead_zones(flows):
    for name, r in flows.items():
        assert 0.4 < r["discharged_fraction"] < 0.95, (name, r)
        assert r["flow_rate_spread"] < 0.3 * r["mass_flow_rate"], (name, r)
