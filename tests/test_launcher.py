"""The launcher kills a run's whole process tree at its timeout, and failures are classified
from exit status, log and screen. Uses a stand-in executable (a shell script), not LIGGGHTS."""

import time

import pytest

from dem_calib.execution.launcher import Launcher, Outcome, classify_failure


def _script(tmp_path, body):
    exe = tmp_path / "fake-engine"
    exe.write_text("#!/bin/sh\n" + body)
    exe.chmod(0o755)
    return str(exe)


def _alive(pid: int) -> bool:
    """Running, not a zombie waiting for a reaper (PID 1 of a container may never reap)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_timeout_kills_the_process_tree(tmp_path):
    exe = _script(tmp_path, "sleep 120 &\necho $! > child.pid\nsleep 120\n")
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    outcome = Launcher(exe).run(run_dir, timeout_s=1.0)
    # the process's own time: waiting for a free core slot (core_slots) under a loaded suite is not it
    assert outcome.timed_out and outcome.wall_s < 10
    child = int((run_dir / "child.pid").read_text())
    time.sleep(0.2)
    assert not _alive(child)  # the grandchild died with its group
    assert classify_failure(run_dir, outcome)[0] == "timeout"


def test_exit_status_and_errors_are_classified(tmp_path):
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    outcome = Launcher(_script(tmp_path, "echo 'ERROR: Unknown command: foo' > screen.txt\nexit 1\n")).run(run_dir, 10)
    assert classify_failure(run_dir, outcome) == ("input_error", "ERROR: Unknown command: foo")
    (run_dir / "screen.txt").write_text("ERROR: Lost atoms: original 10 current 9\n")
    assert classify_failure(run_dir, outcome)[0] == "lost_particles"
    (run_dir / "screen.txt").unlink()
    assert classify_failure(run_dir, Outcome(-11, 1.0, False)) == ("crash", "LIGGGHTS died of signal SIGSEGV")
    assert classify_failure(run_dir, Outcome(-9, 1.0, False))[0] == "killed"
    assert classify_failure(run_dir, Outcome(0, 1.0, False)) is None


def test_missing_executable_is_a_clear_error(tmp_path):
    from dem_calib.execution.launcher import EngineMissing
    with pytest.raises(EngineMissing, match="not found"):
        Launcher("no-such-liggghts").argv()
