"""Cores shared between drivers: processes that each hold a slot never outnumber the slots."""

import subprocess
import sys
import textwrap
import threading
import time

import pytest

from dem_calib.execution.cores import ENV, core_slots, slots_setting
from dem_calib.execution.launcher import Cancelled, Launcher, _CANCEL, reset_cancel

HOLDER = textwrap.dedent("""
    import sys, time
    from dem_calib.execution.cores import core_slots
    with core_slots(int(sys.argv[1])):
        print(f"start {time.monotonic()}", flush=True)
        time.sleep(float(sys.argv[2]))
        print(f"end {time.monotonic()}", flush=True)
""")


def _spans(procs) -> list[tuple[float, float, int]]:
    out = []
    for p, ranks in procs:
        text, _ = p.communicate(timeout=60)
        (start,), (end,) = ([float(line.split()[1]) for line in text.splitlines() if line.startswith(w)]
                            for w in ("start", "end"))
        out.append((start, end, ranks))
    return out


def _most_at_once(spans) -> int:
    events = sorted([(s, r) for s, _, r in spans] + [(e, -r) for _, e, r in spans], key=lambda t: (t[0], t[1]))
    now = most = 0
    for _, d in events:
        now += d
        most = max(most, now)
    return most


def test_drivers_in_separate_processes_never_hold_more_cores_than_the_slots(tmp_path, monkeypatch):
    """Five single-rank holders and one two-rank holder from six processes on 2 slots: at
    no moment more than 2 ranks run, and the two-rank one is not starved."""
    monkeypatch.setenv(ENV, f"{tmp_path}:2")
    procs = [(subprocess.Popen([sys.executable, "-c", HOLDER, str(r), "0.3"], stdout=subprocess.PIPE, text=True), r)
             for r in (1, 1, 2, 1, 1, 1)]
    spans = _spans(procs)
    assert _most_at_once(spans) == 2


def test_threads_of_one_driver_share_the_slots_too(tmp_path, monkeypatch):
    monkeypatch.setenv(ENV, f"{tmp_path}:1")
    inside, most, lock = [0], [0], threading.Lock()

    def hold():
        with core_slots(1):
            with lock:
                inside[0] += 1
                most[0] = max(most[0], inside[0])
            time.sleep(0.05)
            with lock:
                inside[0] -= 1
    threads = [threading.Thread(target=hold) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert most[0] == 1


def test_a_wait_for_a_core_ends_on_cancel(tmp_path, monkeypatch):
    """The launcher's cancel (Ctrl-C) ends a run that is still waiting for a core, before any
    process starts."""
    monkeypatch.setenv(ENV, f"{tmp_path}:1")
    (tmp_path / "run").mkdir()
    with core_slots(1):
        threading.Timer(0.2, _CANCEL.set).start()
        try:
            with pytest.raises(Cancelled):
                Launcher("true").run(tmp_path / "run", 10)
        finally:
            reset_cancel()
    assert not (tmp_path / "run" / "stderr.txt").exists()


def test_the_setting(tmp_path):
    assert slots_setting("") is None
    assert slots_setting(f"{tmp_path}:3") == (tmp_path, 3)
    folder, n = slots_setting(str(tmp_path))
    assert folder == tmp_path and n >= 1
