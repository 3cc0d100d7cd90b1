"""Cores shared by every dem-calib driver on one machine.

`engine.jobs` bounds the LIGGGHTS processes of one driver. Drivers started side by side
(batch jobs on a workstation, a test suite on two workers) share the machine's cores when
`DEM_CALIB_CORE_SLOTS=DIR[:N]` is set: each LIGGGHTS process holds as many of the N slots
(default: the machine's cores) as it has MPI ranks while it runs, one `flock` on
`DIR/core-<i>` each, so together they never run more processes than N. A slot is freed
when its holder ends, however it ends (the kernel drops the lock). Unset, nothing is shared.
"""

from __future__ import annotations

import fcntl
import os
import time
from contextlib import contextmanager
from pathlib import Path

ENV = "DEM_CALIB_CORE_SLOTS"
#: seconds between tries for a free slot
POLL_S = 0.05


def slots_setting(value: str | None = None) -> tuple[Path, int] | None:
    """(folder, number of slots) of `DEM_CALIB_CORE_SLOTS` (or `value`), None when unset."""
    value = os.environ.get(ENV) if value is None else value
    if not value:
        return None
    folder, sep, n = value.rpartition(":")
    if sep and n.isdigit() and int(n) > 0:
        return Path(folder), int(n)
    return Path(value), os.cpu_count() or 1


@contextmanager
def core_slots(ranks: int = 1, cancelled=lambda: None):
    """Hold `ranks` of the shared slots (all of them at most) while the block runs; wait
    for them, all at once so that two multi-rank runs cannot each hold half. `cancelled()`
    is asked while waiting: an exception it returns ends the wait, raised."""
    setting = slots_setting()
    if setting is None:
        yield
        return
    folder, total = setting
    folder.mkdir(parents=True, exist_ok=True)
    want, held = min(ranks, total), []
    try:
        while True:
            for i in range(total):
                if len(held) == want:
                    break
                fd = os.open(folder / f"core-{i}", os.O_CREAT | os.O_RDWR, 0o666)
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    held.append(fd)
                except BlockingIOError:
                    os.close(fd)
            if len(held) == want:
                break
            while held:                 # all or none: let a waiting multi-rank run have them
                os.close(held.pop())
            stop = cancelled()
            if stop is not None:
                raise stop
            time.sleep(POLL_S)
        yield
    finally:
        for fd in held:
            os.close(fd)
