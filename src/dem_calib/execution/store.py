"""The run store: one directory per run key under `runs/`, the campaign's source of truth.

A run directory appears only complete (written to a temporary name, then renamed), and
`status.json` / `result.json` are replaced atomically, so a kill at any moment leaves
either a finished run or one that will simply be run again. A run is finished only when
its `status.json` says so and its `result.json` matches the checksum recorded there; one
that does not is damaged and run again. Tables are caches of this.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import shutil
import tempfile
import time
from collections import Counter
from contextlib import contextmanager
from pathlib import Path

from ..manifest import atomic, campaign_sha256, problems, read_manifest
from .launcher import TRANSIENT_FAILURES
from .runspec import RunSpec

FINISHED = ("done", "failed")
#: launches of one run key, over every invocation, before a transient failure is kept
MAX_TRIES = 3
#: what a run's status.json becomes when its failure is reopened for another try
REOPENED = "reopened.json"
#: the driver's account of the stage it is in (written as runs finish; read by `status`)
PROGRESS = "progress.json"


class StoreBusy(RuntimeError):
    """Another driver holds this output folder."""


def write_text(path: Path, text: str) -> str:
    """Write `text` atomically (`manifest.atomic`, fsynced); its sha256. A failure leaves
    the old file (or none), never a part of the new one."""
    with atomic(path) as tmp:
        with open(tmp, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
    return hashlib.sha256(text.encode()).hexdigest()


def write_json(path: Path, data: dict, sort_keys: bool = True) -> str:
    """Write JSON atomically (`write_text`); keys sorted unless their order means
    something (a campaign's parameters are its factors). Returns its sha256."""
    return write_text(path, json.dumps(data, indent=2, sort_keys=sort_keys, default=float))


def read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


class RunStore:
    def __init__(self, root: Path, create: bool = True):
        """The store of output folder `root`; `create` makes `runs/` (a reader does not)."""
        self.root = Path(root)
        self.runs = self.root / "runs"
        if create:
            self.runs.mkdir(parents=True, exist_ok=True)

    def path(self, key: str) -> Path:
        return self.runs / key

    def record(self, key: str) -> dict | None:
        """The finished record of a run (status and result), or None if it is not finished
        or its result is damaged (`damage` says how)."""
        status, result, damage = self._read(key)
        if damage or status is None:
            return None
        return status | {"responses": result["responses"]}

    def damage(self, key: str) -> str | None:
        """Why a run that looks finished cannot be trusted (its status or result unreadable,
        the result not the one its status recorded), or None."""
        return self._read(key)[2]

    def _read(self, key: str) -> tuple[dict | None, dict | None, str | None]:
        """(status, result, damage) of a run; status None while it is unfinished."""
        d = self.path(key)
        if not (d / "status.json").exists():
            return None, None, None
        status = read_json(d / "status.json")
        if not isinstance(status, dict) or status.get("state") not in FINISHED:
            return None, None, "status.json is unreadable or names no finished state"
        try:
            text = (d / "result.json").read_text()
        except OSError:
            return None, None, "result.json is missing"
        want = status.get("result_sha256")
        if want is not None and hashlib.sha256(text.encode()).hexdigest() != want:
            return None, None, "result.json does not match the checksum in status.json"
        try:
            result = json.loads(text)
        except ValueError:
            result = None
        if not isinstance(result, dict) or not isinstance(result.get("responses"), dict):
            return None, None, "result.json is unreadable"
        return status, result, None

    def tries(self, key: str) -> int:
        """Launches of this run key so far (of earlier invocations, and reopened ones)."""
        d = self.path(key)
        for name in ("status.json", REOPENED):
            status = read_json(d / name)
            if isinstance(status, dict):
                return int(status.get("tries", 1))
        return 0

    def prepare(self, spec: RunSpec) -> Path:
        """A fresh run directory holding the spec's files (a stale unfinished one is redone).
        An interrupted or failed preparation leaves no folder behind."""
        final = self.path(spec.key)
        if final.exists():
            shutil.rmtree(final)
        tmp = Path(tempfile.mkdtemp(dir=self.runs, prefix=f".{spec.key}."))
        try:
            for name, text in spec.files.items():
                (tmp / name).write_text(text)
            write_json(tmp / "spec.json", spec.to_json())
            os.rename(tmp, final)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        return final

    def finish(self, key: str, state: str, responses: dict, **status) -> dict:
        """Write result.json then status.json with the result's checksum (the latter marks
        the run finished)."""
        d = self.path(key)
        sha = write_json(d / "result.json", {"responses": responses, "status": state})
        write_json(d / "status.json", {"state": state, **status, "result_sha256": sha,
                                       "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
        return self.record(key)

    def reopen(self, timeout_s: float, retry_failed: bool = False) -> list[dict]:
        """Before a driver's runs: make failed runs unfinished again where another try may
        give a result: transient failures (timeout, killed, worker lost, no space) tried
        fewer than MAX_TRIES times, a timeout under a longer `timeout_s` than it had, and
        with `retry_failed` every failure. Removes interrupted preparations. Returns what
        was reopened and why (key, kind, why)."""
        for stale in self.runs.glob(".*"):
            shutil.rmtree(stale, ignore_errors=True) if stale.is_dir() else stale.unlink(missing_ok=True)
        reopened = []
        for p in sorted(self.runs.iterdir()):
            status = read_json(p / "status.json")
            if not isinstance(status, dict) or status.get("state") != "failed":
                continue
            kind, tries = status.get("kind"), int(status.get("tries", 1))
            why = None
            if retry_failed:
                why = "--retry-failed"
            elif kind == "timeout" and float(status.get("timeout_s") or timeout_s) < timeout_s:
                why = f"engine.timeout_s is now {timeout_s:g} s (was {float(status['timeout_s']):g} s)"
            elif kind in TRANSIENT_FAILURES and tries < MAX_TRIES:
                why = f"a transient failure: try {tries + 1} of {MAX_TRIES}"
            if why:
                os.replace(p / "status.json", p / REOPENED)
                reopened.append({"key": p.name, "kind": kind, "reason": status.get("reason"), "why": why})
        return reopened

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

    def summary(self, keys: set[str] | None = None) -> dict:
        """Runs per state, failures with their reasons (and whether the next invocation
        tries them again), run folders left unfinished (being run when a driver holds the
        folder, else interrupted), damaged runs (with why; the next invocation redoes
        them), and, given the current campaign's run `keys`, the folders outside them."""
        states, failures, unfinished, damaged, other = Counter(), [], [], [], []
        for p in sorted(self.runs.iterdir()):
            if p.name.startswith(".") or not p.is_dir():
                continue
            if keys is not None and p.name not in keys:
                other.append(p.name)
                continue
            status, _, why = self._read(p.name)
            if why:
                damaged.append({"key": p.name, "why": why})
                continue
            if status is None:
                unfinished.append(p.name)
                continue
            states[status["state"]] += 1
            if status["state"] == "failed":
                spec = read_json(p / "spec.json") or {}
                kind, tries = status.get("kind"), int(status.get("tries", 1))
                failures.append({"key": p.name, "test": spec.get("test"), "kind": kind,
                                 "reason": status.get("reason"), "tries": tries,
                                 "retried_next": kind in TRANSIENT_FAILURES and tries < MAX_TRIES,
                                 "stage": (spec.get("labels") or {}).get("stage")})
        return {"states": dict(states), "failures": failures, "unfinished": unfinished, "damaged": damaged,
                "other": other, "driver_running": self.busy()}

    def write_progress(self, data: dict) -> None:
        """The driver's account of its stage (`PROGRESS`), replaced atomically."""
        write_json(self.root / PROGRESS, data)

    def progress(self) -> dict | None:
        return read_json(self.root / PROGRESS)

    def busy(self) -> bool:
        """Whether a driver holds this folder now (its lock is taken); opened read-only, so
        that a read-only folder can be looked at."""
        path = self.root / ".lock"
        if not path.exists():
            return False
        with open(path, "r") as fh:
            try:
                fcntl.flock(fh, fcntl.LOCK_SH | fcntl.LOCK_NB)
            except BlockingIOError:
                return True
            fcntl.flock(fh, fcntl.LOCK_UN)
        return False


def folder_state(root: Path) -> dict:
    """What `dem-calib status` shows of an output folder, read only: the store's summary
    split into the current campaign's runs and the others (the run keys its last
    invocation asked for, and those of its complete outputs if they are of the same
    campaign), the driver's stage while one runs, and what makes the outputs incomplete."""
    root = Path(root)
    store = RunStore(root, create=False)
    manifest, progress = read_manifest(root), store.progress()
    campaign = read_json(root / "campaign.json")
    keys = set((progress or {}).get("keys", []))
    if manifest and campaign and manifest.get("campaign_sha256") == campaign_sha256(campaign):
        keys |= set(manifest.get("run_keys", []))
    state = store.summary(keys or None)
    running = state["driver_running"]
    finished = sum(state["states"].values())
    return state | {"runs": finished + len(state["unfinished"]) + len(state["damaged"]), "finished": finished,
                    "running": state["unfinished"] if running else [],
                    "interrupted": [] if running else state["unfinished"],
                    "progress": progress if running else None, "outputs_missing": problems(root)}
