"""`dem-calib status` as text: what an output folder holds and what happens to it next."""

from __future__ import annotations

import math
from pathlib import Path

from .closing import WHAT_TO_DO


def _n(count: int, word: str) -> str:
    """'1 finished run', '3 finished runs'."""
    return f"{count} {word}{'' if count == 1 else 's'}"


def time_left_s(progress: dict) -> float | None:
    """The running stage's time left (s), from the wall time of the runs it launched so
    far, `jobs` at once; None before its first launched run finished."""
    if not progress.get("launched"):
        return None
    left = progress["planned"] - progress["done"] - progress["failed"]
    mean = progress["launched_wall_s"] / progress["launched"]
    return left * mean / max(1, progress.get("jobs") or 1)


def _minutes(seconds: float) -> str:
    return "under a minute" if seconds < 60 else f"about {math.ceil(seconds / 60)} min"


def status_text(folder, s: dict) -> str:
    """The lines of `status` for the `folder_state` `s`."""
    shared = (Path(folder) / "runs").is_symlink()       # a moisture level's view of its campaign's store
    lines = [f"{folder}: {_n(s['runs'], 'run folder')} of the current campaign"
             + (f"; {_n(len(s['other']), 'other run folder')} (not asked for by the campaign's last "
                "invocation: " + ("the store is shared with the campaign's other levels, and a sequential "
                                  "stage may have started from them" if shared else "from before an edit of it")
                + "; kept, not counted)" if s["other"] else "")]
    p = s.get("progress")
    if p:
        left = time_left_s(p)
        lines.append(f"a dem-calib driver is running stage {p['stage']}: {p['planned']} runs planned, "
                     f"{p['done']} done, {p['failed']} failed, {len(s['running'])} running"
                     + (f"; {_minutes(left)} left" if left is not None else ""))
    lines.append(_n(s["finished"], "finished run") + (": " + ", ".join(
        f"{n} {state}" for state, n in sorted(s["states"].items())) if s["finished"] else ""))
    if s["running"]:
        lines.append(f"{len(s['running'])} running: " + " ".join(s["running"]))
    if s["interrupted"]:
        lines.append(f"{len(s['interrupted'])} started but unfinished (the next run runs them again): "
                     + " ".join(s["interrupted"]))
    for d in s["damaged"]:
        lines.append(f"damaged {d['key']}: {d['why']}; the next run runs it again")
    for f in s["failures"]:
        again = WHAT_TO_DO[f["retried_next"]] + (f" (tried {f['tries']} times)" if f["tries"] > 1 else "")
        lines.append(f"failed {f['key']} {f['stage'] or '-'} {f['test'] or '-'}: {f['kind'] or 'unclassified'}: "
                     f"{f['reason'] or 'no reason recorded'} ({again})")
    if not s["outputs_missing"]:
        lines.append("outputs: complete (outputs.json)")
    elif s["driver_running"]:
        lines.append("outputs: being written by the running driver (no outputs.json yet)")
    else:
        lines.append("outputs: INCOMPLETE: " + "; ".join(s["outputs_missing"])
                     + "; run the same command again (finished runs are reused)")
    return "\n".join(lines)
