"""Loading a campaign file: YAML with line numbers, a measurements CSV it names, the
plausibility of every number (`plausible`) and the schema's validation, every mistake a
`CampaignError` with the file, the line and the field.

`check_campaign` collects every error of a campaign (and its CSV) in file order, with the
warnings; `load_campaign` raises the first error and attaches the warnings.
"""

from __future__ import annotations

import difflib
import types
import typing
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ..benchtests.geometry import geometry_findings
from ..measurements import read_measurement_rows
from .plausible import campaign_findings
from .schema import PATTERN_WORDS, PROBLEMS_SEP, Campaign
from ..source import CampaignError, field_error, read_yaml
from .chained import take_calibrated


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

    marked = _marked_lines(path)
    if csv_path is not None and field_error(path, doc, ("measurements",), "").line in marked:
        marked.add(None)                        # `measurements: FILE  # dem-calib: plausible`: every row
    found = [(level, loc, locate(loc, msg)) for level, loc, msg in campaign_findings(data)]
    found = [(level, loc, e) for level, loc, e in found     # a slip on a marked line is meant
             if not (level == "slip" and (e.line in marked if e.file == str(path) else None in marked))]
    found = [(level, loc, _meant_how(e, path) if level == "slip" else e) for level, loc, e in found]
    warnings = upstream_warnings + [str(e) for level, _, e in found if level == "warning"]
    flagged = [(_data_loc(data, loc), e) for level, loc, e in found if level != "warning"]
    if errors:                                  # the CSV is unreadable: the rest cannot be checked
        return None, _in_order(errors + [e for _, e in flagged], path), warnings
    campaign = None
    schema_locs: list[tuple] = []

    def add(msg: str, loc: tuple, lenient: bool = False) -> None:
        mloc, mmsg = _model_level(msg, loc, data)
        dloc = _data_loc(data, mloc)
        if any(_overlaps(dloc, f) for f, _ in flagged):
            return                              # the plausibility error says it with its hint
        if lenient and (any(_overlaps(dloc, f) for f in schema_locs)
                        or any(f"{f[1]!r}" in msg for f in schema_locs if f[:1] == ("tests",) and len(f) > 1)):
            return                              # about an entry whose schema error is said
        errors.append(locate(_field_loc(data, mloc), mmsg))
        schema_locs.append(dloc)

    try:
        campaign = Campaign.model_validate(data)
    except ValidationError as exc:
        for err in exc.errors():
            for msg in _message(err).split(PROBLEMS_SEP):
                add(msg, tuple(err["loc"]))
        if all(err["loc"] for err in exc.errors()):   # field errors: the model-level checks did not run
            for msg in Campaign.lenient_of(data).problems(lenient=True):
                add(msg, (), lenient=True)
    else:
        warnings += [str(locate(loc, msg)) for loc, msg in campaign.unused() + campaign.blind()
                     + geometry_findings(campaign)]
    errors += [e for _, e in flagged] + upstream_errors
    return (None if errors else campaign), _in_order(errors, path), _in_order_text(warnings, path)


#: a campaign line ending in this comment holds values meant although a unit slip would explain them
PLAUSIBLE_MARK = "# dem-calib: plausible"


def _meant_how(e: CampaignError, path: Path) -> CampaignError:
    """A slip's error, saying how to keep the value if it is meant."""
    where = f"line {e.line}" if e.file == str(path) else f"the `measurements:` line of {path.name}"
    return CampaignError(e.file, e.line, e.field, f"{e.message} (if the value is meant, end {where} "
                         f"with '{PLAUSIBLE_MARK}')")


def _marked_lines(path: Path) -> set[int | None]:
    """1-based lines of the campaign file that carry PLAUSIBLE_MARK."""
    text = path.read_text(encoding="utf-8-sig", errors="replace")
    return {i for i, line in enumerate(text.splitlines(), 1) if PLAUSIBLE_MARK in line}


def _message(err: dict) -> str:
    """A pydantic error in words: an unknown key with the valid ones, a pattern as its rule."""
    if err["type"] == "extra_forbidden":
        key, keys = err["loc"][-1], _valid_keys(tuple(err["loc"]))
        if keys is None:
            return f"unknown key {key!r}"
        close = difflib.get_close_matches(str(key), keys, n=1)
        return (f"unknown key {key!r}" + (f" (did you mean {close[0]!r}?)" if close else "")
                + f"; valid keys: {', '.join(keys)}")
    if err["type"] == "string_pattern_mismatch":
        pattern = err.get("ctx", {}).get("pattern")
        return f"{err['input']!r} must be {PATTERN_WORDS.get(pattern, f'of the pattern {pattern}')}"
    return err["msg"].removeprefix("Value error, ")


def _valid_keys(loc: tuple) -> list[str] | None:
    """The keys the model at `loc` (a pydantic error location, union tags included; its
    last part the key) takes, or None when the walk does not reach a model."""
    t: Any = Campaign
    parts = list(loc[:-1])
    tag_field = None
    while True:
        while typing.get_origin(t) is typing.Annotated:
            tag_field = next((m.discriminator for m in t.__metadata__ if getattr(m, "discriminator", None)), tag_field)
            t = typing.get_args(t)[0]
        origin = typing.get_origin(t)
        if isinstance(t, type) and issubclass(t, BaseModel):
            if not parts:
                return list(t.model_fields)
            part = parts.pop(0)
            if part not in t.model_fields:
                return None
            t = t.model_fields[part].annotation
        elif origin in (dict, list) and parts:
            parts.pop(0)
            t = typing.get_args(t)[-1]
        elif origin in (typing.Union, types.UnionType):
            members = [m for m in typing.get_args(t) if m is not type(None)]
            if len(members) > 1:                # a tagged union: the next part is the tag
                tag = parts.pop(0) if parts else None
                members = [m for m in members if isinstance(m, type) and issubclass(m, BaseModel)
                           and tag_field in m.model_fields
                           and tag in typing.get_args(m.model_fields[tag_field].annotation)]
            if len(members) != 1:
                return None
            t = members[0]
        else:
            return None


def _field_loc(data: Any, loc: tuple) -> tuple:
    """`loc` as the file has it: the union tags pydantic adds left out (every part the data
    has, and the last, which may be a missing key)."""
    if not loc:
        return loc
    head = _data_loc(data, loc[:-1])
    node = data
    for part in head:
        node = node[part]
    tag = isinstance(node, dict) and loc[-1] not in node and loc[-1] in node.values()
    return head if tag else (*head, loc[-1])


def _in_order_text(warnings: list[str], path: Path) -> list[str]:
    """Warnings ('file:line: ...') of the campaign file by line, then the others; no repeats."""
    def key(w: str):
        file, _, rest = w.partition(":")
        line = rest.partition(":")[0]
        return (file != str(path), file, int(line) if line.isdigit() else 0)
    return sorted(dict.fromkeys(warnings), key=key)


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
