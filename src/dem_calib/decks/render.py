"""Sandboxed rendering of LIGGGHTS deck templates.

A deck may only receive finite numbers and allow-listed words: LIGGGHTS can run shell
commands (`shell`) and read the environment (`getenv`), so no user text may reach it.
Every `{{ ... }}` output passes `_finalize`, undefined names are errors, and the rendered
deck is linted for commands that no template uses.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from importlib import resources

import jinja2
from jinja2.sandbox import ImmutableSandboxedEnvironment

#: words a template may print from its context (model names, yes/no)
ALLOWED_WORDS = frozenset({"epsd", "epsd2", "epsd3", "cdt", "yes", "no", "sjkr", "sjkr2",
                           "soil", "steel", "film"})

#: commands that must never appear in a rendered deck
FORBIDDEN = re.compile(r"^\s*(shell|python|include|read_restart|log|package)\b|getenv|\$\{?\s*shell",
                       re.MULTILINE)


class DeckError(ValueError):
    """A value or a deck that must not reach LIGGGHTS."""


def _finalize(value):
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise DeckError(f"non-finite number {value!r} in a deck")
        return repr(float(value))  # numpy's float64 is a float whose repr is not a number
    if isinstance(value, str) and value in ALLOWED_WORDS:
        return value
    raise DeckError(f"value {value!r} is not a number or an allowed word; decks take no text")


def _loader(package: str) -> jinja2.BaseLoader:
    def source(name: str) -> str | None:
        path = resources.files(package).joinpath("templates", name)
        return path.read_text() if path.is_file() else None
    return jinja2.FunctionLoader(source)


@lru_cache(maxsize=None)
def _environment(package: str = "dem_calib") -> jinja2.Environment:
    """The sandbox over `package`'s `templates/` (a lab's own bench tests ship theirs in
    their package), then dem_calib's, whose shared parts (`_properties.j2`) any may include."""
    loaders = [_loader(package)] + ([_loader("dem_calib")] if package != "dem_calib" else [])
    return ImmutableSandboxedEnvironment(loader=jinja2.ChoiceLoader(loaders), undefined=jinja2.StrictUndefined,
                                         finalize=_finalize, autoescape=False,
                                         keep_trailing_newline=True)


def template_names() -> list[str]:
    """Bench-test templates shipped with the package (without the .j2 suffix); a name
    starting with '_' is a part the templates include, not a bench test."""
    folder = resources.files("dem_calib").joinpath("templates")
    return sorted(p.name[:-3] for p in folder.iterdir() if p.name.endswith(".j2") and not p.name.startswith("_"))


def render(template: str, context: dict, package: str = "dem_calib") -> str:
    """Render `template` (a template name of `package`, by default a shipped one) with
    numbers and words only, then lint."""
    try:
        deck = _environment(package).get_template(f"{template}.j2").render(**context)
    except jinja2.UndefinedError as exc:
        raise DeckError(f"template {template}: {exc.message}") from None
    lint(deck)
    return deck


def lint(deck: str) -> None:
    """Refuse a deck with commands that could leave the sandbox of its run directory."""
    m = FORBIDDEN.search(deck)
    if m:
        raise DeckError(f"forbidden command in deck: {m.group(0).strip()!r}")
    for line in deck.splitlines():
        for token in line.split("#", 1)[0].split():
            if token.startswith(("/", "~")) or ".." in token:
                raise DeckError(f"path outside the run directory in deck line: {line.strip()!r}")
