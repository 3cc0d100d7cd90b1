"""Dask executor: runs on the workers of a `dask.distributed` cluster (a LocalCluster here,
or any scheduler, e.g. one whose workers dask-jobqueue starts on SLURM or PBS).

The run store, not Dask, decides what is done. Dask's own retries are switched off
(`distributed.scheduler.allowed-failures: 0`; set it on a remote scheduler too): a run whose
worker died has no finished record, so this executor submits it again, up to
`max_attempts` times, then reports it failed with kind `worker_lost` (not written to the
store: the next invocation tries it again). LIGGGHTS dies with the worker that launched it
(the launcher's PR_SET_PDEATHSIG), so a lost worker leaves no run behind.

Every run asks for `resources={"cores": mpi_ranks}`; start workers with
`--nthreads N --resources cores=N`. The output folder must be visible at the same path
on every worker (a shared file system): the run directories are the results.
"""

from __future__ import annotations

import logging
import os
import socket
import uuid
from pathlib import Path
from typing import Iterable, Iterator

from .launcher import Launcher, kill_all, reset_cancel
from .run import RunProcess, execute
from .runspec import RunSpec
from .store import RunStore

log = logging.getLogger(__name__)

#: submissions of one run before it is reported as `worker_lost`
MAX_ATTEMPTS = 3
#: Dask settings every run of ours relies on (the store decides retries)
DASK_CONFIG = {"distributed.scheduler.allowed-failures": 0}


class DaskUnavailable(RuntimeError):
    """dask.distributed is not installed, or the scheduler cannot be reached."""


class StoreNotShared(RuntimeError):
    """A worker cannot see the campaign's output folder."""


def run_on_worker(spec: RunSpec, root: str, launcher: Launcher, timeout_s: float,
                  run_process: RunProcess | None = None) -> dict:
    """The task: `execute` in a worker, after checking that it sees the driver's store
    (RunStore would otherwise create an empty one on the worker's local disk)."""
    if not (Path(root) / "runs").is_dir():
        raise StoreNotShared(f"worker on {socket.gethostname()} does not see {root}/runs: "
                             "the output folder must be on a file system shared by all workers, "
                             "at the same path")
    return execute(spec, Path(root), launcher, timeout_s, run_process)


def _import_distributed():
    try:
        import dask
        import distributed
    except ImportError:
        raise DaskUnavailable("--executor dask needs dask and distributed "
                              "(pip install 'dem-calib[dask]')") from None
    return dask, distributed


class DaskExecutor:
    """`.map` like LocalExecutor, on Dask workers.

    scheduler: address of a running scheduler (``tcp://host:port``), or None to start a
    LocalCluster on this machine with `n_workers` single-threaded worker processes
    (default: cores // mpi_ranks), each offering ``cores = mpi_ranks``.
    The cluster or connection is opened by the first `map` and kept until `close()`.
    """

    def __init__(self, scheduler: str | None = None, n_workers: int | None = None,
                 max_attempts: int = MAX_ATTEMPTS, connect_timeout_s: float = 10.0):
        if scheduler is not None and n_workers is not None:
            raise ValueError("n_workers applies only to a LocalCluster (scheduler=None)")
        self.scheduler, self.n_workers = scheduler, n_workers
        self.max_attempts, self.connect_timeout_s = max_attempts, connect_timeout_s
        self.client = None
        self.cluster = None
        self._cores = None

    # -- lifecycle -------------------------------------------------------------------
    def connect(self, cores: int = 1):
        """Open the client (and the LocalCluster); `cores` sizes a local worker."""
        if self.client is not None:
            return self.client
        dask, distributed = _import_distributed()
        with dask.config.set(DASK_CONFIG):
            if self.scheduler is None:
                n = self.n_workers or max(1, (os.cpu_count() or 1) // cores)
                self.cluster = distributed.LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True, resources={"cores": cores},
                    dashboard_address=":0", silence_logs=logging.ERROR)
                self.client = distributed.Client(self.cluster)
                self._cores = cores
            else:
                try:
                    self.client = distributed.Client(self.scheduler, timeout=self.connect_timeout_s)
                except (OSError, TimeoutError) as exc:
                    raise DaskUnavailable(f"cannot reach the Dask scheduler at {self.scheduler}: {exc}") from None
        return self.client

    def close(self) -> None:
        """Close the client, and the LocalCluster this executor started (its workers'
        LIGGGHTS processes die with them)."""
        client, cluster, self.client, self.cluster = self.client, self.cluster, None, None
        for thing in (client, cluster):
            if thing is not None:
                try:
                    thing.close()
                except Exception as exc:  # closing must not hide the campaign's outcome
                    log.debug("closing %r: %s", thing, exc)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- running ---------------------------------------------------------------------
    def map(self, specs: Iterable[RunSpec], root: Path, launcher: Launcher, timeout_s: float,
            run_process: RunProcess | None = None) -> Iterator[tuple[RunSpec, dict]]:
        """Yield (spec, record) as runs finish. Runs the store already holds are yielded
        without a task. On interrupt, unfinished futures are cancelled (and the runs on
        a LocalCluster of ours are killed; on a remote cluster a run already started
        finishes and records its result, which the next invocation reuses)."""
        _, distributed = _import_distributed()
        cores = max(1, launcher.mpi_ranks)
        if self.cluster is not None and self._cores is not None and cores > self._cores:
            raise ValueError(f"this executor's LocalCluster offers {self._cores} cores per worker; "
                             f"runs need {cores}")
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
        if self.cluster is not None:
            client.run(reset_cancel)
        else:
            self._warn_if_no_worker_fits(client, cores)

        futures: dict = {}                       # future -> run key
        attempts: dict[str, int] = {}
        queue = distributed.as_completed()

        def submit(key: str) -> None:
            attempts[key] = attempts.get(key, 0) + 1
            fut = client.submit(run_on_worker, by_key[key][0], str(root), launcher, timeout_s, run_process,
                                key=f"dem-calib-run-{key}-{uuid.uuid4().hex[:8]}", pure=False,
                                resources={"cores": cores}, retries=0)
            futures[fut] = key
            queue.add(fut)

        for key in todo:
            submit(key)
        try:
            for fut in queue:
                key = futures.pop(fut)
                if fut.status == "finished":
                    record = fut.result()
                elif fut.status == "error" and isinstance(fut.exception(), distributed.KilledWorker):
                    record = store.record(key)     # the store decides: did it finish after all?
                    if record is None:
                        if attempts[key] < self.max_attempts:
                            log.warning("run %s: its worker died (attempt %d of %d); submitting it again",
                                        key, attempts[key], self.max_attempts)
                            submit(key)
                            continue
                        record = {"state": "failed", "kind": "worker_lost",
                                  "reason": f"the worker running it died {attempts[key]} times",
                                  "responses": {}, "wall_s": None, "returncode": None}
                    record = record | {"reused": False}
                elif fut.status == "error":
                    fut.result()                   # re-raises the run's own exception
                else:
                    raise RuntimeError(f"run {key}: the Dask future was {fut.status} by the cluster")
                for spec in by_key[key]:
                    yield spec, record
        finally:
            if futures:
                self._cancel(client, list(futures))

    def _cancel(self, client, futures) -> None:
        try:
            client.cancel(futures, force=True)
            if self.cluster is not None:       # our own workers: kill their runs now
                client.run(kill_all)
        except Exception as exc:
            log.debug("cancelling: %s", exc)

    @staticmethod
    def _warn_if_no_worker_fits(client, cores: int) -> None:
        workers = client.scheduler_info().get("workers", {})
        fit = [w for w in workers.values() if (w.get("resources") or {}).get("cores", 0) >= cores]
        if not fit:
            log.warning("no worker of %s offers cores=%d yet; runs wait for one "
                        "(start workers with --resources cores=N, N >= %d)",
                        client.scheduler.address, cores, cores)
