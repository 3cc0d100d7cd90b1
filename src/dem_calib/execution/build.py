"""Campaign + parameter values + seed -> RunSpec (the rendered deck and meshes of one run).

It joins the campaign (materials, pair values, tests) to a bench test's contract; the
bench tests and `decks/` know nothing of campaigns. A `campaign` here is a validated
`schema.Campaign`, not imported: the schema builds its stage entries from the stages,
which build runs.
"""

from __future__ import annotations

from ..benchtests import bench_test
from ..benchtests.base import DeckInputs
from .runspec import RunSpec
from ..materials import prime_seed


def pair_values(campaign, values: dict[str, float]) -> dict[str, dict[str, float]]:
    """Fixed pair values with calibrated `values` (<pair>.<property>, the campaign's
    rolling convention) laid over them, all in LIGGGHTS' rolling convention."""
    pairs = campaign.pair_values()
    for key, v in values.items():
        pair, _, prop = key.rpartition(".")
        pairs[pair][prop] = campaign.to_liggghts_rolling(pair, v) if prop == "rolling_friction" else v
    return pairs


def deck_inputs(campaign, settings, values: dict[str, float], seed_index: int) -> DeckInputs:
    """What a test's deck is built from at `values` with the `seed_index`-th prime seeds."""
    names = bench_test(settings.template).roles(settings)
    return DeckInputs(names=names, materials={role: campaign.materials[m] for role, m in names.items()},
                      pair_values=pair_values(campaign, values),
                      seeds=tuple(prime_seed(3 * seed_index + i) for i in range(3)))


def build_run(campaign, test_name: str, values: dict[str, float], seed_index: int,
              liggghts_version: str, labels: dict | None = None,
              settings_override: dict | None = None) -> RunSpec:
    """The RunSpec of one bench-test run at `values` with the `seed_index`-th prime seeds."""
    settings = campaign.tests[test_name]
    if settings_override:
        settings = type(settings).model_validate(settings.model_dump() | settings_override)
    inputs = deck_inputs(campaign, settings, values, seed_index)
    return RunSpec(test=test_name, template=settings.template, files=bench_test(settings.template).files(settings, inputs),
                   settings=settings.model_dump(), seed=inputs.seeds[0], liggghts_version=liggghts_version,
                   labels=dict(labels or {}) | {"values": dict(values)})
