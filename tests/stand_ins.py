"""STAND-IN executables for fault tests only: scripts that a campaign names as its
`engine.executable` in place of LIGGGHTS, each misbehaving in one way (hang, segfault,
garbage, a truncated dump, an ERROR line, killed from outside once). The well-behaved
ones write what the FAKE LIGGGHTS of `fake_liggghts.py` writes, `slow` after writing
thermo lines for a second and a half.

The product never uses these; the real binary has its own tests.
"""

import sys
from pathlib import Path

BEHAVIOURS = ("fake", "slow", "hang", "segfault", "garbage", "partial", "error", "killed_once", "hang_once")

_SCRIPT = '''#!{python}
import os, signal, sys, time
from pathlib import Path
if "-h" in sys.argv:
    print("Large-scale Atomic/Molecular Massively Parallel Simulator (Version STAND-IN {behaviour})")
    sys.exit(0)
sys.path.insert(0, {tests!r})
run_dir, behaviour, mark = Path.cwd(), {behaviour!r}, Path({mark!r})
first = not mark.exists()
if first:
    mark.touch()
if behaviour == "hang" or (behaviour == "hang_once" and first):
    time.sleep(600)
if behaviour == "slow":                 # thermo lines as LIGGGHTS writes them, for a while
    with open(run_dir / "log.liggghts", "w") as log:
        log.write("thermo_style    custom step atoms ke v_t\\n    Step    Atoms         KinEng              t \\n")
        for step in range(0, 3000, 1000):
            log.write(f"{{step:8d}}     1500  1.0e-05  {{step * 1e-5:.6f}}\\n")
            log.flush()
            time.sleep(0.5)
if behaviour == "segfault":
    os.kill(os.getpid(), signal.SIGSEGV)
if behaviour == "killed_once" and first:
    os.kill(os.getpid(), signal.SIGKILL)
if behaviour == "error":
    (run_dir / "screen.txt").write_text("ERROR: Illegal fix command (stand-in)\\n")
    sys.exit(1)
if behaviour == "garbage":
    (run_dir / "log.liggghts").write_text("x{{\\nDEMCALIB final settled x time\\n")
    (run_dir / "final.dump").write_text("x{{")
    sys.exit(0)
from fake_liggghts import fake_liggghts_run
fake_liggghts_run(run_dir, 0.0)
if behaviour == "partial":
    text = (run_dir / "final.dump").read_text()
    (run_dir / "final.dump").write_text(text[: len(text) // 2])
'''


def stand_in(folder: Path, behaviour: str) -> Path:
    """An executable at `folder/<behaviour>-liggghts` behaving as named; the `_once`
    behaviours misbehave on their first launch only (a mark file beside the script)."""
    assert behaviour in BEHAVIOURS, behaviour
    path = Path(folder) / f"{behaviour}-liggghts"
    path.write_text(_SCRIPT.format(python=sys.executable, tests=str(Path(__file__).parent),
                                   behaviour=behaviour, mark=str(path) + ".launched"))
    path.chmod(0o755)
    return path
