"""Every shipped campaign keeps its run keys: a finished campaign folder is reused in full
(and decks stay byte-identical, since the key hashes the rendered files)."""

import json
from pathlib import Path

import pytest

from run_keys import campaign_files, keys_of

RECORDED = json.loads((Path(__file__).parent / "data" / "run_keys.json").read_text())


@pytest.mark.parametrize("path", campaign_files(), ids=lambda p: p.name)
def test_run_keys_of_shipped_campaign_unchanged(path):
    assert path.name in RECORDED, f"new campaign {path.name}: record its keys (python tests/run_keys.py)"
    now, before = keys_of(path), RECORDED[path.name]
    changed = {k: (before.get(k), now.get(k)) for k in set(now) | set(before) if now.get(k) != before.get(k)}
    assert not changed, f"{len(changed)} run keys changed, e.g. {sorted(changed.items())[:3]}"
