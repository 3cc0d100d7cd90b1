"""A lab's own bench test and stage kind, installed as a distribution with entry points
(`dem_calib.bench_tests`, `dem_calib.stages`), without touching dem_calib: campaigns accept
`template: vane` and `kind: centre`, the deck is rendered from the lab package's own template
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
from dem_calib.benchtests.common import RunFailed, marks, read_samples


class Settings(TestSettings):
    """A shear vane pushed into the bed."""
    template: Literal["vane"]
    depth: float = Field(default=0.01, gt=0, description="m")


class Vane(BenchTest):
    name = "vane"
    Settings = Settings
    responses = {"torque": NM}
    readings = ("torque",)
    validity = {"engaged": "the vane turned in the bed; push it deeper"}
    deterministic = True

    def build(self, s, inputs):
        c = inputs.contact()
        return {"depth": s.depth, "friction": list(c.friction), "rolling_model": s.rolling_model}, {}

    def parse(self, run_dir, s):
        if "done" not in marks(run_dir):                          # DONE_CHECK
            raise RunFailed("missing_output", "the deck did not reach its end")
        return {"torque": float(read_samples(run_dir, "torque.txt", 1)[-1, 0])}
'''

TEMPLATE = '''# a lab's vane test
units           si
variable depth equal {{ depth }}
variable mu equal {{ friction[0] }}
# rolling model {{ rolling_model }}
variable torque equal 0.0
fix out all ave/time 100 1 100 v_torque file torque.txt
run 1000
print "DEMCALIB done"
'''

STAGE = '''
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field

from dem_calib.stages.base import Stage, StageConfig, StageResult
from dem_calib.stages.common import design_runs


class CentreStage(StageConfig):
    """The centre of the ranges, `replicates` seeds: each reading's seed spread there."""
    kind: Literal["centre"]
    replicates: int = Field(default=3, ge=2)
    example: ClassVar[dict] = {"replicates": 2}


class Centre(Stage):
    Config = CentreStage

    def preview(self, space):
        return np.zeros((self.config.replicates, len(space.names))), f"the centre, {self.config.replicates} seeds"

    def run(self, runner, before):
        space = before.space_now
        points = design_runs(self.preview(space)[0], space, 1)
        return StageResult(self.name, runner.run(self.name, points, [30_000 + i for i in range(len(points))], space),
                           space)
'''

PROBE = '''
import json, sys
from pathlib import Path
from dem_calib.benchtests import REGISTRY
from dem_calib.execution.build import build_run
from dem_calib.campaign.loading import load_campaign
from dem_calib.campaign.schema import STAGE_KINDS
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
    (pkg / "centre.py").write_text(STAGE)
    (pkg / "templates" / "vane.j2").write_text(TEMPLATE)
    info = root / "lab_devices-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: lab-devices\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[dem_calib.bench_tests]\nvane = lab_devices.vane\n\n"
                                           "[dem_calib.stages]\ncentre = lab_devices.centre\n")


def test_a_labs_bench_test_and_stage_come_from_entry_points(tmp_path):
    _lab_package(tmp_path / "site")
    text = CAMPAIGN.replace("tests:\n", "tests:\n  vane_test: {template: vane, material: soil, wall: steel, depth: 0.02}\n")
    text = text.replace("stages:\n", "stages:\n  - {kind: centre}\n")
    (tmp_path / "campaign.yaml").write_text(text)
    env = os.environ | {"PYTHONPATH": os.pathsep.join([str(tmp_path / "site"), os.environ.get("PYTHONPATH", "")])}
    probe = subprocess.run([sys.executable, "-c", textwrap.dedent(PROBE), str(tmp_path / "campaign.yaml")],
                           capture_output=True, text=True, env=env, timeout=120)
    assert probe.returncode == 0, probe.stderr
    got = json.loads(probe.stdout)
    assert got["package"] == "lab_devices" and got["stages"][0] == "centre" and "centre" in got["kinds"]
    assert "variable depth equal 0.02" in got["deck"] and "variable mu equal 0.8" in got["deck"]
    assert "# rolling model epsd2" in got["deck"]
    validate = subprocess.run([sys.executable, "-m", "dem_calib.cli", "validate", str(tmp_path / "campaign.yaml")],
                              capture_output=True, text=True, env=env, timeout=120)
    assert validate.returncode == 0 and ": ok (" in validate.stdout, validate.stdout + validate.stderr


SUITE = '''
import json, sys
from pathlib import Path
from fake_liggghts import FakeLauncher
from dem_calib.testing import bench_test_checks, check_bench_test, stage_checks
failed = []
for i, check in enumerate([*bench_test_checks("vane"), *stage_checks("centre", FakeLauncher())]):
    folder = Path(sys.argv[1]) / str(i)
    folder.mkdir()
    try:
        check(folder)
    except AssertionError as exc:
        failed.append(str(check))
try:
    check_bench_test("vane", Path(sys.argv[1]) / "whole")
    whole = "passed"
except AssertionError:
    whole = "failed"
print(json.dumps({"checks": i + 1, "failed": failed, "whole": whole}))
'''


def _suite(tmp_path, site):
    """The conformance suites run on the lab's vane and centre stage (the stage's campaign
    through the FAKE LIGGGHTS of these tests): the checks run and those that failed."""
    tests = os.path.dirname(__file__)
    env = os.environ | {"PYTHONPATH": os.pathsep.join([str(site), tests, os.environ.get("PYTHONPATH", "")])}
    (tmp_path / "checks").mkdir()
    out = subprocess.run([sys.executable, "-c", textwrap.dedent(SUITE), str(tmp_path / "checks")],
                         capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def test_a_labs_bench_test_and_stage_pass_the_conformance_suites(tmp_path):
    _lab_package(tmp_path / "site")
    got = _suite(tmp_path, tmp_path / "site")
    assert got["failed"] == [] and got["checks"] >= 20 and got["whole"] == "passed", got


def test_the_suite_fails_a_lab_parser_that_reads_a_run_that_never_ended(tmp_path):
    """Without its check of the deck's last mark, the vane reads a run whose log is empty:
    the suite names those cases and nothing else."""
    site = tmp_path / "site"
    _lab_package(site)
    vane = site / "lab_devices" / "vane.py"
    vane.write_text(vane.read_text().replace('if "done" not in marks(run_dir):', "if False:"))
    got = _suite(tmp_path, site)
    assert "vane-malformed_output_fails[empty log]" in got["failed"], got
    assert all(f.startswith("vane-malformed_output_fails[") for f in got["failed"]), got
    assert got["whole"] == "failed"                 # check_bench_test, all checks at once, raises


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
