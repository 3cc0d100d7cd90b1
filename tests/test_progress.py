"""Progress and logs: one line format (ISO time, stage, count, case, point and replicate,
the measured readings first with their units, the short run key last), the live bar's
plain lines and time remaining, `simulate`'s progress while the engine runs, and its
result.json typed as the schema types the settings."""

import io
import itertools
import json
import re
import time

from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib import progress as progress_module
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.launcher import LOG, thermo_state
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from fake_liggghts import FakeLauncher, fake_crash, fake_liggghts_run
from stand_ins import stand_in

ISO = r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d"


def test_live_lines_are_plain_and_the_bar_shows_time_left():
    buf = io.StringIO()
    with Progress(buf, live=True).stage("1-box_behnken", 2) as advance:
        advance("funnel[plate_radius=0.025] point 1 replicate 0: done, height_angle=38.2 deg (run 1a2b3c4d)")
        advance("funnel point 2 replicate 0: done (run 3c4d5e6f)")
    text = buf.getvalue()
    assert "funnel[plate_radius=0.025] point 1 replicate 0: done" in text and "progress.py" not in text
    assert "2/2" in text and "left" in text
    assert re.search(rf"{ISO} 1-box_behnken \[1/2\] funnel\[plate_radius=0.025\] point 1", text)


def test_batch_lines_count_the_runs():
    buf = io.StringIO()
    with Progress(buf, live=False).stage("2-verify", 1) as advance:
        advance("funnel done")
    assert "2-verify [1/1] funnel done" in buf.getvalue()


def test_every_line_has_one_iso_time_live_or_not():
    for live in (False, True):
        buf = io.StringIO()
        progress = Progress(buf, live=live)
        progress.log("plain")
        with progress.stage("1-box_behnken", 1) as advance:
            advance("inside the bar")
        stamps = re.findall(rf"^({ISO}) (plain|1-box_behnken \[1/1\] inside the bar)$", buf.getvalue(), re.MULTILINE)
        assert len(stamps) == 2, (live, buf.getvalue())


def test_running_says_elapsed_time_and_state_while_the_body_runs():
    buf, states = io.StringIO(), iter(["", "step 1000, simulated 0.0100 s"] + ["step 2000"] * 100)
    with Progress(buf, live=False).running("simulate funnel seed 0", lambda: next(states), tick_s=0.05):
        time.sleep(0.6)                         # ticks at 0.05, 0.15, 0.35 s: the waits double
    lines = buf.getvalue().splitlines()
    assert 2 <= len(lines) <= 4, lines
    assert re.fullmatch(rf"{ISO} simulate funnel seed 0: 0 s", lines[0])
    assert re.fullmatch(rf"{ISO} simulate funnel seed 0: 0 s, step 1000, simulated 0.0100 s", lines[1])
    with Progress(io.StringIO(), live=True).running("x", lambda: "", tick_s=0.05):
        pass                                    # the live status starts and stops cleanly


def test_thermo_state_reads_the_last_whole_thermo_line(tmp_path):
    assert thermo_state(tmp_path) == ""
    (tmp_path / LOG).write_text("LIGGGHTS (Version 3.8.0)\nthermo_style custom step atoms ke v_t\n"
                                "    Step    Atoms         KinEng              t \n"
                                "       0     1500              0              0 \n"
                                "   41000     1500  1.2447913e-09     0.41200001 \n"
                                "   42000     1500  1.24")          # half written: not read
    assert thermo_state(tmp_path) == "step 41000, simulated 0.412 s"


# --- the run log of a campaign, on the fake ------------------------------------------------

LOGGED = (CAMPAIGN
          .replace("response: angle_of_repose, value: 38.0, std: 1.0, n: 20",
                   "response: height_angle, value: 43.0, std: 1.0, n: 20, plate_radius: 0.025")
          .replace("  - {kind: verify, replicates: 2, tolerance: 1.0}\n", "")
          .replace("engine: {jobs: 2, timeout_s: 300}", "engine: {jobs: 2, timeout_s: 300, retries: 0}"))


def test_each_finished_run_is_one_line_with_the_measured_reading_first(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path, LOGGED))
    count = itertools.count()

    def third_crashes(run_dir, timeout_s):
        return fake_crash(run_dir, timeout_s) if next(count) == 2 else fake_liggghts_run(run_dir, timeout_s)

    log = io.StringIO()
    result = run_campaign(campaign, tmp_path / "out", executor=LocalExecutor(2), progress=Progress(log, live=False),
                          launcher=FakeLauncher(third_crashes))
    lines = [line for line in log.getvalue().splitlines() if "] funnel" in line]
    assert len(lines) == 13
    head = rf"{ISO} 1-box_behnken \[\d+/13\] funnel\[plate_radius=0.025\] point (\d+) replicate 0: "
    done = re.compile(head + r"done, height_angle=\d+\.\d deg; angle_of_repose=\d+\.\d deg, angle_spread=\d+\.\d deg, "
                      r"heap_height=0\.\d+ m, particles_on_plate=\d+, r98=0\.\d+ m, settle_time=\d\.\d\d s "
                      r"\(run ([0-9a-f]{8})\)")
    failed = re.compile(head + r"failed, lost_particles: ERROR: Lost atoms: original 4000 current 3990 "
                        r"\(run ([0-9a-f]{8})\)")
    assert sum(bool(failed.fullmatch(line)) for line in lines) == 1, lines
    runs = result.runs.set_index("point")
    for line in lines:
        m = done.fullmatch(line) or failed.fullmatch(line)
        assert m, line
        run = runs.loc[int(m.group(1))]
        assert run.key.startswith(m.group(2))                        # the label names the run of runs.csv
        if run.status == "done":
            assert f"height_angle={run.resp_height_angle:.1f} deg;" in line


# --- simulate ------------------------------------------------------------------------------

def test_simulate_shows_progress_on_stderr_and_types_the_settings(tmp_path, monkeypatch):
    monkeypatch.setattr(progress_module, "TICK_S", 0.3)
    exe = stand_in(tmp_path, "slow")
    text = CAMPAIGN.replace("engine: {jobs: 2, timeout_s: 300}",
                            f"engine: {{jobs: 2, timeout_s: 60, executable: {exe}}}")
    path = write_campaign(tmp_path, text)
    result = CliRunner().invoke(main, ["simulate", str(path), "--test", "funnel", "--set", "n_particles=1500",
                                       "--set", "plate_radius=0.025", "--out", str(tmp_path / "sim"), "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)                          # the progress is not in the JSON
    ticks = re.findall(rf"^{ISO} simulate funnel seed 0: \d+ s(?:, step (\d+), simulated \S+ s)?$",
                       result.stderr, re.MULTILINE)
    assert ticks and any(ticks), result.stderr               # at least one with the deck's step
    saved = json.loads((tmp_path / "sim" / "result.json").read_text())
    assert saved["settings"] == doc["settings"] == {"n_particles": 1500, "plate_radius": 0.025}
    assert type(saved["settings"]["n_particles"]) is int and type(saved["settings"]["plate_radius"]) is float

