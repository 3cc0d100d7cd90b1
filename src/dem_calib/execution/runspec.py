"""RunSpec: everything that decides a run's result, and its content hash (the run key)."""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field


@dataclass(frozen=True)
class RunSpec:
    """One LIGGGHTS run: its rendered input files, the bench test to parse it with, and
    the values that produced it. The key hashes the files, the test, its settings, the
    seed and the LIGGGHTS version; `labels` (factor values, stage) do not enter the key."""
    test: str                     # bench-test name in the campaign
    template: str                 # bench-test template, names the parser
    files: dict[str, str]         # file name -> content; "in.deck" is the input script
    settings: dict                # the bench test's settings (for the parser)
    seed: int
    liggghts_version: str
    labels: dict = field(default_factory=dict, compare=False)

    @property
    def key(self) -> str:
        blob = json.dumps({"test": self.template, "files": self.files, "settings": self.settings,
                           "seed": self.seed, "version": self.liggghts_version}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def to_json(self) -> dict:
        d = asdict(self)
        d.pop("files")
        return d | {"key": self.key, "files": sorted(self.files)}
