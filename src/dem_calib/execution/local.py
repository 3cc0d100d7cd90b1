"""Local executor: up to `jobs` runs at once, each a LIGGGHTS subprocess (its own group)."""

from __future__ import annotations

from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from pathlib import Path
from typing import Iterable, Iterator

from .launcher import Launcher, kill_all, reset_cancel
from .run import execute
from .runspec import RunSpec


class LocalExecutor:
    def __init__(self, jobs: int):
        self.jobs = jobs

    def map(self, specs: Iterable[RunSpec], root: Path, launcher: Launcher,
            timeout_s: float) -> Iterator[tuple[RunSpec, dict]]:
        """Yield (spec, record) as runs finish; on interrupt, running trees are killed
        by their launchers and nothing unfinished is recorded."""
        specs = list(specs)
        reset_cancel()
        with ThreadPoolExecutor(max_workers=self.jobs) as pool:
            futures = {pool.submit(execute, s, root, launcher, timeout_s): s for s in specs}
            pending = set(futures)
            try:
                while pending:
                    finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for f in finished:
                        yield futures[f], f.result()
            finally:
                for f in pending:
                    f.cancel()
                if pending:
                    kill_all()
