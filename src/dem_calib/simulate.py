"""One bench test of a campaign, run once: how users try a deck and tests drive one."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pydantic import ValidationError

from . import __version__
from .campaign import plausible
from .manifest import begin, write_manifest
from .materials import prime_seed
from .progress import Progress
from .campaign.schema import Campaign, PROPERTIES

from .source import CampaignError
from .execution.build import build_run
from .execution.launcher import Launcher, Outcome, thermo_state
from .execution.run import execute
from .execution.store import write_json


#: LIGGGHTS reads seeds as C ints
INT_MAX = 2**31 - 1


def max_seed_index() -> int:
    """The largest seed index whose three prime seeds LIGGGHTS accepts."""
    i = (INT_MAX - 10_006) // 900
    while prime_seed(3 * i + 2) > INT_MAX:
        i -= 1
    return i


def check_seed(seed_index: int) -> None:
    """A seed index whose derived prime seeds exceed LIGGGHTS' INT_MAX is bad input."""
    if seed_index > (top := max_seed_index()):
        raise CampaignError("--seed", None, "", f"{seed_index}: its prime seeds exceed LIGGGHTS' largest seed "
                            f"{INT_MAX}; use a seed index from 0 to {top}")


class Values(dict):
    """Parameter values of `--set`, with the warnings of implausible ones."""
    warnings: list[str]


def split_sets(campaign: Campaign, test: str, sets: dict[str, str], source: str) -> tuple[dict, dict]:
    """`--set KEY=VALUE` pairs -> (parameter values, test-setting overrides), validated."""
    if test not in campaign.tests:
        raise CampaignError(source, None, "--test", f"{test!r} is not one of {sorted(campaign.tests)}")
    values, settings = Values(), {}
    values.warnings = []
    fields = type(campaign.tests[test]).model_fields

    def judge(key, quantity, number):
        f = plausible.check(quantity, number, key)
        if f and f.level == "error":
            raise CampaignError(source, None, f"--set {key}", f.message)
        if f:
            values.warnings.append(f"{source}: --set {key}: {f.message}")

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
            judge(key, plausible.PROPERTY_QUANTITY[prop], values[key])
        else:
            if key not in fields:
                raise CampaignError(source, None, f"--set {key}", f"not a setting of test {test!r} "
                                    f"({', '.join(sorted(set(fields) - {'template'}))}) nor a parameter "
                                    "<pair>.<property>")
            settings[key] = raw
            quantity = plausible.setting_quantity(key, fields[key].description)
            if quantity:
                try:
                    number = float(raw)
                except ValueError:
                    number = None
                if number is not None:
                    judge(key, quantity, number)
    try:
        test_model = campaign.tests[test]
        typed = type(test_model).model_validate(test_model.model_dump() | settings)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise CampaignError(source, None, "--set " + ".".join(map(str, err["loc"])), err["msg"]) from None
    # as the schema types them ('1500' -> 1500); a setting at its keyless default is not dumped
    dumped = typed.model_dump(mode="json")
    return values, {k: dumped.get(k, getattr(typed, k)) for k in settings}


@dataclass(frozen=True)
class Watched:
    """A launcher whose runs say, while LIGGGHTS runs, how long they have run and where
    the deck is (`thermo_state`)."""
    launcher: Launcher
    progress: Progress
    title: str

    def run(self, run_dir: Path, timeout_s: float) -> Outcome:
        with self.progress.running(self.title, lambda: thermo_state(run_dir)):
            return self.launcher.run(run_dir, timeout_s)


def simulate_once(campaign: Campaign, test: str, values: dict, settings: dict, seed_index: int,
                  out: Path, progress: Progress | None = None) -> dict:
    """Run `test` once at `values` with `settings` overrides; write and return result.json.
    With `progress`, the run's progress is shown while LIGGGHTS runs."""
    launcher = Launcher(campaign.engine.executable, campaign.engine.mpi_ranks)
    spec = build_run(campaign, test, values, seed_index, launcher.version,
                     settings_override=settings or None)
    begin(out)
    if progress is not None:
        launcher = Watched(launcher, progress, f"simulate {test} seed {seed_index}")
    record = execute(spec, out, launcher, campaign.engine.timeout_s)
    result = {"test": test, "key": spec.key, "seed": spec.seed, "values": values, "settings": settings,
              "responses": record["responses"], "status": record["state"],
              "failure": record.get("kind"), "reason": record.get("reason"), "wall_s": record.get("wall_s")}
    write_json(Path(out) / "result.json", result)
    write_manifest(out, [Path(out) / "result.json"], test=test, dem_calib=__version__,
                   liggghts_version=spec.liggghts_version, run_keys=[spec.key])
    return result
