"""Local executor: up to `jobs` runs at once, each a LIGGGHTS subprocess (its own group)."""

from __future__ import annotations

from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from pathlib import Path
from typing import Iterable, Iterator

from .launcher import Launcher, kill_all, reset_cancel
from .run import execute
from .runspec import RunSpec


class LocalExecutor:
    """The executor contract (shared with `dask.DaskExecutor`): `map` yields (spec, record)
    for every spec as runs finish; specs with the same run key run once."""

    def __init__(self, jobs: int):
        self.jobs = jobs

    def map(self, specs: Iterable[RunSpec], root: Path, launcher: Launcher,
            timeout_s: float) -> Iterator[tuple[RunSpec, dict]]:
        """Yield (spec, record) as runs finish; on interrupt, running trees are killed
        by their launchers and nothing unfinished is recorded."""
        by_key: dict[str, list[RunSpec]] = {}
        for spec in specs:
            by_key.setdefault(spec.key, []).append(spec)
        reset_cancel()
        with ThreadPoolExecutor(max_workers=self.jobs) as pool:
            futures = {pool.submit(execute, same[0], root, launcher, timeout_s): same for same in by_key.values()}
            pending = set(futures)
            try:
                while pending:
                    finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for f in finished:
                        record = f.result()
                        for spec in futures[f]:
                            yield spec, record
            finally:
                for f in pending:
                    f.cancel()
                if pending:
                    kill_all()
