"""How LIGGGHTS is launched on this machine (executable, MPI ranks), apart from any deck.

Each run is its own process group, so a timeout, a cancel or the driver's death kills the
whole tree (mpirun and its ranks included). With `DEM_CALIB_CORE_SLOTS` set, a run first
takes its cores from the machine's shared slots (`cores`); its timeout starts when it has them.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import signal
import subprocess
import threading
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from .cores import core_slots

LOG, SCREEN, DECK = "log.liggghts", "screen.txt", "in.deck"


_ACTIVE: set[subprocess.Popen] = set()
_ACTIVE_LOCK = threading.Lock()
_CANCEL = threading.Event()


class Cancelled(RuntimeError):
    """The run was killed because the campaign was cancelled: record nothing."""


def _die_with_parent() -> None:
    """In the child: receive SIGKILL when the launching thread's process dies (Linux)."""
    try:
        import ctypes
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def reset_cancel() -> None:
    """Allow runs again (a new campaign in the same process)."""
    _CANCEL.clear()


def kill_all() -> None:
    """Kill the process group of every run still in flight (on cancel or interrupt)."""
    _CANCEL.set()
    with _ACTIVE_LOCK:
        procs = list(_ACTIVE)
    for proc in procs:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


#: failure kinds of a run that the engine, not a bench test's parser, decides
ENGINE_FAILURES = {
    "timeout": "no result within engine.timeout_s; the process tree was killed",
    "lost_particles": "LIGGGHTS lost atoms (a grain left the box)",
    "timestep_too_large": "LIGGGHTS refused the timestep",
    "input_error": "LIGGGHTS stopped on an error in the deck",
    "killed": "the process was killed from outside",
    "crash": "LIGGGHTS died of a signal or exited with an error status",
    "parse_error": "the outputs could not be read",
    "worker_lost": "the Dask worker running it died too often",
    "no_space": "the disk was full when the run ended",
}

#: failures that another try of the same run may not repeat (the machine's, not the
#: deck's): the next invocation tries them again, up to `store.MAX_TRIES` launches
TRANSIENT_FAILURES = frozenset({"timeout", "killed", "worker_lost", "no_space"})
#: free space (bytes) under which a failed run is taken to have failed for want of it
LOW_SPACE_B = 1 << 20


class EngineMissing(RuntimeError):
    """The LIGGGHTS executable (or mpirun) cannot be found."""


@dataclass(frozen=True)
class Outcome:
    returncode: int | None
    wall_s: float
    timed_out: bool


@dataclass(frozen=True)
class Launcher:
    executable: str = "liggghts"
    mpi_ranks: int = 1

    def argv(self) -> list[str]:
        exe = shutil.which(self.executable)
        if exe is None:
            raise EngineMissing(f"LIGGGHTS executable {self.executable!r} not found "
                                "(Debian: apt-get install -y liggghts)")
        # -screen none segfaults once an STL is read: the screen goes to a file
        cmd = [exe, "-in", DECK, "-log", LOG, "-screen", SCREEN]
        if self.mpi_ranks > 1:
            mpirun = shutil.which("mpirun")
            if mpirun is None:
                raise EngineMissing("mpi_ranks > 1 needs mpirun (Debian: apt-get install -y openmpi-bin)")
            cmd = [mpirun, "--allow-run-as-root", "-np", str(self.mpi_ranks)] + cmd
        return cmd

    def run(self, run_dir: Path, timeout_s: float) -> Outcome:
        """Run the deck in `run_dir`; kill the process group at the timeout or on interrupt."""
        if _CANCEL.is_set():
            raise Cancelled(str(run_dir))
        with core_slots(self.mpi_ranks, lambda: Cancelled(str(run_dir)) if _CANCEL.is_set() else None):
            outcome = self._run(run_dir, timeout_s)
        if _CANCEL.is_set():
            raise Cancelled(str(run_dir))
        return outcome

    def _run(self, run_dir: Path, timeout_s: float) -> Outcome:
        start = time.monotonic()
        with open(run_dir / "stderr.txt", "wb") as err:
            proc = subprocess.Popen(self.argv(), cwd=run_dir, stdin=subprocess.DEVNULL,
                                    stdout=subprocess.DEVNULL, stderr=err, start_new_session=True,
                                    preexec_fn=_die_with_parent)
            with _ACTIVE_LOCK:
                _ACTIVE.add(proc)
            try:
                rc = proc.wait(timeout=timeout_s)
                timed_out = False
            except subprocess.TimeoutExpired:
                rc, timed_out = None, True
            except BaseException:
                _kill_group(proc)
                raise
            finally:
                _kill_group(proc)
                with _ACTIVE_LOCK:
                    _ACTIVE.discard(proc)
        return Outcome(rc, time.monotonic() - start, timed_out)

    @property
    def version(self) -> str:
        return liggghts_version(self.executable)


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


@lru_cache(maxsize=None)
def liggghts_version(executable: str) -> str:
    """'LIGGGHTS-PUBLIC 3.8.0 ...' as the binary prints it (part of every run key)."""
    exe = shutil.which(executable)
    if exe is None:
        raise EngineMissing(f"LIGGGHTS executable {executable!r} not found "
                            "(Debian: apt-get install -y liggghts)")
    out = subprocess.run([exe, "-h"], capture_output=True, text=True, timeout=60,
                         stdin=subprocess.DEVNULL).stdout
    m = re.search(r"Version (.+?)\)", out)
    return m.group(1) if m else "unknown"


#: how much of a running log `thermo_state` reads (its end)
THERMO_TAIL_B = 64 * 1024


def thermo_state(run_dir: Path) -> str:
    """Where a running deck is, from the last thermo line its log holds: 'step 41000,
    simulated 0.412 s' (the time when the thermo output has a column `t`, as every
    template's `v_t`); '' before the first. LIGGGHTS writes its log in blocks, so this
    lags the run a little."""
    path = Path(run_dir) / LOG
    if not path.exists():
        return ""
    with open(path, "rb") as f:
        f.seek(max(0, path.stat().st_size - THERMO_TAIL_B))
        text = f.read().decode(errors="replace")
    lines = text.splitlines()[:None if text.endswith("\n") else -1]     # not a line half written
    header, last = None, None
    for line in lines:
        words = line.split()
        if words and words[0] == "Step":
            header = words
        elif words and all(_number(w) for w in words) and (header is None or len(words) == len(header)):
            last = words
    if last is None:
        return ""
    said = f"step {int(float(last[0]))}"
    if header is not None and "t" in header:
        from ..numbers import fmt
        said += f", simulated {fmt(float(last[header.index('t')]), 's', True)}"
    return said


def _number(word: str) -> bool:
    try:
        return math.isfinite(float(word))
    except ValueError:
        return False


def for_want_of_space(run_dir: Path, failure: tuple[str, str]) -> tuple[str, str]:
    """A run's failure, as `no_space` when the disk was (nearly) full as it ended: a
    truncated dump or a refused file is then the machine's fault, not the deck's."""
    free = shutil.disk_usage(run_dir).free
    if free < LOW_SPACE_B or "No space left on device" in failure[1]:
        return "no_space", f"{free // 1024} kB free on the disk of {run_dir.parent} ({failure[0]}: {failure[1]})"
    return failure


def classify_failure(run_dir: Path, outcome: Outcome) -> tuple[str, str] | None:
    """(kind, reason) of a failed process from its exit status, log and screen; None if ok."""
    if outcome.timed_out:
        return "timeout", f"no result after {outcome.wall_s:.0f} s; process tree killed"
    text = ""
    for name in (SCREEN, LOG, "stderr.txt"):
        p = run_dir / name
        if p.exists():
            text += p.read_text(errors="replace")
    err = re.search(r"^ERROR.*$", text, re.MULTILINE)
    if err:
        line = err.group(0).strip()
        if "Lost atoms" in line:
            return "lost_particles", line
        if "time-step" in line.lower() or "timestep" in line.lower():
            return "timestep_too_large", line
        return "input_error", line
    if outcome.returncode and outcome.returncode < 0:
        sig = -outcome.returncode
        kind = "killed" if sig in (signal.SIGKILL, signal.SIGTERM, signal.SIGINT) else "crash"
        return kind, f"LIGGGHTS died of signal {signal.Signals(sig).name}"
    if outcome.returncode:
        return "crash", f"LIGGGHTS exited with status {outcome.returncode}"
    return None
