"""How LIGGGHTS runs here comes from a profile as well as the campaign (ASE's split of how
to run a code from what to compute): the profile file and the environment override the
campaign's machine settings, bad values are refused at their line or variable, and none
of them changes the campaign's sha256 or a run's key."""

import pytest
from click.testing import CliRunner

from dem_calib.execution.build import build_run
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.profile import with_machine
from dem_calib.report.material import campaign_hash
from dem_calib.source import CampaignError

from campaign_text import CAMPAIGN, write_campaign


def test_profile_file_then_environment_override_the_campaign(tmp_path):
    c = load_campaign(write_campaign(tmp_path))
    profile = tmp_path / "profile.yaml"
    profile.write_text("engine: {mpi_ranks: 4, jobs: 3, executable: /opt/liggghts/lmp}\n")
    here = with_machine(c, {"DEM_CALIB_PROFILE": str(profile), "DEM_CALIB_JOBS": "5"})
    assert (here.engine.mpi_ranks, here.engine.jobs, here.engine.executable) == (4, 5, "/opt/liggghts/lmp")
    assert here.engine.timeout_s == c.engine.timeout_s and here.engine.seed_set == c.engine.seed_set
    assert with_machine(c, {"HOME": str(tmp_path)}).engine == c.engine         # nothing set: the campaign's


def test_the_machine_is_not_the_campaigns_identity(tmp_path):
    c = load_campaign(write_campaign(tmp_path))
    here = with_machine(c, {"DEM_CALIB_MPI_RANKS": "8", "DEM_CALIB_TIMEOUT_S": "60"})
    assert campaign_hash(here) == campaign_hash(c)
    seeds = c.model_copy(update={"engine": c.engine.model_copy(update={"seed_set": 2})})
    assert campaign_hash(seeds) != campaign_hash(c)                    # other seeds: another computation
    assert build_run(here, "funnel", {}, 0, "v").key == build_run(c, "funnel", {}, 0, "v").key


@pytest.mark.parametrize("text,where", [
    ("engine:\n  jobs: 0\n", "profile.yaml:2: engine.jobs"),
    ("engine:\n  seed_set: 2\n", "profile.yaml:2: engine.seed_set: not a machine setting"),
    ("jobs: 2\n", "profile.yaml: jobs: a profile holds one mapping"),
])
def test_a_bad_profile_is_refused_at_its_line(tmp_path, text, where):
    profile = tmp_path / "profile.yaml"
    profile.write_text(text)
    with pytest.raises(CampaignError) as err:
        with_machine(load_campaign(write_campaign(tmp_path)), {"DEM_CALIB_PROFILE": str(profile)})
    assert where in str(err.value)


def test_validate_refuses_a_bad_environment_value_without_a_traceback(tmp_path, monkeypatch):
    monkeypatch.setenv("DEM_CALIB_MPI_RANKS", "two")
    result = CliRunner().invoke(main, ["validate", str(write_campaign(tmp_path))])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "DEM_CALIB_MPI_RANKS: Input should be a valid integer" in result.output
