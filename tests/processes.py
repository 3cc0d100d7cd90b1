"""LIGGGHTS processes on this machine, for tests that must leave none behind."""

import os
import subprocess


def liggghts_in(folder) -> list[str]:
    """pids of LIGGGHTS processes whose working directory is under `folder`."""
    pids = []
    for pid in subprocess.run(["pgrep", "-x", "liggghts"], capture_output=True, text=True).stdout.split():
        try:
            if os.readlink(f"/proc/{pid}/cwd").startswith(str(folder)):
                pids.append(pid)
        except OSError:
            pass
    return pids
