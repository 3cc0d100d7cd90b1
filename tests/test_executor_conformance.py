"""One conformance suite that every executor passes (local process pool, Dask): each
spec comes back once with its record, a finished run is reused, a failure is recorded
with its kind, duplicates run once."""

from __future__ import annotations

import pytest

from dem_calib.execution.build import build_run
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.execution.store import RunStore

from campaign_text import write_campaign
from fake_liggghts import FakeLauncher, fake_crash


def _local():
    return LocalExecutor(2)


def _dask():
    pytest.importorskip("distributed")
    from dem_calib.execution.dask import DaskExecutor
    return DaskExecutor(n_workers=2)


EXECUTORS = {"local": _local, "dask": _dask}


@pytest.fixture(params=sorted(EXECUTORS))
def executor(request):
    ex = EXECUTORS[request.param]()
    yield ex
    getattr(ex, "close", lambda: None)()


def _specs(tmp_path, n=3):
    campaign = load_campaign(write_campaign(tmp_path))
    return [build_run(campaign, "funnel", {"soil-soil.static_friction": 0.5 + 0.1 * i}, i, "fake") for i in range(n)]


def test_every_spec_once_then_reused(executor, tmp_path):
    specs = _specs(tmp_path)
    specs = specs + specs[:1]                       # a duplicate runs once
    out = tmp_path / "out"
    got = list(executor.map(specs, out, FakeLauncher(), 60))
    assert sorted({s.key for s, _ in got}) == sorted({s.key for s in specs})
    assert all(r["state"] == "done" and "angle_of_repose" in r["responses"] for _, r in got)
    assert len(got) == 4 and {s.key for s, r in got if not r["reused"]} == {s.key for s in specs}
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("runs/*/status.json")}
    again = list(executor.map(specs, out, FakeLauncher(), 60))
    assert all(r["reused"] for _, r in again)
    assert {p: p.stat().st_mtime_ns for p in out.glob("runs/*/status.json")} == stamps   # nothing rerun
    assert RunStore(out).summary()["states"] == {"done": 3}


def test_a_failure_is_recorded_with_its_kind(executor, tmp_path):
    specs = _specs(tmp_path, 2)
    got = [r for _, r in executor.map(specs, tmp_path / "out", FakeLauncher(fake_crash), 60)]
    assert [r["state"] for r in got] == ["failed", "failed"]
    assert {r["kind"] for r in got} == {"lost_particles"} and all("Lost atoms" in r["reason"] for r in got)
