"""Run keys of every shipped campaign: every test and measurement case at the centre and
the corners of the declared ranges, two seeds, and every design point of the first design
stage. A change that keeps these keeps every finished campaign folder reusable (the key
hashes the rendered deck, the meshes, the settings, the seed and the LIGGGHTS version)."""

import json
import re
import shutil
import tempfile
from pathlib import Path

from dem_calib.campaign.loading import load_campaign
from dem_calib.manifest import write_manifest
from dem_calib.execution.build import build_run
from dem_calib.design import stage_designs
from dem_calib.measurements import case_label, case_of
from dem_calib.space import FactorSpace

CAMPAIGNS = Path(__file__).resolve().parents[1] / "campaigns"
VERSION = "LIGGGHTS-PUBLIC 3.8.0, compiled (fixed for the key record)"


def campaign_files() -> list[Path]:
    return sorted(p for p in CAMPAIGNS.glob("*.yaml") if p.name != "fang2025-study.yaml")


#: what a campaign that takes pairs from other campaigns' calibration.json gets here, so
#: that its keys do not depend on those campaigns' results
STAND_IN = {"restitution": 0.5, "static_friction": 0.5, "rolling_friction": 0.2, "cohesion": 0.0}


def load_with_stand_ins(path: Path):
    """The campaign, each `calibration: FILE` it names answered by a stand-in calibration
    (STAND_IN, converged) in a copy of the campaigns folder."""
    refs = dict(re.findall(r"^  ([a-z]+-[a-z]+): \{calibration: (\S+?)\}", path.read_text(), re.M))
    if not refs:
        return load_campaign(path)
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / path.parent.name
        shutil.copytree(path.parent, copy)
        for pair, ref in refs.items():
            file = copy / ref
            file.parent.mkdir(parents=True, exist_ok=True)
            cal = json.loads(file.read_text()) if file.exists() else {
                "campaign": "stand-in", "met": True, "reachable": True, "parameters": {},
                "verification": [{"test": "stand-in", "response": "-", "measured": 0.0, "met": True, "target": True}]}
            cal["parameters"] |= {f"{pair}.{p}": {"value": v} for p, v in STAND_IN.items()}
            file.write_text(json.dumps(cal))
            write_manifest(file.parent, [*file.parent.glob("*.json")])
        return load_campaign(copy / path.name)


def keys_of(path: Path) -> dict[str, str]:
    """label -> run key for one campaign file."""
    c = load_with_stand_ins(path)
    space = FactorSpace.of(c)
    cases = {("test", (t, ())) for t in c.tests} | {("case", case_of(m)) for m in c.measurements}
    out = {}
    for _, (test, conditions) in sorted(cases, key=str):
        for corner in (-1.0, 0.0, 1.0):
            values = space.values([corner] * len(space.names))
            for seed in (0, 1):
                try:
                    spec = build_run(c, test, values, seed, VERSION, settings_override=dict(conditions) or None)
                except ValueError as exc:       # a corner the test's geometry refuses
                    out[f"{case_label((test, conditions))} corner {corner:+g} seed {seed}"] = f"refused: {exc}"
                    continue
                out[f"{case_label((test, conditions))} corner {corner:+g} seed {seed}"] = spec.key
    for d in stage_designs(c)[:1]:
        if d.table is None:
            continue
        for i, row in d.table.iterrows():
            values = space.values([row[f"{n}_coded"] for n in space.names])
            for case in {case_of(m) for m in c.measurements}:
                spec = build_run(c, case[0], values, int(i), VERSION, settings_override=dict(case[1]) or None)
                out[f"{d.stage} row {i} {case_label(case)}"] = spec.key
    return out


def all_keys() -> dict[str, dict[str, str]]:
    return {p.name: keys_of(p) for p in campaign_files()}


if __name__ == "__main__":
    import sys
    json.dump(all_keys(), sys.stdout, indent=1, sort_keys=True)
