"""Loading a campaign file: YAML with line numbers, a measurements CSV it names, the
plausibility of every number (`plausible`) and the schema's validation, every mistake a
`CampaignError` with the file, the line and the field.

`check_campaign` collects every error of a campaign (and its CSV) in file order, with the
warnings; `load_campaign` raises the first error and attaches the warnings.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import ValidationError

from .measurements import read_measurement_rows
from .plausible import campaign_findings
from .schema import PROBLEMS_SEP, Campaign
from .source import CampaignError, field_error, read_yaml
from .upstream import take_calibrated


class CampaignErrors(CampaignError):
    """Every error of a campaign at once (the first one's file, line and field)."""

    def __init__(self, errors: list[CampaignError]):
        first = errors[0]
        self.errors = errors
        super().__init__(first.file, first.line, first.field, first.message)
        self.args = (f"{len(errors)} errors:\n" + "\n".join(str(e) for e in errors) if len(errors) > 1
                     else str(first),)

    def __str__(self) -> str:
        return self.args[0]


def load_campaign(path: str | Path) -> Campaign:
    """Read and validate a campaign file; raise the first CampaignError (file order) with
    file, line and field. The campaign's `warnings` list its implausible values."""
    campaign, errors, warnings = check_campaign(path)
    if errors:
        raise errors[0]
    campaign._warnings = warnings
    return campaign


def check_campaign(path: str | Path) -> tuple[Campaign | None, list[CampaignError], list[str]]:
    """(the campaign or None, every error in file order, every warning as
    'file:line: field: message'). An unreadable file or CSV is one error."""
    path = Path(path)
    doc, data = read_yaml(path)
    csv_path, csv_lines = None, None
    errors: list[CampaignError] = []
    if isinstance(data.get("measurements"), str):
        csv_path = path.parent / data["measurements"]
        try:
            data["measurements"], csv_lines = read_measurement_rows(csv_path)
        except CampaignError as exc:
            errors.append(exc)
            data["measurements"] = None
    if isinstance(data.get("levels"), list):
        data.setdefault("measurements", [])     # each level holds its own
    upstream_errors, upstream_warnings = take_calibrated(data, doc, path)

    def locate(loc: tuple, message: str) -> CampaignError:
        if (csv_lines is not None and len(loc) >= 2 and loc[0] == "measurements"
                and isinstance(loc[1], int) and loc[1] < len(csv_lines)):
            return CampaignError(csv_path, csv_lines[loc[1]], ".".join(map(str, loc[2:])), message)
        return field_error(path, doc, loc, message)

    findings = campaign_findings(data)
    warnings = upstream_warnings + [str(locate(loc, msg)) for level, loc, msg in findings if level == "warning"]
    flagged = [(_data_loc(data, loc), locate(loc, msg)) for level, loc, msg in findings if level == "error"]
    if errors:                                  # the CSV is unreadable: the rest cannot be checked
        return None, _in_order(errors + [e for _, e in flagged], path), warnings
    campaign = None
    try:
        campaign = Campaign.model_validate(data)
    except ValidationError as exc:
        for err in exc.errors():
            loc = tuple(err["loc"])
            for msg in err["msg"].removeprefix("Value error, ").split(PROBLEMS_SEP):
                mloc, mmsg = _model_level(msg, loc, data)
                dloc = _data_loc(data, mloc)
                if any(_overlaps(dloc, f) for f, _ in flagged):
                    continue                    # the plausibility error says it with its hint
                errors.append(locate(mloc, mmsg))
    errors += [e for _, e in flagged] + upstream_errors
    return (None if errors else campaign), _in_order(errors, path), warnings


def _in_order(errors: list[CampaignError], path: Path) -> list[CampaignError]:
    """The campaign file's errors by line, then other files' (its CSV) by line; no repeats."""
    unique = list({str(e): e for e in errors}.values())
    return sorted(unique, key=lambda e: (e.file != str(path), e.file, e.line or 0))


def _data_loc(data: Any, loc: tuple) -> tuple:
    """`loc` without the parts the data does not have (pydantic adds union tags)."""
    node, out = data, []
    for part in loc:
        if isinstance(node, dict) and part in node:
            node = node[part]
            out.append(part)
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
            out.append(part)
    return tuple(out)


def _overlaps(a: tuple, b: tuple) -> bool:
    n = min(len(a), len(b))
    return n > 0 and a[:n] == b[:n]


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
            return (section, name), rest.removeprefix(f"{name}: ")
    index, sep, after = rest.partition(": ")
    if isinstance(entries, list) and sep and index.isdigit() and int(index) < len(entries):
        field, sep, message = after.partition(": ")
        entry = entries[int(index)]
        if sep and isinstance(entry, dict) and field in entry and not isinstance(entry[field], (dict, list)):
            return (section, int(index), field), message      # 'stages: 1: tolerance: ...': its line
        if sep and isinstance(entry, dict) and isinstance(entry.get(field), list):
            inner, message = _model_level(after, (), {field: entry[field]})   # 'levels: 0: measurements: 1: ...'
            if inner:
                return (section, int(index), *inner), message
        return (section, int(index)), after
    if section == "measurements" and isinstance(entries, list):
        for i, m in enumerate(entries):
            if isinstance(m, dict) and (f"{m.get('test')!r}" in rest or f"{m.get('response')!r}" in rest):
                return (section, i), rest
    return (section,), rest
