"""A LIGGGHTS run killed from outside (as the OOM killer does) is recorded as `killed`, a
transient failure: the campaign goes on, and the next invocation runs it again, once,
and it is done. Real binary, tiny heaps."""

import json
import shutil
import subprocess
import sys
import threading
import time

import pytest

from campaign_text import CAMPAIGN, write_campaign
from processes import liggghts_in

pytestmark = [pytest.mark.liggghts,
              pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")]

#: two factors on a central composite (9 runs) and two verification runs, of small heaps
TINY = CAMPAIGN.replace("plate_radius: 0.02, n_particles: 1500", "plate_radius: 0.015, n_particles: 700").replace(
    "  soil-soil.restitution: {low: 0.4, high: 0.6}\n", "").replace(
    "{kind: box_behnken, centre_points: 1}", "{kind: central_composite, centre_points: 1}")


def _kill_first_liggghts(folder, killed: list) -> None:
    """SIGKILL the first LIGGGHTS process running under `folder`, from outside."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        pids = liggghts_in(folder)
        if pids:
            time.sleep(0.5)                     # let it start its deck
            try:
                run_dir = subprocess.run(["readlink", f"/proc/{pids[0]}/cwd"], capture_output=True,
                                         text=True).stdout.strip()
                subprocess.run(["kill", "-9", pids[0]], check=True)
                killed.append(run_dir.rsplit("/", 1)[-1])
            except subprocess.CalledProcessError:
                continue
            return
        time.sleep(0.05)


def test_a_run_killed_from_outside_is_run_again_next_time(tmp_path):
    path = write_campaign(tmp_path, TINY)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "dem_calib.cli", "run", str(path), "--out", str(out), "--jobs", "2"]
    killed = []
    killer = threading.Thread(target=_kill_first_liggghts, args=(out / "runs", killed))
    killer.start()
    first = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    killer.join()
    assert len(killed) == 1
    key = killed[0]
    status = json.loads((out / "runs" / key / "status.json").read_text())
    assert status["state"] == "failed" and status["kind"] == "killed" and "SIGKILL" in status["reason"]
    assert first.returncode == 1 and "failed as killed" in first.stderr and "tries it again" in first.stderr

    before = {p.name: (p / "status.json").stat().st_mtime_ns for p in (out / "runs").iterdir()
              if p.name != key and (p / "status.json").exists()}
    second = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    assert f"run {key} failed as killed before; tried again" in second.stderr
    status = json.loads((out / "runs" / key / "status.json").read_text())
    assert status["state"] == "done" and status["tries"] == 2
    after = {name: (out / "runs" / name / "status.json").stat().st_mtime_ns for name in before}
    assert after == before                      # nothing else was run again
    assert liggghts_in(tmp_path) == []
    third = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    assert "tried again" not in third.stderr
    assert json.loads((out / "runs" / key / "status.json").read_text())["tries"] == 2
