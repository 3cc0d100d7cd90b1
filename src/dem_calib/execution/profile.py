"""How LIGGGHTS runs on this machine (its executable, MPI ranks, runs at once, timeout): a
profile apart from the campaign, which says what to compute. A campaign's `engine` gives
the defaults; a profile file (`DEM_CALIB_PROFILE`, else ~/.config/dem-calib/profile.yaml:
an `engine:` mapping of these fields) overrides them, and environment variables override
the file. None of these is part of the campaign's identity (its sha256) or of a run's key.
"""

from __future__ import annotations

import os
from pathlib import Path

from pydantic import ValidationError

from ..source import CampaignError, field_error, read_yaml

#: the engine settings that say how to run, not what: a profile may set them
MACHINE_FIELDS = ("executable", "mpi_ranks", "jobs", "timeout_s")
#: the environment variable of each
ENVIRONMENT = {f"DEM_CALIB_{name.upper()}": name for name in MACHINE_FIELDS}


def profile_path(environ=os.environ) -> Path | None:
    """The profile file in use: DEM_CALIB_PROFILE (which must exist), else
    $XDG_CONFIG_HOME/dem-calib/profile.yaml (~/.config by default) where it exists."""
    named = environ.get("DEM_CALIB_PROFILE")
    if named:
        return Path(named)
    config = Path(environ.get("XDG_CONFIG_HOME") or Path(environ.get("HOME", "~")).expanduser() / ".config")
    default = config / "dem-calib" / "profile.yaml"
    return default if default.is_file() else None


def _profile(environ) -> tuple[dict, object]:
    """(the profile file's machine settings, a maker of errors at their lines); ({}, None)
    without a profile."""
    path = profile_path(environ)
    if path is None:
        return {}, None
    if not path.is_file():
        raise CampaignError(path, None, "", "no such profile file (DEM_CALIB_PROFILE names it)")
    doc, data = read_yaml(path, "profile file")
    extra = sorted(set(data) - {"engine"}) if isinstance(data, dict) else []
    given = data.get("engine") if isinstance(data, dict) else None
    if not isinstance(given, dict) or extra:
        raise CampaignError(path, None, extra[0] if extra else "engine",
                            f"a profile holds one mapping, engine: {{{', '.join(MACHINE_FIELDS)}}}")
    at = lambda loc, msg: field_error(path, doc, ("engine", *loc), msg)  # noqa: E731
    for key in given:
        if key not in MACHINE_FIELDS:
            raise at((key,), f"not a machine setting; one of {', '.join(MACHINE_FIELDS)} "
                     "(the others say what to compute: they stay in the campaign)")
    return given, at


def with_machine(campaign, environ=os.environ):
    """`campaign` with its engine's machine fields taken from the profile file and the
    environment where they set them; a bad value is a CampaignError naming the file, line
    and field, or the variable."""
    Engine = type(campaign.engine)            # the schema's model, without importing the schema
    engine = campaign.engine.model_dump()
    given, at = _profile(environ)
    _check(Engine, engine, given, at)
    engine |= given
    given = {field: environ[var] for var, field in ENVIRONMENT.items() if environ.get(var)}
    var = {field: var for var, field in ENVIRONMENT.items()}
    _check(Engine, engine, given, lambda loc, msg: CampaignError(var[loc[0]], None, "", msg))
    return campaign.model_copy(update={"engine": Engine.model_validate(engine | given)})


def sets_executable(environ=os.environ) -> bool:
    """Whether the profile or the environment names the executable (then the campaign's
    is not the one that runs)."""
    return bool(environ.get("DEM_CALIB_EXECUTABLE")) or "executable" in _profile(environ)[0]


def _check(model, engine: dict, given: dict, error) -> None:
    try:
        model.model_validate(engine | given)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise error(tuple(str(p) for p in err["loc"]), err["msg"]) from None
