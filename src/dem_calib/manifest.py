"""outputs.json, the manifest of an output folder, and atomic writes of its files.

The manifest is written last, after every output: each file with its size and sha256,
the campaign's hash, the versions and the run keys the outputs rest on. It is removed
before a command starts writing, so a folder without it (or whose files differ from it)
is incomplete: a kill, a full disk or a Ctrl-C came in between. Every output is written
to a temporary name beside it and renamed, so no file is ever half of itself.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

MANIFEST = "outputs.json"
#: the prefix of a file being written (`atomic`); such files left by a kill are removed by `begin`
PARTIAL = ".partial-"


class Incomplete(ValueError):
    """An output folder whose outputs are not whole (what is missing is said)."""


@contextmanager
def atomic(path: Path):
    """A temporary path beside `path` (same suffix, so writers that go by it still work),
    renamed to `path` when the block ends without an error, removed otherwise."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f"{PARTIAL}{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def campaign_sha256(data: dict) -> str:
    """sha256 of a campaign as JSON (`model_dump(mode="json")`, keys sorted): which
    campaign an output comes from."""
    blob = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def begin(out: Path) -> None:
    """Mark `out` incomplete until `write_manifest` (a command is about to write it), and
    remove what a killed writer left half-written."""
    out = Path(out)
    (out / MANIFEST).unlink(missing_ok=True)
    for partial in [*out.glob(f"{PARTIAL}*"), *out.glob(f"figures/{PARTIAL}*")]:
        partial.unlink(missing_ok=True)


def write_manifest(out: Path, files: list[Path], **about) -> Path:
    """outputs.json for `files` (paths in `out`), with `about` (campaign hash, versions,
    run keys); written last, atomically."""
    out = Path(out)
    entries = {}
    for f in sorted({Path(f) for f in files}):
        if f.is_file():
            entries[f.relative_to(out).as_posix()] = {"size": f.stat().st_size, "sha256": sha256(f)}
    doc = {"files": entries, **about, "written_at": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    path = out / MANIFEST
    with atomic(path) as tmp:
        tmp.write_text(json.dumps(doc, indent=2, sort_keys=True))
    return path


def read_manifest(out: Path) -> dict | None:
    try:
        doc = json.loads((Path(out) / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) and isinstance(doc.get("files"), dict) else None


def problems(out: Path, names: tuple[str, ...] = ()) -> list[str]:
    """What makes `out`'s outputs incomplete (empty when whole): no manifest, or a file
    it lists missing or changed; `names` (relative paths) must also be listed."""
    out = Path(out)
    doc = read_manifest(out)
    if doc is None:
        return [f"no {MANIFEST}: its outputs were never completely written (the command was "
                "interrupted, the disk filled, or it is being written now)"]
    found = []
    for name in names:
        if name not in doc["files"]:
            found.append(f"{name}: not among the outputs {MANIFEST} lists")
    for name, entry in sorted(doc["files"].items()):
        f = out / name
        if not f.is_file():
            found.append(f"{name}: missing")
        elif f.stat().st_size != entry.get("size"):
            found.append(f"{name}: {f.stat().st_size} bytes, {MANIFEST} says {entry.get('size')}")
        elif sha256(f) != entry.get("sha256"):
            found.append(f"{name}: changed since it was written (sha256 differs from {MANIFEST})")
    return found


def require_whole(out: Path, names: tuple[str, ...] = (), what: str = "") -> None:
    """Incomplete (naming `out` and what is missing) unless `out`'s outputs are whole."""
    found = problems(out, names)
    if found:
        raise Incomplete(f"{out}: incomplete outputs{what}: " + "; ".join(found)
                         + "; run the command that wrote it again (finished runs are reused)")
