"""A lab's own bench test and stage kind, installed as a distribution with entry points
(`dem_calib.bench_tests`, `dem_calib.stages`), without touching dem_calib: campaigns accept
`template: vane` and `kind: hold`, the deck is rendered from the lab package's own template
through the same sandbox, and `dem-calib validate` says ok. Run in a fresh interpreter,
since the registries are filled when dem_calib is first imported."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

from campaign_text import CAMPAIGN

BENCH = '''
from typing import Literal

from pydantic import Field

from dem_calib.benchtests.base import NM, BenchTest, TestSettings


class Settings(TestSettings):
    """A shear vane pushed into the bed."""
    template: Literal["vane"]
    depth: float = Field(default=0.01, gt=0, description="m")


class Vane(BenchTest):
    name = "vane"
    Settings = Settings
    responses = {"torque": NM}
    readings = ("torque",)

    def build(self, s, inputs):
        c = inputs.contact()
        return {"depth": s.depth, "friction": list(c.friction), "rolling_model": s.rolling_model}, {}

    def parse(self, run_dir, s):
        return {"torque": float((run_dir / "torque.txt").read_text())}
'''

TEMPLATE = '''# a lab's vane test
units           si
variable depth equal {{ depth }}
variable mu equal {{ friction[0] }}
# rolling model {{ rolling_model }}
'''

STAGE = '''
from typing import Literal

from dem_calib.stages.base import Stage, StageConfig, StageResult


class HoldStage(StageConfig):
    """Runs nothing: the campaign's space, handed on."""
    kind: Literal["hold"]


class Hold(Stage):
    Config = HoldStage

    def run(self, runner, before):
        return StageResult(self.name, before.runs.iloc[0:0], before.space_now)
'''

PROBE = '''
import json, sys
from pathlib import Path
from dem_calib.benchtests import REGISTRY
from dem_calib.build import build_run
from dem_calib.config import load_campaign
from dem_calib.schema import STAGE_KINDS
c = load_campaign(Path(sys.argv[1]))
deck = build_run(c, "vane_test", {"soil-soil.static_friction": 0.8}, 0, "probe").files["in.deck"]
print(json.dumps({"package": REGISTRY["vane"].template_package, "deck": deck, "stages": [s.kind for s in c.stages],
                  "kinds": sorted(STAGE_KINDS)}))
'''


def _lab_package(root):
    pkg = root / "lab_devices"
    (pkg / "templates").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "vane.py").write_text(BENCH)
    (pkg / "hold.py").write_text(STAGE)
    (pkg / "templates" / "vane.j2").write_text(TEMPLATE)
    info = root / "lab_devices-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: lab-devices\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[dem_calib.bench_tests]\nvane = lab_devices.vane\n\n"
                                           "[dem_calib.stages]\nhold = lab_devices.hold\n")


def test_a_labs_bench_test_and_stage_come_from_entry_points(tmp_path):
    _lab_package(tmp_path / "site")
    text = CAMPAIGN.replace("tests:\n", "tests:\n  vane_test: {template: vane, material: soil, wall: steel, depth: 0.02}\n")
    text = text.replace("stages:\n", "stages:\n  - {kind: hold}\n")
    (tmp_path / "campaign.yaml").write_text(text)
    env = os.environ | {"PYTHONPATH": os.pathsep.join([str(tmp_path / "site"), os.environ.get("PYTHONPATH", "")])}
    probe = subprocess.run([sys.executable, "-c", textwrap.dedent(PROBE), str(tmp_path / "campaign.yaml")],
                           capture_output=True, text=True, env=env, timeout=120)
    assert probe.returncode == 0, probe.stderr
    got = json.loads(probe.stdout)
    assert got["package"] == "lab_devices" and got["stages"][0] == "hold" and "hold" in got["kinds"]
    assert "variable depth equal 0.02" in got["deck"] and "variable mu equal 0.8" in got["deck"]
    assert "# rolling model epsd2" in got["deck"]
    validate = subprocess.run([sys.executable, "-m", "dem_calib.cli", "validate", str(tmp_path / "campaign.yaml")],
                              capture_output=True, text=True, env=env, timeout=120)
    assert validate.returncode == 0 and ": ok (" in validate.stdout, validate.stdout + validate.stderr


def test_a_lab_package_that_reuses_a_shipped_name_is_refused(tmp_path):
    """A plugin whose bench test takes a shipped name fails loudly at import, naming both."""
    site = tmp_path / "site"
    _lab_package(site)
    (site / "lab_devices" / "vane.py").write_text(BENCH.replace('name = "vane"', 'name = "funnel"'))
    env = os.environ | {"PYTHONPATH": str(site)}
    probe = subprocess.run([sys.executable, "-c", "import dem_calib.benchtests"], capture_output=True, text=True,
                           env=env, timeout=120)
    assert probe.returncode != 0
    assert "bench test 'funnel' of lab_devices.vane is already dem_calib.benchtests.funnel's" in probe.stderr
