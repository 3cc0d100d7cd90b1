"""The Dask executor. Fast tests: a LocalCluster whose FAKE runs (tests/fake_liggghts.py)
SIGKILL their own worker, so the retry and `worker_lost` logic meets real worker deaths.
LIGGGHTS tests: a real `dask scheduler` and `dask worker`s on loopback run a tiny campaign
through `dem-calib run --executor dask --scheduler`, once as it is and once with a worker
SIGKILLed mid-run."""

import functools
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.build import build_run
from dem_calib.execution.dask import DaskExecutor
from dem_calib.execution.store import RunStore
from fake_liggghts import FakeLauncher, fake_liggghts_run
from processes import liggghts_in

distributed = pytest.importorskip("distributed")


def kill_own_worker(run_dir: Path, timeout_s: float, marks: Path, always: frozenset = frozenset()):
    """A fake run that SIGKILLs the worker running it: at the first attempt of every run,
    and at every attempt of the runs in `always`; otherwise the fake funnel run."""
    mark = marks / run_dir.name
    if run_dir.name in always or not mark.exists():
        mark.write_text(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    with open(marks / f"{run_dir.name}.ran", "a") as fh:
        fh.write(f"{os.getpid()}\n")
    return fake_liggghts_run(run_dir, timeout_s)


def test_store_decides_retries_after_worker_deaths(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path))
    specs = [build_run(campaign, "funnel", {"soil-soil.static_friction": 0.5 + 0.1 * i}, i, "fake")
             for i in range(2)]
    root, marks = tmp_path / "out", tmp_path / "marks"
    marks.mkdir()
    doomed = specs[1].key
    runner = functools.partial(kill_own_worker, marks=marks, always=frozenset({doomed}))
    with DaskExecutor(n_workers=2, max_attempts=2) as ex:
        got = dict((s.key, r) for s, r in ex.map(specs, root, FakeLauncher(runner), 60))
        assert set(got) == {s.key for s in specs}
        once = specs[0].key         # died once, then ran to the end exactly once
        assert got[once]["state"] == "done" and not got[once]["reused"]
        assert len((marks / f"{once}.ran").read_text().split()) == 1
        assert got[doomed]["state"] == "failed" and got[doomed]["kind"] == "worker_lost"
        assert "2 times" in got[doomed]["reason"]
        assert RunStore(root).record(doomed) is None      # not recorded: the next invocation tries it
        assert not (marks / f"{doomed}.ran").exists()
        again = [r for _, r in ex.map(specs[:1], root, FakeLauncher(runner), 60)]
        assert all(r["reused"] for r in again)           # the store decides, no task at all


# -- real scheduler, real workers, real LIGGGHTS ----------------------------------------

liggghts = pytest.mark.liggghts
needs_liggghts = pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
#: 13 Box-Behnken runs of 1000 grains on a 15 mm plate (~5 s each), then one verification run
CAMPAIGN_TINY = (CAMPAIGN.replace("plate_radius: 0.02, n_particles: 1500", "plate_radius: 0.015, n_particles: 1000")
                 .replace("{kind: verify, replicates: 2, tolerance: 1.0}", "{kind: verify, replicates: 1, tolerance: 1.0}"))
SAME = ["stage", "point", "replicate", "test", "seed", "key", "status", "failure"]


class DaskProcesses:
    """A `dask scheduler` and `dask worker`s as subprocesses on loopback (free ports), the
    scheduler's retries off as the executor expects; `stop()` kills whatever is left."""

    def __init__(self, folder: Path):
        self.folder, self.workers, self.scheduler_file = folder, {}, folder / "scheduler.json"
        env = os.environ | {"DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "0"}
        self.scheduler = self._start(["scheduler", "--host", "127.0.0.1", "--port", "0",
                                      "--no-dashboard", "--scheduler-file", str(self.scheduler_file)],
                                     "scheduler", env)
        try:
            self.address = self._scheduler_address(deadline=time.monotonic() + 60)
            self.client = distributed.Client(self.address, timeout=30)
        except BaseException:
            self.client = None
            self.stop()
            raise

    def _scheduler_address(self, deadline: float) -> str:
        """The address in the scheduler file, once the scheduler has written all of it (the
        file appears before its text does)."""
        while True:
            assert self.scheduler.poll() is None and time.monotonic() < deadline, "no scheduler"
            try:
                return json.loads(self.scheduler_file.read_text())["address"]
            except (FileNotFoundError, json.JSONDecodeError, KeyError):
                time.sleep(0.1)

    def _start(self, args, name, env=None):
        log = open(self.folder / f"{name}.log", "wb")
        return subprocess.Popen([sys.executable, "-m", "dask", *args], cwd=self.folder, env=env,
                                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT)

    def start_worker(self, name: str) -> subprocess.Popen:
        """A worker process of its own (no nanny: killing it kills the worker)."""
        proc = self._start(["worker", "--scheduler-file", str(self.scheduler_file), "--name", name,
                            "--host", "127.0.0.1", "--nthreads", "1", "--resources", "cores=1",
                            "--no-nanny", "--no-dashboard"], name)
        self.workers[name] = proc
        deadline = time.monotonic() + 60
        while name not in {w["name"] for w in self.client.scheduler_info(n_workers=-1)["workers"].values()}:
            assert proc.poll() is None and time.monotonic() < deadline, f"worker {name} did not start"
            time.sleep(0.1)
        return proc

    def stop(self) -> None:
        """Workers first (they say goodbye to the scheduler), then the scheduler."""
        try:
            if self.client is not None:
                self.client.close()
        finally:
            for group in (list(self.workers.values()), [self.scheduler]):
                for proc in group:
                    if proc.poll() is None:
                        proc.terminate()
                for proc in group:
                    try:
                        proc.wait(timeout=10)
                    except subprocess.TimeoutExpired:
                        proc.kill()
                        proc.wait()


@pytest.fixture
def dask_processes(tmp_path):
    procs = DaskProcesses(tmp_path)
    try:
        yield procs
    finally:
        procs.stop()


def _dem_calib_run(campaign, out, *options):
    return [sys.executable, "-m", "dem_calib.cli", "run", str(campaign), "--out", str(out), *options]


@pytest.fixture(scope="module")
def local_reference(tmp_path_factory):
    """runs.csv of the tiny campaign through the local executor, 2 runs at once."""
    folder = tmp_path_factory.mktemp("local")
    path = write_campaign(folder, CAMPAIGN_TINY)
    result = subprocess.run(_dem_calib_run(path, folder / "out", "--jobs", "2"),
                            capture_output=True, text=True, timeout=600)
    assert result.returncode in (0, 1), result.stderr
    return pd.read_csv(folder / "out" / "runs.csv")


def _assert_same_runs(got: pd.DataFrame, want: pd.DataFrame) -> None:
    """Same runs, states and responses: a run is deterministic given its deck and seed."""
    assert (want.status == "done").sum() >= 10          # responses to compare, not only failures
    cols = SAME + sorted(c for c in want if c.startswith("resp_"))
    pd.testing.assert_frame_equal(got[cols], want[cols])


def _finished(runs_dir: Path) -> dict:
    return {p.parent.name: p.stat().st_mtime_ns for p in runs_dir.glob("[0-9a-f]*/status.json")}


def _liggghts_children(pid: int) -> list[int]:
    """LIGGGHTS processes whose parent is `pid`."""
    out = subprocess.run(["pgrep", "-x", "-P", str(pid), "liggghts"], capture_output=True, text=True).stdout
    return [int(child) for child in out.split()]


def _alive(pid: int) -> bool:
    """The process exists and is not a zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0] != "Z"
    except OSError:
        return False


@liggghts
@needs_liggghts
def test_campaign_on_dask_scheduler_equals_local_run(tmp_path, dask_processes, local_reference):
    dask_processes.start_worker("w1")
    dask_processes.start_worker("w2")
    path = write_campaign(tmp_path, CAMPAIGN_TINY)
    result = subprocess.run(_dem_calib_run(path, tmp_path / "out", "--executor", "dask",
                                           "--scheduler", dask_processes.address),
                            capture_output=True, text=True, timeout=600)
    assert result.returncode in (0, 1), result.stderr
    runs = pd.read_csv(tmp_path / "out" / "runs.csv")
    assert len(runs) == 14 and not runs.reused.any()
    _assert_same_runs(runs, local_reference)
    assert liggghts_in(tmp_path) == []


@liggghts
@needs_liggghts
def test_campaign_survives_a_killed_worker(tmp_path, dask_processes, local_reference):
    w1 = dask_processes.start_worker("w1")
    dask_processes.start_worker("w2")
    path, out = write_campaign(tmp_path, CAMPAIGN_TINY), tmp_path / "out"
    driver = subprocess.Popen(_dem_calib_run(path, out, "--executor", "dask",
                                             "--scheduler", str(dask_processes.scheduler_file)),
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 300
        while not (len(_finished(out / "runs")) >= 2 and _liggghts_children(w1.pid)):
            assert driver.poll() is None and time.monotonic() < deadline, "no run on w1"
            time.sleep(0.1)
        victims = _liggghts_children(w1.pid)
        before = _finished(out / "runs")
        w1.send_signal(signal.SIGKILL)           # mid-run: its LIGGGHTS must die with it
        w1.wait()
        deadline = time.monotonic() + 5
        while any(_alive(pid) for pid in victims):
            assert time.monotonic() < deadline, f"LIGGGHTS {victims} outlived its worker"
            time.sleep(0.1)
        dask_processes.start_worker("w3")        # a worker joins afterwards (2 runs at once again)
        _, stderr = driver.communicate(timeout=600)
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()
    assert driver.returncode in (0, 1), stderr
    assert "worker died" in stderr
    runs = pd.read_csv(out / "runs.csv")
    assert len(runs) == 14 and "worker_lost" not in set(runs.failure.dropna())
    _assert_same_runs(runs, local_reference)
    after = _finished(out / "runs")
    assert all(after[key] == mtime for key, mtime in before.items())   # no finished run ran again
    assert liggghts_in(tmp_path) == []
