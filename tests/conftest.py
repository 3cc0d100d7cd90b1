import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from dem_calib.execution.cores import ENV as CORE_SLOTS  # noqa: E402


def pytest_configure(config):
    """Every LIGGGHTS process the suite starts, on any worker and in any driver a test
    starts, takes a core from one set of the machine's shared slots (`execution.cores`):
    the two workers together never run more LIGGGHTS than the machine has cores."""
    if not hasattr(config, "workerinput") and not os.environ.get(CORE_SLOTS):
        folder = tempfile.mkdtemp(prefix="dem-calib-cores-")
        os.environ[CORE_SLOTS] = f"{folder}:{os.cpu_count() or 1}"
        config.add_cleanup(lambda: shutil.rmtree(folder, ignore_errors=True))


def pytest_collection_modifyitems(items):
    """With `-n 2 --dist loadgroup` (the README's test command): tests grouped by module,
    so a module's fixtures are built once, real-binary modules side by side on the two
    workers (sharing the cores, above)."""
    for item in items:
        item.add_marker(pytest.mark.xdist_group(item.module.__name__))
