"""One driver per output folder, and `dem-calib status` on what a campaign left."""

import pytest
from click.testing import CliRunner

from campaign_text import write_campaign
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.execution.store import RunStore, StoreBusy
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from fake_liggghts import FakeLauncher, fake_crash


def test_second_driver_is_refused_while_the_first_holds_the_folder(tmp_path):
    out = tmp_path / "out"
    with RunStore(out).lock():
        with pytest.raises(StoreBusy, match="in use by another dem-calib run"):
            with RunStore(out).lock():
                pass
        result = CliRunner().invoke(main, ["run", str(write_campaign(tmp_path)), "--out", str(out)])
        assert result.exit_code == 2 and "in use by another dem-calib run" in result.output
        assert "Traceback" not in result.output
    with RunStore(out).lock():   # released: the next driver gets it
        pass


def test_status_counts_states_failures_and_unfinished_runs(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path))
    out = tmp_path / "out"
    run_campaign(campaign, out, executor=LocalExecutor(2), progress=Progress(live=False), launcher=FakeLauncher(fake_crash))
    runs = sorted(p for p in (out / "runs").iterdir() if not p.name.startswith("."))
    (runs[0] / "status.json").unlink()            # as if killed before it finished
    result = CliRunner().invoke(main, ["status", str(out)])
    assert result.exit_code == 0, result.output
    failed = len(runs) - 1
    assert f"{failed} finished runs: {failed} failed" in result.output
    assert "1 started but unfinished (the next run runs them again): " + runs[0].name in result.output
    assert result.output.count("lost_particles: ERROR: Lost atoms") == failed
    missing = CliRunner().invoke(main, ["status", str(tmp_path / "nowhere")])
    assert missing.exit_code == 2 and "no runs/ folder" in missing.output


def test_finished_runs_are_counted_done(tmp_path):
    campaign = load_campaign(write_campaign(tmp_path))
    run_campaign(campaign, tmp_path / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                 launcher=FakeLauncher())
    result = CliRunner().invoke(main, ["status", str(tmp_path / "out")])
    assert "15 finished runs: 15 done" in result.output and "failed" not in result.output
