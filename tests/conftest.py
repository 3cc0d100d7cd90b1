import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


def pytest_collection_modifyitems(items):
    """With `-n 2 --dist loadgroup` (the README's test command): every real-binary test in
    one group, so LIGGGHTS never runs on more processes than one test starts (at most the
    2 cores); every other test grouped by its module, so a module's fixtures are built once."""
    for item in items:
        group = "liggghts" if item.get_closest_marker("liggghts") else item.module.__name__
        item.add_marker(pytest.mark.xdist_group(group))
