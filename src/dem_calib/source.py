"""User files read with their line numbers (YAML through ruamel's round-trip nodes), and
the error that names the file, the line and the field of a mistake.

Every mistake in a campaign, measurement or study file becomes a `CampaignError`, so the
command line can print one clear message and exit with status 2.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict
from ruamel.yaml import YAML
from ruamel.yaml.constructor import DuplicateKeyError
from ruamel.yaml.error import MarkedYAMLError, YAMLError


class CampaignError(Exception):
    """A user mistake in a campaign or measurement file."""

    def __init__(self, file: str | Path, line: int | None, field: str, message: str):
        self.file, self.line, self.field, self.message = str(file), line, field, message
        where = f"{self.file}:{line}" if line else self.file
        super().__init__(f"{where}: {field}: {message}" if field else f"{where}: {message}")


class Strict(BaseModel):
    """A model of a user file's section: unknown keys are errors, values are frozen."""
    model_config = ConfigDict(extra="forbid", frozen=True)


def _yaml() -> YAML:
    y = YAML(typ="rt")
    y.allow_duplicate_keys = False
    return y


def _line_of(doc: Any, loc: tuple) -> int | None:
    """1-based line of the deepest node of `loc` that exists in the YAML document."""
    node, line = doc, None
    for part in loc:
        try:
            if hasattr(node, "lc") and isinstance(part, str) and part in node:
                line = node.lc.key(part)[0] + 1
            elif hasattr(node, "lc") and isinstance(part, int) and 0 <= part < len(node):
                line = node.lc.item(part)[0] + 1
            else:
                continue
            node = node[part]
        except (KeyError, IndexError, TypeError, AttributeError):
            continue
    if line is None and hasattr(doc, "lc"):
        line = doc.lc.line + 1
    return line


def read_yaml(path: str | Path, what: str = "campaign file") -> tuple[Any, dict]:
    """The YAML document of `path` (ruamel nodes, which know their lines) and its plain
    data; unreadable files and syntax errors raise CampaignError."""
    path = Path(path)
    text = decode_text(path, what)
    try:
        doc = _yaml().load(text)
    except DuplicateKeyError as exc:
        mark = exc.problem_mark
        raise CampaignError(path, mark.line + 1 if mark else None, "",
                            f"duplicate key: {exc.problem}") from None
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        if mark and "'\\t'" in str(exc.problem):
            raise CampaignError(path, mark.line + 1, "", f"a tab at column {mark.column + 1}: "
                                "use spaces, not tabs, to indent YAML") from None
        raise CampaignError(path, mark.line + 1 if mark else None, "",
                            f"YAML syntax error: {exc.problem or exc.context}") from None
    except YAMLError as exc:            # e.g. a control character: a binary or mis-encoded file
        mark = getattr(exc, "mark", None) or getattr(exc, "problem_mark", None)
        line = getattr(mark, "line", None)
        raise CampaignError(path, line + 1 if isinstance(line, int) else None, "",
                            f"not readable as YAML: {exc}") from None
    if not isinstance(doc, dict):
        raise CampaignError(path, 1, "", f"the {what} is empty or not a mapping of sections")
    return doc, _plain(doc)


def decode_text(path: Path, what: str) -> str:
    """A user file's text (UTF-8, a byte-order mark allowed); another encoding is a
    CampaignError naming the line of the first byte that is not UTF-8."""
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise CampaignError(path, None, "", f"cannot read {what}: {exc.strerror}") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        byte = raw[exc.start]
        guess = raw[exc.start:exc.start + 1].decode("latin-1")
        raise CampaignError(path, line, "", f"the {what} is not UTF-8 text (byte 0x{byte:02x}, {guess!r} in "
                            "Latin-1/Windows-1252): save it as UTF-8") from None


def field_error(path: str | Path, doc: Any, loc: tuple, message: str) -> CampaignError:
    """A CampaignError at the YAML line of field `loc` (a pydantic error location)."""
    return CampaignError(path, _line_of(doc, loc), ".".join(str(p) for p in loc), message)


def _plain(node: Any) -> Any:
    """ruamel round-trip nodes to plain dicts and lists."""
    if isinstance(node, dict):
        return {str(k): _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node
