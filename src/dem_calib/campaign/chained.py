"""Interactions taken from another campaign's calibration: campaigns that build on each
other instead of copying numbers.

A campaign writes `interactions: {soil-steel: {calibration: ../out/soil-steel-wall/calibration.json}}`
(the path relative to the campaign file) to hold that pair at the values another campaign
calibrated. The pair must be calibrated there (at least one of its properties a parameter)
and that calibration must have converged (every target verified, the solution reachable);
otherwise the campaign is refused, naming both files. A measurement it only checked
(target: false) that missed is a warning. Properties the other campaign only held take its held values;
rolling friction is converted to this campaign's convention. The entry keeps its
`calibration` path, so campaign.json says where the values came from.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ..manifest import problems
from ..materials import rolling_in
from .schema import PROPERTIES
from ..source import CampaignError, field_error

#: stands in for a pair whose calibration cannot be taken, so the rest of the file is checked
STAND_IN = {"restitution": 0.5, "static_friction": 0.5, "rolling_friction": 0.1}


def take_calibrated(data: dict, doc: Any, path: Path) -> tuple[list[CampaignError], list[str]]:
    """Fill every `interactions.<pair>: {calibration: FILE}` entry of `data` in place with
    the pair's values from FILE: (errors, warnings as 'file:line: field: message')."""
    errors: list[CampaignError] = []
    warnings: list[str] = []
    inter = data.get("interactions")
    if not isinstance(inter, dict):
        return errors, warnings
    edem = data.get("rolling_friction_convention") == "edem"
    for pair, entry in inter.items():
        if not isinstance(entry, dict) or "calibration" not in entry:
            continue
        loc = ("interactions", pair, "calibration")
        try:
            values, notes = pair_from(path, str(pair), entry, edem, data.get("materials"))
        except ValueError as exc:
            errors.append(field_error(path, doc, loc, str(exc)))
            inter[pair] = dict(STAND_IN)
            continue
        inter[pair] = values | {"calibration": entry["calibration"]}
        warnings += [str(field_error(path, doc, loc, n)) for n in notes]
    return errors, warnings


def pair_from(path: Path, pair: str, entry: dict, edem: bool, materials: Any) -> tuple[dict, list[str]]:
    """(the pair's contact values in this campaign's rolling convention, warnings) from the
    calibration.json `entry` names; ValueError says what is wrong with it."""
    ref = entry["calibration"]
    if not isinstance(ref, str) or not ref.strip():
        raise ValueError("must be the path of another campaign's calibration.json")
    others = sorted(set(entry) - {"calibration"})
    if others:
        raise ValueError(f"give the values or a calibration, not both ({', '.join(others)} beside it)")
    file = Path(os.path.normpath(path.parent / ref))
    cal = _read(file, path.parent)
    source = f"{file} (campaign {cal.get('campaign', '?')})"
    a, _, b = pair.partition("-")
    there = next((p for p in (pair, f"{b}-{a}") if any(k.rpartition(".")[0] == p for k in cal["parameters"])), None)
    if there is None:
        calibrated = sorted({k.rpartition(".")[0] for k in cal["parameters"]})
        raise ValueError(f"{source} does not calibrate {pair} (it calibrates {', '.join(calibrated) or 'nothing'})")
    checks = cal.get("verification", [])
    missed = [f"{c['test']} {c['response']} {_num(c.get('simulated_mean'))} for {c['measured']}"
              for c in checks if c.get("met") is False and c.get("target", True)]
    if missed or not cal.get("reachable", True) or not checks:
        why = (f"its verification missed: {'; '.join(missed)}" if missed else
               "its solution was not reachable" if checks else "it has no verification")
        raise ValueError(f"{source} did not converge ({why}): its {pair} is not a calibration to build on")
    notes = [f"{source}: its check {c['test']} {c['response']} (not a target) missed: "
             f"{_num(c.get('simulated_mean'))} for {c['measured']}"
             for c in checks if c.get("met") is False and not c.get("target", True)]
    params, held = cal["parameters"], cal.get("fixed", {}).get(there, {})
    values = {}
    for prop in PROPERTIES:
        p = params.get(f"{there}.{prop}")
        if p is not None:
            v = p.get("value_liggghts", p["value"]) if prop == "rolling_friction" else p["value"]
            if p.get("identified") is False and not p.get("held"):
                lo, hi = p.get("interval_95") or (None, None)
                notes.append(f"{there}.{prop} from {source} is not identified by that campaign's measurements"
                             + (f" (95 % interval {lo:.3g}..{hi:.3g})" if lo is not None else ""))
        elif f"{prop}_liggghts" in held or prop in held:   # rolling friction under its convention's key
            v = held.get(f"{prop}_liggghts", held.get(prop))
        else:
            continue
        if prop == "rolling_friction" and edem:      # calibration.json's value is LIGGGHTS'
            v = rolling_in(f"{a}-{b}", v, "liggghts", "edem")
        values[prop] = float(v)
    notes += _material_notes(file, source, (a, b), materials)
    return values, notes


def _num(v) -> str:
    return "none" if v is None else f"{v:.4g}"


def _read(file: Path, campaigns: Path) -> dict:
    """The calibration.json at `file`; when it is missing, the message names the campaign
    beside this one that an out folder of that name suggests."""
    try:
        cal = json.loads(file.read_text(encoding="utf-8"))
    except FileNotFoundError:
        maker = campaigns / f"{file.parent.name}.yaml"
        how = (f"`dem-calib run {os.path.normpath(maker)} --out {file.parent}`" if maker.exists()
               else "the campaign that calibrates this pair, with --out " + str(file.parent))
        raise ValueError(f"{file}: not found; run {how} first") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{file}: not readable as a calibration.json ({exc})") from None
    if not isinstance(cal, dict) or not isinstance(cal.get("parameters"), dict):
        raise ValueError(f"{file}: not a dem-calib calibration.json (no parameters)")
    found = problems(file.parent, (file.name,))
    if found:
        raise ValueError(f"{file}: its folder's outputs are incomplete ({'; '.join(found)}); run the campaign "
                         f"that wrote {file.parent} again (its finished runs are reused)")
    return cal


def _material_notes(file: Path, source: str, names: tuple[str, str], materials: Any) -> list[str]:
    """A warning per material of the pair whose properties differ from the ones it was
    calibrated with (the other campaign's campaign.json beside its calibration.json)."""
    try:
        theirs = json.loads((file.parent / "campaign.json").read_text(encoding="utf-8"))["materials"]
    except (OSError, ValueError, KeyError, TypeError):
        return []
    notes = []
    for name in dict.fromkeys(names):
        mine, other = (materials or {}).get(name), theirs.get(name)
        if not isinstance(mine, dict) or not isinstance(other, dict):
            continue
        differ = [f"{k} {other[k]:g} there, {mine[k]:g} here" for k in sorted(set(mine) & set(other))
                  if all(isinstance(v, (int, float)) for v in (mine[k], other[k])) and mine[k] != other[k]]
        if differ:
            notes.append(f"material {name} differs from the one {source} was calibrated with: {'; '.join(differ)}")
    return notes
