"""Bench tests: each module declares one `base.BenchTest` (settings model, responses with
units, deck builder and parser); importing the package registers every one of them, and
every module that an installed distribution names under the `dem_calib.bench_tests` entry
points (a lab's own device, its template in its package's `templates/`).

A bench test never launches anything: it says what to write into a run directory and
what to read back from it, as ASE's file-I/O calculators do.
"""

from __future__ import annotations

import importlib
import pkgutil
from importlib.metadata import entry_points
from typing import Annotated, Union

from pydantic import Field

from .base import REGISTRY, BenchTest

for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")
for _entry in entry_points(group="dem_calib.bench_tests"):     # a lab's own devices, each a module
    _entry.load()

#: the settings model of any registered test, told apart by its `template`
SETTINGS_MODELS = Annotated[Union[tuple(t.Settings for t in REGISTRY.values())], Field(discriminator="template")]


def bench_test(template: str) -> BenchTest:
    """The registered bench test of a template name."""
    return REGISTRY[template]


def responses_of(template: str) -> list[str]:
    """Names of the responses a bench test reports."""
    return list(REGISTRY[template].responses)


def response_unit(campaign, test: str, response: str) -> str:
    """The unit of a campaign test's response ('1' when unknown)."""
    try:
        return REGISTRY[campaign.tests[test].template].responses.get(response, "1")
    except (KeyError, ValueError):
        return "1"
