"""Progress of a campaign: a live bar on a terminal, timestamped lines in a batch log.

Every line starts with the local time in ISO 8601 (2026-12-23T21:40:05), live or not."""

from __future__ import annotations

import sys
import threading
import time
from contextlib import contextmanager
from typing import Callable

#: the time stamp of every line
TIME_FORMAT = "%Y-%m-%dT%H:%M:%S"
#: seconds between the updates of `running` on a terminal; a batch log's first line comes
#: after as long, each next one after twice the last wait, up to BATCH_TICK_MAX_S
TICK_S = 1.0
BATCH_TICK_MAX_S = 60.0


class Progress:
    def __init__(self, stream=None, live: bool | None = None):
        self.stream = stream or sys.stderr
        self.live = self.stream.isatty() if live is None else live
        self._bar = None

    def log(self, message: str) -> None:
        line = f"{time.strftime(TIME_FORMAT)} {message}"
        if self._bar is not None:
            # a plain line (console.log would add its source location to each), wrapped by
            # the terminal, not broken into lines
            self._bar.console.print(line, markup=False, highlight=False, soft_wrap=True)
        else:
            print(line, file=self.stream, flush=True)

    @contextmanager
    def stage(self, title: str, total: int):
        """Context yielding `advance(text)`, called once per finished run: each logs
        `<title> [<done>/<total>] <text>`."""
        done = [0]

        def advance(text):
            done[0] += 1
            self.log(f"{title} [{done[0]}/{total}] {text}")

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
                    yield lambda text: (bar.advance(task), advance(text))
                finally:
                    self._bar = None
        else:
            self.log(f"{title}: {total} run{'s' if total != 1 else ''}")
            yield advance

    @contextmanager
    def running(self, title: str, state: Callable[[], str], tick_s: float | None = None):
        """While the body runs, `<title>: <elapsed> s[, <state()>]`: one line redrawn every
        `tick_s` on a terminal; timestamped lines in a batch log, ever further apart (after
        `tick_s`, then twice the last wait, up to BATCH_TICK_MAX_S)."""
        start, stop, tick_s = time.monotonic(), threading.Event(), tick_s or TICK_S

        def text():
            try:
                said = state()
            except (OSError, ValueError):       # a log being written: no state this time
                said = ""
            return f"{title}: {time.monotonic() - start:.0f} s" + (f", {said}" if said else "")

        status = None
        if self.live:
            from rich.console import Console
            status = Console(file=self.stream).status(text())
            status.start()

        def tick():
            wait = tick_s
            while not stop.wait(wait):
                if status is not None:
                    status.update(text())
                else:
                    self.log(text())
                    wait = min(2 * wait, BATCH_TICK_MAX_S)

        worker = threading.Thread(target=tick, daemon=True)
        worker.start()
        try:
            yield
        finally:
            stop.set()
            worker.join()
            if status is not None:
                status.stop()
