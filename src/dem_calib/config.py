"""Loading a campaign file: YAML with line numbers, a measurements CSV it names, and the
schema's validation, every mistake a `CampaignError` with the file, the line and the field."""

from __future__ import annotations

from pathlib import Path

from pydantic import ValidationError

from .measurements import read_measurements
from .schema import Campaign
from .source import field_error, read_yaml


def load_campaign(path: str | Path) -> Campaign:
    """Read and validate a campaign file; raise CampaignError with file, line and field."""
    path = Path(path)
    doc, data = read_yaml(path)
    if isinstance(data.get("measurements"), str):
        data["measurements"] = read_measurements(path.parent / data["measurements"])
    try:
        return Campaign.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = tuple(err["loc"])
        msg = err["msg"].removeprefix("Value error, ")
        loc, msg = _model_level(msg, loc, data)
        raise field_error(path, doc, loc, msg) from None


def _model_level(msg: str, loc: tuple, data: dict) -> tuple[tuple, str]:
    """Model-level messages start with '<section>: <name>': point the loc at that entry."""
    if loc:
        return loc, msg
    section, sep, rest = msg.partition(": ")
    if not sep or section not in Campaign.model_fields:
        return loc, msg
    entries = data.get(section)
    names = list(entries) if isinstance(entries, dict) else []
    for name in names:
        if f"{name!r}" in rest or rest.startswith(f"{name}:"):
            return (section, name), rest
    index, sep, after = rest.partition(": ")
    if isinstance(entries, list) and sep and index.isdigit() and int(index) < len(entries):
        return (section, int(index)), after
    if section == "measurements" and isinstance(entries, list):
        for i, m in enumerate(entries):
            if isinstance(m, dict) and (f"{m.get('test')!r}" in rest or f"{m.get('response')!r}" in rest):
                return (section, i), rest
    return (section,), rest
