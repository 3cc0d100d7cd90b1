"""The stage conformance suite (`dem_calib.testing`) on every registered stage kind, run
through the FAKE LIGGGHTS: a new stage gets these checks by being registered (a Stage
subclass with its `Config`, in its own module)."""

from __future__ import annotations

import pytest

from dem_calib.campaign.schema import STAGE_KINDS
from dem_calib.stages import REGISTRY
from dem_calib.testing import stage_checks
from dem_calib.testing.stages import chain

from fake_liggghts import FakeLauncher

KINDS = sorted(REGISTRY)


@pytest.mark.parametrize("check", [c for kind in KINDS for c in stage_checks(kind, FakeLauncher())], ids=str)
def test_stage_conforms(check, tmp_path):
    check(tmp_path)


def test_the_registry_is_the_schemas_stage_kinds_and_chains_follow_the_declarations():
    assert set(KINDS) == set(STAGE_KINDS)
    assert chain("loop") == ["box_behnken", "verify"] and chain("steepest_ascent") == ["plackett_burman"]
    assert chain("plackett_burman") == [] and chain("advise") == ["box_behnken", "verify"]
