"""The run store: one directory per run key under `runs/`, the campaign's source of truth.

A run directory appears only complete (written to a temporary name, then renamed), and
`status.json` / `result.json` are replaced atomically, so a kill at any moment leaves
either a finished run or one that will simply be run again. Tables are caches of this.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import tempfile
from collections import Counter
from contextlib import contextmanager
from pathlib import Path

from .runspec import RunSpec

FINISHED = ("done", "failed")


class StoreBusy(RuntimeError):
    """Another driver holds this output folder."""


def write_json(path: Path, data: dict, sort_keys: bool = True) -> None:
    """Write JSON atomically (temporary file in the same folder, fsync, rename); keys
    sorted unless their order means something (a campaign's parameters are its factors)."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w") as fh:
        json.dump(data, fh, indent=2, sort_keys=sort_keys, default=float)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


class RunStore:
    def __init__(self, root: Path):
        self.root = Path(root)
        self.runs = self.root / "runs"
        self.runs.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.runs / key

    def record(self, key: str) -> dict | None:
        """The finished record of a run (status and result), or None if not finished."""
        status = read_json(self.path(key) / "status.json")
        if not status or status.get("state") not in FINISHED:
            return None
        return status | {"responses": (read_json(self.path(key) / "result.json") or {}).get("responses", {})}

    def prepare(self, spec: RunSpec) -> Path:
        """A fresh run directory holding the spec's files (a stale unfinished one is redone)."""
        final = self.path(spec.key)
        if final.exists():
            shutil.rmtree(final)
        tmp = Path(tempfile.mkdtemp(dir=self.runs, prefix=f".{spec.key}."))
        for name, text in spec.files.items():
            (tmp / name).write_text(text)
        write_json(tmp / "spec.json", spec.to_json())
        os.rename(tmp, final)
        return final

    def finish(self, key: str, state: str, responses: dict, **status) -> dict:
        """Write result.json then status.json (the latter marks the run finished)."""
        d = self.path(key)
        write_json(d / "result.json", {"responses": responses, "status": state})
        write_json(d / "status.json", {"state": state, **status})
        return self.record(key)

    def specs(self) -> list[dict]:
        """spec.json of every run directory (the index can always be rebuilt from these)."""
        return [s for p in sorted(self.runs.iterdir()) if not p.name.startswith(".")
                and (s := read_json(p / "spec.json"))]

    @contextmanager
    def lock(self):
        """Hold the folder for one driver; a second one gets StoreBusy at once."""
        fh = open(self.root / ".lock", "a+")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            holder = fh.read().strip() or "?"
            fh.close()
            raise StoreBusy(f"{self.root} is in use by another dem-calib run (pid {holder}); "
                            "wait for it or use another --out") from None
        fh.seek(0)
        fh.truncate()
        fh.write(str(os.getpid()))
        fh.flush()
        try:
            yield self
        finally:
            fh.close()

    def summary(self) -> dict:
        """Runs per state, failures with their reasons, run folders left unfinished (being
        run when a driver holds the folder, else interrupted), and run folders whose
        status.json is damaged (unreadable, or no known state)."""
        states, failures, unfinished, damaged = Counter(), [], [], []
        for p in sorted(self.runs.iterdir()):
            if p.name.startswith(".") or not p.is_dir():
                continue
            if not (p / "status.json").exists():
                unfinished.append(p.name)
                continue
            status = read_json(p / "status.json")
            if not isinstance(status, dict) or status.get("state") not in FINISHED:
                damaged.append(p.name)
                continue
            states[status["state"]] += 1
            if status["state"] == "failed":
                spec = read_json(p / "spec.json") or {}
                failures.append({"key": p.name, "test": spec.get("test"), "kind": status.get("kind"),
                                 "reason": status.get("reason"),
                                 "stage": (spec.get("labels") or {}).get("stage")})
        return {"states": dict(states), "failures": failures, "unfinished": unfinished, "damaged": damaged,
                "driver_running": self.busy()}

    def busy(self) -> bool:
        """Whether a driver holds this folder now (its lock is taken)."""
        path = self.root / ".lock"
        if not path.exists():
            return False
        with open(path, "a+") as fh:
            try:
                fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                return True
            fcntl.flock(fh, fcntl.LOCK_UN)
        return False
