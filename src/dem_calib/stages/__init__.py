"""Stages of a campaign: each kind is a `base.Stage` registered by its module; importing
the package registers every one of them, and every module an installed distribution names
under the `dem_calib.stages` entry points."""

from __future__ import annotations

import importlib
import pkgutil
from importlib.metadata import entry_points

from .base import REGISTRY, CampaignResult, Stage

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")
for _entry in entry_points(group="dem_calib.stages"):          # a lab's own stage kinds, each a module
    _entry.load()


def stages_of(campaign) -> list[Stage]:
    """The campaign's `stages:` entries as Stage objects, in order."""
    return [REGISTRY[config.kind](config, i) for i, config in enumerate(campaign.stages)]


__all__ = ["REGISTRY", "CampaignResult", "Stage", "stages_of"]
