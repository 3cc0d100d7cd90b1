"""A campaign killed part way (SIGKILL of the driver) resumes without rerunning any finished
run, and leaves no LIGGGHTS process behind. Real binary, tiny heaps."""

import json
import shutil
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from campaign_text import CAMPAIGN, write_campaign
from processes import liggghts_in

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

TINY = CAMPAIGN.replace("plate_radius: 0.02, n_particles: 1500", "plate_radius: 0.015, n_particles: 700")


def _finished(runs_dir):
    out = {}
    for d in runs_dir.glob("[0-9a-f]*"):
        status = d / "status.json"
        if status.exists():
            out[d.name] = status.stat().st_mtime_ns
    return out


def test_killed_campaign_resumes_without_rerunning(tmp_path):
    path = write_campaign(tmp_path, TINY)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "dem_calib.cli", "run", str(path), "--out", str(out), "--jobs", "2"]
    driver = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while len(_finished(out / "runs")) < 3 and time.monotonic() < deadline:
        time.sleep(0.2)
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    before = _finished(out / "runs")
    assert 3 <= len(before) < 15
    gone = time.monotonic() + 5.0            # the kernel signals them; a loaded machine may take a moment
    while liggghts_in(tmp_path) and time.monotonic() < gone:
        time.sleep(0.1)
    assert liggghts_in(tmp_path) == []  # the runs died with their driver

    result = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    assert result.returncode in (0, 1), result.stderr
    runs = pd.read_csv(out / "runs.csv")
    assert len(runs) >= 15
    after = _finished(out / "runs")
    for key, mtime in before.items():
        assert after[key] == mtime  # finished runs were not run again
    reused = set(runs.loc[runs.reused, "key"])
    assert set(before) <= reused and not (set(runs.key) - reused) & set(before)
    for key in after:
        assert json.loads((out / "runs" / key / "status.json").read_text())["state"] in ("done", "failed")
