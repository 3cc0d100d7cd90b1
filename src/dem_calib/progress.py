"""Progress of a campaign: a live bar on a terminal, timestamped lines in a batch log."""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager


class Progress:
    def __init__(self, stream=None, live: bool | None = None):
        self.stream = stream or sys.stderr
        self.live = self.stream.isatty() if live is None else live
        self._bar = None

    def log(self, message: str) -> None:
        if self._bar is not None:
            # a plain timestamped line (console.log would add its source location to each)
            self._bar.console.print(f"{time.strftime('%H:%M:%S')} {message}", markup=False, highlight=False)
        else:
            print(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {message}", file=self.stream, flush=True)

    @contextmanager
    def stage(self, title: str, total: int):
        """Context yielding `advance(text)`, called once per finished run."""
        if self.live:
            from rich.console import Console
            from rich.progress import (BarColumn, MofNCompleteColumn, Progress as Bar,
                                       TextColumn, TimeElapsedColumn, TimeRemainingColumn)
            # the time remaining comes from the durations of the runs finished so far
            with Bar(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                     TextColumn("left"), TimeRemainingColumn(), console=Console(file=self.stream)) as bar:
                self._bar = bar
                task = bar.add_task(title, total=total)
                try:
                    yield lambda text: (bar.advance(task), self.log(text))
                finally:
                    self._bar = None
        else:
            done = [0]
            self.log(f"{title}: {total} run{'s' if total != 1 else ''}")

            def advance(text):
                done[0] += 1
                self.log(f"{title} [{done[0]}/{total}] {text}")
            yield advance
