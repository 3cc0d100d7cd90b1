"""Dask executor: runs on the workers of a `dask.distributed` cluster (a LocalCluster here,
or any scheduler, e.g. one whose workers dask-jobqueue starts on SLURM or PBS).

The run store, not Dask, decides what is done. Dask's own retries are off
(`distributed.scheduler.allowed-failures: 0`; set it on a remote scheduler too): a run whose
worker died has no finished record, so this executor submits it again; after
`max_attempts` deaths while it was running it is reported failed with kind `worker_lost`
(not written to the store: the next invocation tries it again). LIGGGHTS dies with the
worker that launched it (the launcher's PR_SET_PDEATHSIG), so a lost worker leaves no run
behind.

Every run asks for `resources={"cores": mpi_ranks}`; start workers with
`--nthreads N --resources cores=N`. The output folder must be visible at the same path
on every worker (a shared file system): the run directories are the results. One campaign
at a time per cluster: a cancel kills every run on its workers.
"""

from __future__ import annotations

import logging
import os
import socket
import uuid
from pathlib import Path
from typing import Iterable, Iterator

from .launcher import Launcher, kill_all, reset_cancel
from .run import execute
from .runspec import RunSpec
from .store import RunStore

log = logging.getLogger(__name__)

#: deaths of a worker while running one run before it is reported as `worker_lost`
MAX_ATTEMPTS = 3
#: the store decides retries, not the scheduler
DASK_CONFIG = {"distributed.scheduler.allowed-failures": 0}


class DaskUnavailable(RuntimeError):
    """dask.distributed is not installed, or the scheduler cannot be reached."""


class StoreNotShared(RuntimeError):
    """A worker cannot see the campaign's output folder."""


def run_on_worker(spec: RunSpec, root: str, launcher: Launcher, timeout_s: float) -> dict:
    """The task: `execute` in a worker, after checking that it sees the driver's store
    (RunStore would otherwise create an empty one on the worker's local disk)."""
    if not (Path(root) / "runs").is_dir():
        raise StoreNotShared(f"worker on {socket.gethostname()} does not see {root}/runs: "
                             "the output folder must be on a file system shared by all workers, "
                             "at the same path")
    return execute(spec, Path(root), launcher, timeout_s)


def _import_distributed():
    try:
        import dask
        import distributed
    except ImportError:
        raise DaskUnavailable("--executor dask needs dask and distributed "
                              "(pip install 'dem-calib[dask]')") from None
    return dask, distributed


def _dir_id(path: Path):
    """Identity of a run directory: `RunStore.prepare` makes a new one when a run starts."""
    try:
        st = path.stat()
    except FileNotFoundError:
        return None
    return st.st_ino, st.st_mtime_ns


class DaskExecutor:
    """`.map` like LocalExecutor, on Dask workers.

    scheduler: address of a running scheduler (``tcp://host:port``) or its scheduler file
    (JSON), or None to start a LocalCluster here with `n_workers` single-threaded worker
    processes (default: cores // mpi_ranks), each offering ``cores = mpi_ranks``.
    The cluster or connection is opened by the first `map` (or `connect`) and kept until
    `close()`.
    """

    def __init__(self, scheduler: str | None = None, n_workers: int | None = None,
                 max_attempts: int = MAX_ATTEMPTS, connect_timeout_s: float = 10.0):
        if scheduler is not None and n_workers is not None:
            raise ValueError("n_workers applies only to a LocalCluster (scheduler=None)")
        self.scheduler, self.n_workers = scheduler, n_workers
        self.max_attempts, self.connect_timeout_s = max_attempts, connect_timeout_s
        self.client = self.cluster = None

    def connect(self, cores: int = 1):
        """Open the client (and the LocalCluster, whose workers offer `cores`)."""
        if self.client is not None:
            return self.client
        dask, distributed = _import_distributed()
        if self.scheduler is None:
            with dask.config.set(DASK_CONFIG):
                n = self.n_workers or max(1, (os.cpu_count() or 1) // cores)
                self.cluster = distributed.LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True, resources={"cores": cores},
                    dashboard_address=":0", silence_logs=logging.ERROR)
            self.client = distributed.Client(self.cluster)
            return self.client
        where = ({"scheduler_file": self.scheduler} if Path(self.scheduler).is_file()
                 else {"address": self.scheduler})
        try:
            self.client = distributed.Client(**where, timeout=self.connect_timeout_s)
        except (OSError, TimeoutError, ValueError) as exc:
            raise DaskUnavailable(f"cannot reach the Dask scheduler at {self.scheduler}: {exc}") from None
        return self.client

    def close(self) -> None:
        """Close the client, and the LocalCluster this executor started (its workers'
        LIGGGHTS processes die with them)."""
        for thing in (self.client, self.cluster):
            if thing is not None:
                try:
                    thing.close()
                except Exception as exc:  # closing must not hide the campaign's outcome
                    log.debug("closing %r: %s", thing, exc)
        self.client = self.cluster = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def map(self, specs: Iterable[RunSpec], root: Path, launcher: Launcher,
            timeout_s: float) -> Iterator[tuple[RunSpec, dict]]:
        """Yield (spec, record) as runs finish. Runs the store already holds are yielded
        without a task. On interrupt, unfinished futures are cancelled and the runs on the
        workers killed; nothing unfinished is recorded."""
        _, distributed = _import_distributed()
        cores = max(1, launcher.mpi_ranks)
        store = RunStore(root)          # creates runs/, which workers check for
        by_key: dict[str, list[RunSpec]] = {}
        for spec in specs:
            by_key.setdefault(spec.key, []).append(spec)
        todo = []
        for key, same in by_key.items():
            record = store.record(key)
            if record is None:
                todo.append(key)
            else:
                for spec in same:
                    yield spec, record | {"reused": True}
        if not todo:
            return
        client = self.connect(cores)
        client.run(reset_cancel)
        if self.cluster is None:
            self._warn_if_no_worker_fits(client, cores)

        futures: dict = {}                 # future -> (run key, its directory when submitted)
        deaths: dict[str, int] = {}
        queue = distributed.as_completed()

        def submit(key: str) -> None:
            fut = client.submit(run_on_worker, by_key[key][0], str(root), launcher, timeout_s,
                                key=f"dem-calib-run-{key}-{uuid.uuid4().hex[:8]}", pure=False,
                                resources={"cores": cores}, retries=0)
            futures[fut] = key, _dir_id(store.path(key))
            queue.add(fut)

        for key in todo:
            submit(key)
        try:
            for fut in queue:
                key, dir_before = futures.pop(fut)
                if fut.status == "error" and isinstance(fut.exception(), distributed.KilledWorker):
                    record = store.record(key)     # the store decides: did it finish after all?
                    if record is None:
                        # a run queued on the dead worker never started: no attempt of its own
                        if _dir_id(store.path(key)) != dir_before:
                            deaths[key] = deaths.get(key, 0) + 1
                        if deaths.get(key, 0) < self.max_attempts:
                            log.warning("run %s: its worker died (%d deaths while running it); "
                                        "submitting it again", key, deaths.get(key, 0))
                            submit(key)
                            continue
                        record = {"state": "failed", "kind": "worker_lost",
                                  "reason": f"the worker running it died {deaths[key]} times",
                                  "responses": {}, "wall_s": None, "returncode": None}
                    record = record | {"reused": False}
                else:
                    # re-raises the run's own exception; a result lost with its worker is
                    # computed again by Dask, and then read from the store: not reused from
                    # an earlier invocation (those were yielded above)
                    record = fut.result() | {"reused": False}
                for spec in by_key[key]:
                    yield spec, record
        finally:
            if futures:
                try:
                    client.cancel(list(futures), force=True)
                    client.run(kill_all)
                except Exception as exc:
                    log.debug("cancelling: %s", exc)

    @staticmethod
    def _warn_if_no_worker_fits(client, cores: int) -> None:
        workers = client.scheduler_info().get("workers", {})
        if not any((w.get("resources") or {}).get("cores", 0) >= cores for w in workers.values()):
            log.warning("no worker offers cores=%d yet; runs wait for one "
                        "(start workers with --resources cores=N, N >= %d)", cores, cores)
