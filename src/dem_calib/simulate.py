"""One bench test of a campaign, run once: how users try a deck and tests drive one."""

from __future__ import annotations

from pathlib import Path

from pydantic import ValidationError

from .schema import Campaign, PROPERTIES

from .source import CampaignError
from .build import build_run
from .execution.launcher import Launcher
from .execution.run import execute
from .execution.store import write_json


def split_sets(campaign: Campaign, test: str, sets: dict[str, str], source: str) -> tuple[dict, dict]:
    """`--set KEY=VALUE` pairs -> (parameter values, test-setting overrides), validated."""
    if test not in campaign.tests:
        raise CampaignError(source, None, "--test", f"{test!r} is not one of {sorted(campaign.tests)}")
    values, settings = {}, {}
    for key, raw in sets.items():
        pair, _, prop = key.rpartition(".")
        if pair:
            if pair not in campaign.interactions or prop not in PROPERTIES:
                raise CampaignError(source, None, f"--set {key}", "a parameter must be <pair>.<property> "
                                    f"with a pair of {sorted(campaign.interactions)}")
            try:
                values[key] = float(raw)
            except ValueError:
                raise CampaignError(source, None, f"--set {key}", f"not a number: {raw!r}") from None
        else:
            settings[key] = raw
    try:
        test_model = campaign.tests[test]
        type(test_model).model_validate(test_model.model_dump() | settings)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise CampaignError(source, None, "--set " + ".".join(map(str, err["loc"])), err["msg"]) from None
    return values, settings


def simulate_once(campaign: Campaign, test: str, values: dict, settings: dict, seed_index: int,
                  out: Path) -> dict:
    """Run `test` once at `values` with `settings` overrides; write and return result.json."""
    launcher = Launcher(campaign.engine.executable, campaign.engine.mpi_ranks)
    spec = build_run(campaign, test, values, seed_index, launcher.version,
                     settings_override=settings or None)
    record = execute(spec, out, launcher, campaign.engine.timeout_s)
    result = {"test": test, "key": spec.key, "seed": spec.seed, "values": values, "settings": settings,
              "responses": record["responses"], "status": record["state"],
              "failure": record.get("kind"), "reason": record.get("reason"), "wall_s": record.get("wall_s")}
    write_json(Path(out) / "result.json", result)
    return result
