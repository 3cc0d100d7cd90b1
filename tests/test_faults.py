"""Faults, each injected on purpose, and what is kept and said afterwards: a damaged run
result, an odd output, a kill or Ctrl-C while the outputs are written, a timeout or an
outside kill (tried again next time, a bounded number of times), a full disk, a
read-only folder, a file where a folder should be, an unmet target. Runs on the FAKE
LIGGGHTS (fake_liggghts.py) and STAND-IN executables (stand_ins.py); the real binary's
case is in test_faults_liggghts.py."""

import errno
import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.launcher import Outcome
from dem_calib.execution.local import LocalExecutor
from dem_calib.execution.store import MAX_TRIES, RunStore, StoreBusy, folder_state
from dem_calib.manifest import MANIFEST, problems
from dem_calib.pipeline import calibrate
from dem_calib.progress import Progress
from fake_liggghts import FakeLauncher, fake_crash, fake_liggghts_run
from stand_ins import stand_in

TESTS = Path(__file__).parent


def _calibrate(campaign, out, fake=fake_liggghts_run, log=None, **kw):
    """`dem-calib run` in-process on the fake; the result and the log it printed."""
    log = log if log is not None else io.StringIO()
    result, _ = calibrate(campaign, out, executor=LocalExecutor(2), progress=Progress(log, live=False),
                          launcher=FakeLauncher(fake), **kw)
    return result, log.getvalue()


def _counting(calls, fake=fake_liggghts_run):
    """`fake`, appending each run directory's name (its key) to `calls`."""
    def run(run_dir, timeout_s):
        calls.append(run_dir.name)
        return fake(run_dir, timeout_s)
    return run


def _cli(monkeypatch, args, fake=fake_liggghts_run):
    """The CLI in-process, every run launched on the fake."""
    monkeypatch.setattr("dem_calib.pipeline.Launcher", lambda *a, **k: FakeLauncher(fake))
    return CliRunner().invoke(main, [str(a) for a in args])


#: the tiny campaign without its verification: 13 Box-Behnken runs, enough for every
#: fault of the runs (FULL, with verification, where an exit status 0 is asserted)
FULL = CAMPAIGN
DESIGN_ONLY = CAMPAIGN.replace("  - {kind: verify, replicates: 2, tolerance: 1.0}\n", "")


def _one_page_report(result):
    """A FAKE report.pdf for the fault tests (the real one takes most of a campaign's
    time here and is tested elsewhere): written as the real one is, atomically."""
    from dem_calib.manifest import atomic
    path = Path(result.out) / "report.pdf"
    with atomic(path) as tmp:
        tmp.write_bytes(b"%PDF-1.4\n% FAKE report of the fault tests\n%%EOF\n")
    return path


@pytest.fixture(autouse=True)
def quick_report(request, monkeypatch):
    if not request.node.get_closest_marker("real_report"):
        monkeypatch.setattr("dem_calib.report.outputs.write_report", _one_page_report)


@pytest.fixture()
def campaign(tmp_path):
    return load_campaign(write_campaign(tmp_path, DESIGN_ONLY))


@pytest.fixture(scope="module")
def _finished_once(tmp_path_factory):
    root = tmp_path_factory.mktemp("finished")
    mp = pytest.MonkeyPatch()
    mp.setattr("dem_calib.report.outputs.write_report", _one_page_report)
    result, _ = _calibrate(load_campaign(write_campaign(root, DESIGN_ONLY)), root / "out")
    mp.undo()
    return root / "out", result


@pytest.fixture()
def finished(campaign, tmp_path, _finished_once):
    """A finished campaign's folder (13 design runs), a copy for each test."""
    out = tmp_path / "out"
    shutil.copytree(_finished_once[0], out)
    return out, _finished_once[1]


# --- a damaged run result ---------------------------------------------------------------

@pytest.mark.parametrize("damage", ["truncate", "garbage", "edited"])
def test_a_damaged_result_is_run_again_and_said(campaign, finished, damage):
    out, first = finished
    key = first.runs[first.runs.stage == "1-box_behnken"].key.iloc[3]
    result_json = out / "runs" / key / "result.json"
    text = result_json.read_text()
    result_json.write_text({"truncate": text[: len(text) // 2], "garbage": "x{",
                            "edited": text.replace('"angle_of_repose": ', '"angle_of_repose": 1')}[damage])
    state = folder_state(out)
    assert [d["key"] for d in state["damaged"]] == [key] and state["finished"] == 12
    calls = []
    again, log = _calibrate(campaign, out, _counting(calls))
    assert calls == [key]                                  # that run alone, nothing else
    said = [line for line in log.splitlines() if line.endswith(f"(run {key[:8]})")]
    assert len(said) == 1 and ": done (run again: result.json" in said[0], said
    # every design point is in the fit again, with the reading it had
    pd.testing.assert_series_equal(again.runs.set_index("key").resp_angle_of_repose.sort_index(),
                                   first.runs.set_index("key").resp_angle_of_repose.sort_index())
    assert folder_state(out)["damaged"] == [] and problems(out) == []


def test_status_says_a_damaged_run_is_run_again(finished):
    out, first = finished
    key = first.runs.key.iloc[0]
    (out / "runs" / key / "result.json").write_text("x{")
    result = CliRunner().invoke(main, ["status", str(out)])
    assert result.exit_code == 0
    assert f"damaged {key}: result.json does not match the checksum in status.json; the next run runs it again" \
        in result.output
    assert "delete" not in result.output


# --- an odd output ------------------------------------------------------------------------

def _without_z(run_dir, timeout_s):
    """The fake's outputs with the dump's z column gone (a dump the parser does not expect)."""
    outcome = fake_liggghts_run(run_dir, timeout_s)
    dump = run_dir / "final.dump"
    lines = dump.read_text().splitlines()
    header = lines[8].split()
    col = header.index("z") - 2
    out = lines[:8] + [" ".join(w for w in header if w != "z")]
    out += [" ".join(v for i, v in enumerate(row.split()) if i != col) for row in lines[9:]]
    dump.write_text("\n".join(out) + "\n")
    return outcome


def _odd_marker(run_dir, timeout_s):
    outcome = fake_liggghts_run(run_dir, timeout_s)
    log = run_dir / "log.liggghts"
    log.write_text(log.read_text().replace("DEMCALIB final settled 1 time 1.0", "DEMCALIB final settled 1 ke"))
    return outcome


@pytest.mark.parametrize("odd", [_without_z, _odd_marker])
def test_an_odd_output_is_a_failed_run_and_the_campaign_goes_on(campaign, tmp_path, odd):
    result, log = _calibrate(campaign, tmp_path / "out", odd)
    runs = result.runs
    assert len(runs) == 13 and (runs.status == "failed").all()
    assert set(runs.failure) <= {"parse_error", "missing_output"}
    again, _ = _calibrate(campaign, tmp_path / "out", odd)             # and again: no crash either
    assert again.runs.reused.all()


# --- outputs written whole, under the lock, closed by the manifest ------------------------

@pytest.mark.real_report
def test_the_manifest_lists_every_output_and_notices_a_change(tmp_path):
    out = tmp_path / "out"
    result, _ = _calibrate(load_campaign(write_campaign(tmp_path, FULL)), out)
    doc = json.loads((out / MANIFEST).read_text())
    assert {"runs.csv", "calibration.json", "family.csv", "report.pdf", "material.liggghts",
            "campaign.json"} <= set(doc["files"])
    assert any(name.startswith("figures/") for name in doc["files"])
    assert doc["run_keys"] == sorted(set(result.runs.key)) and doc["campaign_sha256"]
    assert problems(out) == []
    with open(out / "family.csv", "a") as fh:
        fh.write("0,0,0\n")
    assert problems(out) == [f"family.csv: {(out / 'family.csv').stat().st_size} bytes, outputs.json says "
                             f"{doc['files']['family.csv']['size']}"]


def test_the_folder_is_held_while_the_outputs_are_written(campaign, tmp_path, monkeypatch):
    from dem_calib.report import outputs
    seen, real = [], outputs.write_report

    def report_with_a_second_driver(result):
        try:
            with RunStore(tmp_path / "out").lock():
                seen.append("got in")
        except StoreBusy:
            seen.append("refused")
        return real(result)
    monkeypatch.setattr(outputs, "write_report", report_with_a_second_driver)
    _calibrate(campaign, tmp_path / "out")
    assert seen == ["refused"]


def test_ctrl_c_while_writing_leaves_an_incomplete_folder_that_everything_refuses(monkeypatch, tmp_path):
    from dem_calib.report import outputs
    path, out = write_campaign(tmp_path, FULL), tmp_path / "out"
    assert _cli(monkeypatch, ["run", path, "--out", out]).exit_code == 0

    def interrupted(result):
        raise KeyboardInterrupt
    monkeypatch.setattr(outputs, "write_report", interrupted)
    result = _cli(monkeypatch, ["run", path, "--out", out])
    assert result.exit_code == 130 and "outputs count as incomplete" in result.output
    assert not (out / MANIFEST).exists()
    assert not list(out.glob(".partial-*"))
    status = CliRunner().invoke(main, ["status", str(out)])
    assert "outputs: INCOMPLETE: no outputs.json" in status.output
    # a chained campaign and replicate refuse it, naming what is missing
    down = re.sub(r"parameters:\n(  .*\n)+", "parameters: {}\n", CAMPAIGN).replace(
        "soil-soil: {restitution: 0.5, static_friction: 0.75, rolling_friction: 0.5, cohesion: 50000}",
        f"soil-soil: {{calibration: {out / 'calibration.json'}}}")
    down = down[:down.index("stages:")] + "stages: []\n"
    chained = CliRunner().invoke(main, ["validate", str(write_campaign(tmp_path, down, "down.yaml"))])
    assert chained.exit_code == 2 and "its folder's outputs are incomplete (no outputs.json" in chained.output
    study = TESTS.parent / "campaigns" / "fang2025-study.yaml"
    rep = CliRunner().invoke(main, ["replicate", str(study), str(out), "--out", str(tmp_path / "rep")])
    assert rep.exit_code == 2 and "its outputs are incomplete" in rep.output and "Traceback" not in rep.output
    # diagnose writes them again
    monkeypatch.setattr(outputs, "write_report", _one_page_report)
    result = _cli(monkeypatch, ["diagnose", out])
    assert "its outputs are incomplete" in result.output and problems(out) == []


_KILL_AT = """
import os, signal, sys
sys.path.insert(0, {tests!r})
target, real = {target!r}, os.replace
def replace(src, dst):
    if os.path.basename(str(dst)) == target:
        os.kill(os.getpid(), signal.SIGKILL)
    return real(src, dst)
os.replace = replace
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import calibrate
from dem_calib.progress import Progress
from fake_liggghts import FakeLauncher
from test_faults import _one_page_report
import dem_calib.report.outputs
dem_calib.report.outputs.write_report = _one_page_report
calibrate(load_campaign({campaign!r}), {out!r}, executor=LocalExecutor(2), progress=Progress(live=False),
          launcher=FakeLauncher())
"""


@pytest.mark.parametrize("target", ["runs.csv", MANIFEST])
def test_sigkill_at_an_output_file_leaves_the_folder_incomplete_then_whole(campaign, finished, tmp_path, target):
    """The driver SIGKILLed just before `target` takes its name: nothing half-written has
    an output's name, the folder says it is incomplete, and the next run makes it whole
    without rerunning a run."""
    out, _ = finished
    before = {p.name: p.stat().st_mtime_ns for p in (out / "runs").iterdir()}
    script = _KILL_AT.format(tests=str(TESTS), target=target, campaign=str(tmp_path / "campaign.yaml"), out=str(out))
    killed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert killed.returncode == -9, killed.stderr
    assert problems(out)[0].startswith("no outputs.json")
    assert len(pd.read_csv(out / "runs.csv")) == 13               # the old one, whole
    calls = []
    _calibrate(campaign, out, _counting(calls))
    assert calls == [] and problems(out) == [] and not list(out.glob(".partial-*"))
    assert {p.name: p.stat().st_mtime_ns for p in (out / "runs").iterdir()} == before


# --- transient failures are tried again, permanent ones on request ------------------------

def _fails_for(keys_left: list, outcome: Outcome):
    """A fake that returns `outcome` (a timeout, a kill) for the first len(keys_left)
    launches of the key it first saw, and runs the fake otherwise."""
    first = []

    def run(run_dir, timeout_s):
        if not first:
            first.append(run_dir.name)
        if run_dir.name == first[0] and keys_left:
            keys_left.pop()
            return outcome
        return fake_liggghts_run(run_dir, timeout_s)
    return run


@pytest.mark.parametrize("outcome,kind", [(Outcome(None, 300.0, True), "timeout"), (Outcome(-9, 3.0, False), "killed")])
def test_a_transient_failure_is_tried_again_on_the_next_invocation(campaign, tmp_path, outcome, kind):
    out = tmp_path / "out"
    first, _ = _calibrate(campaign, out, _fails_for([1], outcome))
    failed = first.runs[first.runs.status == "failed"]
    assert list(failed.failure) == [kind]
    key = failed.key.iloc[0]
    state = folder_state(out)
    assert state["failures"][0]["retried_next"] is True
    calls = []
    second, log = _calibrate(campaign, out, _counting(calls))
    assert calls == [key] and f"run {key} failed as {kind} before; tried again (a transient failure: try 2" in log
    assert (second.runs.status == "done").all()
    assert json.loads((out / "runs" / key / "status.json").read_text())["tries"] == 2


def test_transient_tries_are_bounded_and_a_longer_timeout_counts(campaign, tmp_path):
    out = tmp_path / "out"
    hang = _fails_for([1] * 100, Outcome(None, 300.0, True))     # one run always times out
    calls = []
    first, _ = _calibrate(campaign, out, _counting(calls, hang))
    key = calls[0]
    for tries in range(2, MAX_TRIES + 2):
        calls = []
        _calibrate(campaign, out, _counting(calls, hang))
        assert calls == ([key] if tries <= MAX_TRIES else [])
    failure = folder_state(out)["failures"][0]
    assert failure["tries"] == MAX_TRIES and not failure["retried_next"]
    longer = load_campaign(write_campaign(tmp_path, DESIGN_ONLY.replace("timeout_s: 300", "timeout_s: 600"), "longer.yaml"))
    calls, log = [], io.StringIO()
    _calibrate(longer, out, _counting(calls, hang), log)
    assert calls == [key] and "engine.timeout_s is now 600 s (was 300 s)" in log.getvalue()


def test_a_permanent_failure_is_kept_until_retry_failed(campaign, tmp_path):
    out = tmp_path / "out"
    _calibrate(campaign, out, fake_crash)
    calls = []
    _calibrate(campaign, out, _counting(calls, fake_crash))
    assert calls == []                                     # lost particles: the deck's, not the machine's
    result, log = _calibrate(campaign, out, _counting(calls), retry_failed=True)
    assert len(calls) == 13 and (result.runs.status == "done").all() and "--retry-failed" in log


def test_run_retry_failed_is_a_cli_option(monkeypatch, tmp_path):
    path, out = write_campaign(tmp_path, FULL), tmp_path / "out"
    assert _cli(monkeypatch, ["run", path, "--out", out], fake_crash).exit_code == 1
    result = _cli(monkeypatch, ["run", path, "--out", out, "--retry-failed"])
    assert result.exit_code == 0, result.output


# --- the machine's errors: one message, exit 3 --------------------------------------------

def _mount(path: Path, options: str) -> bool:
    path.mkdir(parents=True, exist_ok=True)
    return subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(path)],
                          capture_output=True).returncode == 0


@pytest.fixture()
def small_disk(tmp_path):
    """A 1 MB tmpfs, full after a few runs (root may mount one; else the test is skipped
    for the patched one)."""
    disk = tmp_path / "disk"
    if shutil.which("mount") is None or not _mount(disk, "size=1m"):
        pytest.skip("cannot mount a tmpfs here: test_a_full_disk_patched covers the message")
    yield disk
    subprocess.run(["umount", "-l", str(disk)], capture_output=True)


def test_a_full_disk_is_exit_3_and_the_next_run_after_freeing_space_reruns_nothing(small_disk, monkeypatch, tmp_path):
    path = write_campaign(tmp_path, FULL)
    out = small_disk / "out"
    calls = []
    full = _cli(monkeypatch, ["run", path, "--out", out], _counting(calls))
    assert full.exit_code == 3, full.output
    assert "No space left on device" in full.output and "free space on that disk" in full.output
    assert "Traceback" not in full.output and str(small_disk) in full.output
    done = {k for k in calls if RunStore(out).record(k)}
    assert subprocess.run(["mount", "-o", "remount,size=64m", str(small_disk)]).returncode == 0
    again = []
    result = _cli(monkeypatch, ["run", path, "--out", out], _counting(again))
    assert result.exit_code == 0, result.output
    assert not done & set(again) and problems(out) == []
    assert not list((out / "runs").glob(".*"))              # no interrupted preparation left


def test_a_full_disk_patched(finished, monkeypatch, tmp_path):
    from dem_calib.report import tables
    out, _ = finished

    def full(frame, path):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))
    monkeypatch.setattr(tables, "_csv", full)
    result = _cli(monkeypatch, ["run", tmp_path / "campaign.yaml", "--out", out])
    assert result.exit_code == 3 and f"{out / 'runs.csv'}: No space left on device; free space" in result.output
    assert "Traceback" not in result.output and problems(out)[0].startswith("no outputs.json")


def test_a_read_only_folder_can_be_looked_at_and_refuses_a_run(tmp_path, monkeypatch):
    disk = tmp_path / "disk"
    if shutil.which("mount") is None or not _mount(disk, "size=64m"):
        pytest.skip("cannot mount a tmpfs here")
    try:
        path = write_campaign(tmp_path, FULL)
        out = disk / "out"
        assert _cli(monkeypatch, ["run", path, "--out", out]).exit_code == 0
        assert subprocess.run(["mount", "-o", "remount,ro", str(disk)]).returncode == 0
        status = CliRunner().invoke(main, ["status", str(out)])
        assert status.exit_code == 0 and "15 finished runs: 15 done" in status.output
        assert "outputs: complete" in status.output
        run = _cli(monkeypatch, ["run", path, "--out", out])
        assert run.exit_code == 3 and "Read-only file system" in run.output and "use another --out" in run.output
        assert "Traceback" not in run.output
    finally:
        subprocess.run(["umount", "-l", str(disk)], capture_output=True)


def test_out_under_a_file_is_exit_3(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("")
    result = _cli(monkeypatch, ["run", write_campaign(tmp_path, DESIGN_ONLY), "--out", tmp_path / "file" / "sub"])
    assert result.exit_code == 3 and "Not a directory" in result.output and "a part of that path is a file" \
        in result.output and "Traceback" not in result.output


# --- exit 1 says why; status says where the driver is -------------------------------------

def test_exit_1_ends_with_why(tmp_path, monkeypatch):
    far = FULL.replace("value: 38.0", "value: 60.0")
    result = _cli(monkeypatch, ["run", write_campaign(tmp_path, far), "--out", tmp_path / "out"])
    assert result.exit_code == 1
    lines = result.output.strip().splitlines()
    tail = lines[[i for i, line in enumerate(lines) if "exit 1:" not in line][-1] + 1:]   # the closing lines
    assert any("exit 1: funnel.angle_of_repose cannot be met on the surfaces inside the parameter ranges: outside "
               "what the ranges give (its surface spans" in line for line in tail)
    assert any("exit 1: funnel.angle_of_repose (target) not met: simulated" in line
               and "against 60.0 deg measured, outside its tolerance of 1.0 deg" in line for line in tail)
    assert any("exit 1: soil-soil." in line and "bound of its range" in line for line in tail)   # where it stopped
    crashed = _cli(monkeypatch, ["run", write_campaign(tmp_path, DESIGN_ONLY), "--out", tmp_path / "crashed"],
                   fake_crash)
    assert crashed.exit_code == 1
    assert "exit 1: 13 runs failed as lost_particles" in crashed.output and "--retry-failed" in crashed.output


def test_status_shows_the_running_stage_and_time_left(campaign, tmp_path):
    out, seen = tmp_path / "out", []

    def watching(run_dir, timeout_s):
        if len(seen) < 6:
            seen.append(folder_state(out))
        fake_liggghts_run(run_dir, timeout_s)
        return Outcome(0, 2.0, False)
    _calibrate(campaign, out, watching)
    late = seen[-1]
    assert late["driver_running"] and late["progress"]["stage"] == "1-box_behnken"
    assert late["progress"]["planned"] == 13 and late["progress"]["done"] >= 3 and late["running"]
    from dem_calib.report.status import status_text
    text = status_text(out, late)
    assert "a dem-calib driver is running stage 1-box_behnken: 13 runs planned" in text
    assert "under a minute left" in text                # 2 s a run, 2 at once


def test_status_keeps_runs_from_before_an_edit_apart(campaign, finished, tmp_path):
    out, _ = finished
    edited = load_campaign(write_campaign(tmp_path, DESIGN_ONLY.replace("high: 0.9", "high: 0.8"), "edited.yaml"))
    _calibrate(edited, out)
    state = folder_state(out)
    assert state["runs"] == 13 and len(state["other"]) > 0
    text = CliRunner().invoke(main, ["status", str(out)]).output
    assert f"{len(state['other'])} other run folders (not asked for by the campaign's last invocation" in text


def test_status_names_an_unclassified_failure_in_words(tmp_path):
    d = tmp_path / "out" / "runs" / "k"
    d.mkdir(parents=True)
    (d / "result.json").write_text('{"responses": {}}')
    (d / "status.json").write_text('{"state": "failed"}')
    text = CliRunner().invoke(main, ["status", str(tmp_path / "out")]).output
    assert "failed k - -: unclassified: no reason recorded" in text and "None" not in text


def test_interrupted_preparations_are_cleaned_up(finished, campaign):
    out, _ = finished
    (out / "runs" / ".deadbeef.x1y2").mkdir()
    (out / "runs" / ".deadbeef.x1y2" / "in.deck").write_text("half")
    _calibrate(campaign, out)
    assert not list((out / "runs").glob(".*"))


# --- stand-in executables: what a misbehaving engine leaves -------------------------------

@pytest.mark.parametrize("behaviour,kind", [("segfault", "crash"), ("error", "input_error"),
                                             ("garbage", "parse_error"), ("partial", "parse_error")])
def test_a_misbehaving_engine_is_a_named_failure(tmp_path, behaviour, kind):
    exe = stand_in(tmp_path, behaviour)
    text = CAMPAIGN.replace("engine: {jobs: 2, timeout_s: 300}", f"engine: {{jobs: 2, timeout_s: 60, executable: {exe}, retries: 0}}")
    result = CliRunner().invoke(main, ["simulate", str(write_campaign(tmp_path, text)), "--test", "funnel",
                                       "--out", str(tmp_path / "sim")])
    assert result.exit_code == 1 and "Traceback" not in result.output
    doc = json.loads((tmp_path / "sim" / "result.json").read_text())
    assert doc["status"] == "failed" and doc["failure"] in {kind, "missing_output"}, doc
    assert problems(tmp_path / "sim") == []


def test_a_hanging_engine_times_out_and_is_tried_again_next_time(tmp_path):
    exe = stand_in(tmp_path, "hang_once")
    text = CAMPAIGN.replace("engine: {jobs: 2, timeout_s: 300}", f"engine: {{jobs: 2, timeout_s: 3, executable: {exe}}}")
    path = write_campaign(tmp_path, text)
    first = CliRunner().invoke(main, ["simulate", str(path), "--test", "funnel", "--out", str(tmp_path / "sim")])
    assert first.exit_code == 1 and "timeout" in first.output
    runs = pd.DataFrame(RunStore(tmp_path / "sim").summary()["failures"])
    assert list(runs.kind) == ["timeout"] and runs.retried_next.all()


def test_the_readme_failure_table_lists_every_kind_and_whether_it_is_tried_again():
    from dem_calib.benchtests.base import REGISTRY
    from dem_calib.execution.launcher import ENGINE_FAILURES, TRANSIENT_FAILURES
    kinds = set(ENGINE_FAILURES).union(*(t.all_failures() for t in REGISTRY.values()))
    readme = (TESTS.parent / "README.md").read_text()
    rows = dict(re.findall(r"^\| `(\w+)` \| [^|]+ \| ([^|]+) \|", readme, re.MULTILINE))
    assert kinds <= set(rows), sorted(kinds - set(rows))
    assert {k for k, again in rows.items() if again.startswith("yes")} == set(TRANSIENT_FAILURES)
