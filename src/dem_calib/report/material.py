"""The material card: the contact parameters a production simulation takes from a
calibration (material.json) and the `fix property/global` lines a LIGGGHTS deck includes
(material.liggghts).

Atom types follow the order of the campaign's `materials`. Pair values are the calibrated
ones laid over the fixed ones (build.pair_values, as every bench-test deck got them);
rolling friction in both conventions. A pair the campaign does not declare (steel-steel,
say) never acted in a bench test: the card fills its matrix entry with the values of a
declared pair of one of its materials and says so.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..benchtests.common import modulus_flags, property_lines
from ..build import pair_values
from ..execution.store import write_text
from ..machine import MACHINE_FIELDS
from ..manifest import campaign_sha256
from ..materials import youngs_modulus
from .numbers import fmt, fmt_interval, unit_of

PROPERTIES = ("restitution", "static_friction", "rolling_friction", "cohesion")


def campaign_hash(campaign) -> str:
    """sha256 of the campaign as JSON (keys sorted): which campaign a card comes from;
    without how this machine runs it (`machine.MACHINE_FIELDS`), which is not what it computes."""
    return campaign_sha256(campaign.model_dump(mode="json", exclude={"engine": set(MACHINE_FIELDS)}))


def liggghts_version(result) -> str | None:
    """The LIGGGHTS version the runs recorded (runs/<key>/spec.json), the first found."""
    runs = result.runs
    if not len(runs) or "key" not in runs:
        return None
    done = runs[runs.status == "done"] if "status" in runs else runs
    for key in list(done.key) + list(runs.key):
        spec = Path(result.out) / "runs" / str(key) / "spec.json"
        try:
            version = json.loads(spec.read_text()).get("liggghts_version")
        except (OSError, ValueError):
            continue
        if version:
            return str(version)
    return None


def _pair_name(pairs: dict, a: str, b: str) -> str | None:
    for name in (f"{a}-{b}", f"{b}-{a}"):
        if name in pairs:
            return name
    return None


def _rolling_models(campaign) -> list[str]:
    models = []
    for settings in campaign.tests.values():
        m = getattr(settings, "rolling_model", None) or "epsd2"
        if m not in models:
            models.append(m)
    return models or ["epsd2"]


def material_card(result) -> dict:
    """material.json's content."""
    c, cal = result.campaign, result.calibration or {}
    calibrated = cal.get("parameters", {})
    values = {n: p["value"] for n, p in calibrated.items()}
    in_liggghts = pair_values(c, values)                  # LIGGGHTS' rolling convention
    materials = list(c.materials)
    types = {name: i + 1 for i, name in enumerate(materials)}
    pairs = {}
    for i, a in enumerate(materials):
        for b in materials[i:]:
            declared = _pair_name(in_liggghts, a, b)
            source = declared or next((p for p in in_liggghts if a in p.split("-") or b in p.split("-")), None)
            if source is None:
                continue
            entry = {"types": [types[a], types[b]], "declared": declared is not None}
            if declared is None:
                entry["stand_in_for"] = source
            for prop in PROPERTIES:
                key = f"{source}.{prop}"
                v = {"value_liggghts": float(in_liggghts[source][prop]), "unit": unit_of(prop)}
                if prop == "rolling_friction":
                    v["value"] = float(calibrated[key]["value"]) if key in calibrated else \
                        float(getattr(c.interactions[source], prop))
                    v["convention"] = c.rolling_friction_convention
                else:
                    v["value"] = v["value_liggghts"]
                p = calibrated.get(key) if declared else None
                v["calibrated"] = p is not None
                if p is not None:
                    v["interval_95"] = p.get("interval_95")
                    if "interval_95_liggghts" in p:
                        v["interval_95_liggghts"] = p["interval_95_liggghts"]
                    v["identified"] = bool(p.get("identified", False))
                    v["screened_out"] = bool(p.get("screened_out", False))
                entry[prop] = dict(sorted(v.items()))
            pairs[f"{a}-{b}"] = entry
    mats = {}
    for name, m in c.materials.items():
        d = m.model_dump()
        mats[name] = {"atom_type": types[name], "youngs_modulus": youngs_modulus(m.shear_modulus, m.poisson),
                      "poisson": m.poisson, "shear_modulus": m.shear_modulus, "density": m.density,
                      **({"radius": d["radius"]} if d.get("radius") else {})}
    cohesion = any(pairs[p]["cohesion"]["value_liggghts"] > 0 for p in pairs)
    models = _rolling_models(c)
    pair_style = ("gran model hertz tangential history " + ("cohesion sjkr " if cohesion else "")
                  + f"rolling_friction {models[0]}" + (" tangential_reduce on" if cohesion else ""))
    evidence = [{k: v.get(k) for k in ("test", "response", "conditions", "measured", "measured_std", "simulated_mean",
                                       "simulated_std", "n", "error", "error_percent", "tolerance", "met", "held_out")}
                for v in cal.get("verification", [])]
    return {"campaign": c.name, "campaign_sha256": campaign_hash(c), "liggghts_version": liggghts_version(result),
            "calibrated": bool(calibrated), "met": cal.get("met"),
            "rolling_friction_convention": c.rolling_friction_convention,
            "contact_model": {"pair_style": pair_style, "rolling_model": models[0], "rolling_models_of_tests": models,
                              "cohesion_model": "sjkr" if cohesion else None,
                              "wall": f"wall/gran model hertz tangential history rolling_friction {models[0]}"},
            "atom_types": types, "materials": mats,
            "flags": modulus_flags([mats[n]["youngs_modulus"] for n in materials]),
            "pairs": pairs, "evidence": evidence}


def campaign_types(card: dict) -> list[str]:
    """The material of each atom type 1..N in the campaign's own order."""
    return sorted(card["atom_types"], key=card["atom_types"].get)


def type_map(card: dict, given: list[tuple[str, int]]) -> list[str]:
    """The material of each atom type 1..N of a production deck from (material, type)
    pairs (a material may fill several types); a ValueError names a type left without a
    material, one given twice, or a material the card does not hold."""
    out: dict[int, str] = {}
    held = [m for m in card["materials"] if any(m in p.split("-") for p in card["pairs"])]
    for material, t in given:
        if material not in held:
            raise ValueError(f"{material!r} is not a material of this card's contacts ({', '.join(held)}); "
                             "a deck's other materials need a card of their own with their pairs to these")
        if t < 1 or t in out:
            raise ValueError(f"type {t} " + ("is given twice" if t in out else "is not an atom type (1 or more)"))
        out[t] = material
    missing = [t for t in range(1, max(out, default=0) + 1) if t not in out]
    if missing or not out:
        raise ValueError(f"type {missing[0] if missing else 1} has no material: every type up to the deck's count "
                         "needs one (a material may fill several, e.g. steel=2,steel=3)")
    return [out[t] for t in sorted(out)]


def _pair(card: dict, a: str, b: str, prop: str) -> float:
    """A pair's value (LIGGGHTS' convention); 0 where the card holds no pair of either
    material (a material no declared pair names: `type_map` keeps it out of a deck)."""
    name = _pair_name(card["pairs"], a, b)
    return card["pairs"][name][prop]["value_liggghts"] if name else 0.0


def card_lines(card: dict, types: list[str] | None = None) -> list[str]:
    """The `fix property/global` lines of the card (LIGGGHTS' rolling convention, 6
    significant digits) for a deck whose atom type i + 1 is material `types[i]` (default:
    the campaign's order)."""
    types = types or campaign_types(card)

    def matrix(prop):
        return [[_pair(card, a, b, prop) for b in types] for a in types]
    mats = card["materials"]
    return property_lines([mats[x]["youngs_modulus"] for x in types], [mats[x]["poisson"] for x in types],
                          matrix("restitution"), matrix("static_friction"), matrix("rolling_friction"),
                          matrix("cohesion"), number=lambda v: f"{float(v):.6g}")


def _material_text(m: dict) -> str:
    """'radius 0.001 m, density 1610 kg/m3, E 2.72e+06 Pa, G 1e+06 Pa, Poisson 0.36': what
    the values hold for (a grain's radius where the material is a particle's)."""
    radius = f"radius {m['radius']:.6g} m, " if m.get("radius") else ""
    return (f"{radius}density {m['density']:.6g} kg/m3, E {m['youngs_modulus']:.6g} Pa, "
            f"G {m['shear_modulus']:.6g} Pa, Poisson {m['poisson']:.6g}")


def card_liggghts(card: dict, types: list[str] | None = None) -> str:
    """material.liggghts: comments naming the atom types and the values' provenance, the
    soft/hard particle switches the moduli need, and the property lines, for a deck whose
    atom type i + 1 is material `types[i]` (default: the campaign's order)."""
    types = types or campaign_types(card)
    used = {frozenset((a, b)) for a in types for b in types}
    out = [f"# dem-calib material card of campaign {card['campaign']} (campaign sha256 {card['campaign_sha256']})",
           f"# calibrated with LIGGGHTS {card['liggghts_version'] or 'unknown'}; include after create_box "
           f"with {len(types)} atom types",
           "# atom types: " + ", ".join(f"{i} = {x}" for i, x in enumerate(types, 1)),
           *(f"# {x}: {_material_text(card['materials'][x])}" for x in dict.fromkeys(types)),
           f"# contact model: pair_style {card['contact_model']['pair_style']}",
           "#                pair_coeff * *",
           f"#   walls:       fix ... {card['contact_model']['wall']} ...",
           "# rolling friction below is in LIGGGHTS' convention (torque limit mu_r |Fn| R*, R* = R/2 for equal spheres)"]
    for pair, entry in card["pairs"].items():
        if frozenset(pair.split("-")) not in used:
            continue
        if not entry["declared"]:
            out.append(f"# {pair}: not declared by the campaign (never acted in a bench test); "
                       f"{entry['stand_in_for']}'s values stand in")
            continue
        for prop in PROPERTIES:
            v = entry[prop]
            text = f"{prop} {fmt(v['value_liggghts'], v['unit'])}"
            if v.get("convention") == "edem" and v["value"] != v["value_liggghts"]:
                text += f" (EDEM's {fmt(v['value'])})"
            if v["calibrated"]:
                text += (f" calibrated {fmt_interval(v.get('interval_95_liggghts') or v.get('interval_95'), v['unit'])}"
                         + ("" if v.get("identified") else " NOT identified"))
            out.append(f"# {pair} {text}")
    flags = modulus_flags([card["materials"][x]["youngs_modulus"] for x in types])
    if flags["soft_particles"]:
        out.append("soft_particles  yes")
    if flags["hard_particles"]:
        out.append("hard_particles  yes")
    out += card_lines(card, types)
    return "\n".join(out) + "\n"


def write_card_for(folder: Path, given: list[tuple[str, int]], out: Path | None = None) -> Path:
    """The finished calibration's card (FOLDER/material.json) for a production deck's atom
    types, written to `out` (default FOLDER/material-<N>types.liggghts); a ValueError says
    what is missing or wrong."""
    folder = Path(folder)
    try:
        card = json.loads((folder / "material.json").read_text())
    except (OSError, ValueError):
        card = None
    if not isinstance(card, dict) or not all(isinstance(card.get(k), dict) for k in ("materials", "pairs",
                                                                                     "atom_types", "contact_model")):
        raise ValueError(f"{folder}: no readable material.json (missing, damaged, or not dem-calib's); run the "
                         "campaign again into this folder to write it")
    types = type_map(card, given)
    out = Path(out) if out else folder / f"material-{len(types)}types.liggghts"
    write_text(out, card_liggghts(card, types))
    return out
