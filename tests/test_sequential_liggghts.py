"""The sequential stage on the real binary (about a minute): the slip of a soil raft on a
plate of its own grains, measured at a stated truth (soil-soil mu 0.5: 26.76 deg, as in
tests/test_identify_liggghts.py), calibrated by Gaussian-process batches. It verifies in
fewer runs than the Box-Behnken route (13 + verification), pins the static friction, reports
the restitution and rolling friction a slip does not answer to as not informed (the
verification keeps the point the stage verified), and
a driver killed part way (SIGKILL) resumes without rerunning a finished run and proposes
the same points as a run that was never killed."""

import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

from campaign_text import write_campaign
from processes import liggghts_in
from test_identify_liggghts import ON_ITS_OWN_GRAINS

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

SEQUENTIAL = ON_ITS_OWN_GRAINS.split("stages:\n")[0].replace("name: identify-slip", "name: slip-sequential") + """\
stages:
  - {kind: sequential, replicates: 2, tolerance: 0.5, budget: 14}
  - {kind: verify, replicates: 2, tolerance: 0.5}
engine: {jobs: 2, timeout_s: 300}
"""


def _command(path, out):
    return [sys.executable, "-m", "dem_calib.cli", "run", str(path), "--out", str(out), "--jobs", "2"]


def _finished(runs_dir):
    return {d.name: (d / "status.json").stat().st_mtime_ns for d in runs_dir.glob("[0-9a-f]*")
            if (d / "status.json").exists()}


def test_sequential_slip_verifies_in_fewer_runs_and_resumes_after_sigkill(tmp_path):
    path = write_campaign(tmp_path, SEQUENTIAL)
    whole = subprocess.run(_command(path, tmp_path / "whole"), capture_output=True, text=True, timeout=900)
    assert whole.returncode == 0, whole.stderr
    runs = pd.read_csv(tmp_path / "whole" / "runs.csv")
    sequence, verify = runs[runs.stage == "1-sequential"], runs[runs.stage == "2-verify"]
    assert runs.key.nunique() < 13 + 2
    cal = pd.read_json(tmp_path / "whole" / "calibration.json", typ="series")
    # a slip does not answer to restitution or rolling friction: both are reported as not
    # informed (the range searched as their interval), and the verification keeps the
    # point the stage verified, reusing its replicates instead of running the slip again
    for n in ("soil-soil.restitution", "soil-soil.rolling_friction"):
        assert cal["parameters"][n]["informed"] is False and cal["parameters"][n]["width_fraction"] == 1.0
    assert len(verify) and verify.reused.all()
    mu = cal["parameters"]["soil-soil.static_friction"]
    lo, hi = mu["interval_95"]
    assert cal["met"] and lo < 0.5 < hi and hi - lo < 0.1 * (0.9 - 0.3) and mu["identified"]

    out = tmp_path / "killed"
    driver = subprocess.Popen(_command(path, out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while len(_finished(out / "runs")) < 7 and time.monotonic() < deadline:   # past the Latin hypercube
        time.sleep(0.05)
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    before = _finished(out / "runs")
    assert 7 <= len(before) < runs.key.nunique()
    time.sleep(0.5)
    assert liggghts_in(tmp_path) == []
    resumed = subprocess.run(_command(path, out), capture_output=True, text=True, timeout=900)
    assert resumed.returncode == 0, resumed.stderr
    after = _finished(out / "runs")
    assert all(after[k] == t for k, t in before.items())          # finished runs were not run again
    again = pd.read_csv(out / "runs.csv")
    again = again[again.stage == "1-sequential"]
    cols = [c for c in runs.columns if c.endswith("_coded")]
    assert np.array_equal(again[cols].to_numpy(), sequence[cols].to_numpy())   # the same points
    assert list(again.key) == list(sequence.key)
