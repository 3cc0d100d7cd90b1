"""The material card: the contact parameters a production simulation takes from a
calibration (material.json), the lines a LIGGGHTS deck includes (material.liggghts: the
`fix property/global` lines, the contact model's `pair_style` and `pair_coeff`, a mesh
`fix wall/gran` line to complete, the calibration's timestep) and the same values as EDEM
takes them (material_edem.csv).

Atom types follow the order of the campaign's `materials`. Pair values are the calibrated
ones laid over the fixed ones (build.pair_values, as every bench-test deck got them);
rolling friction in both conventions (`value_liggghts`, `value_edem`). A pair the campaign does not declare (steel-steel,
say) never acted in a bench test: the card fills its matrix entry with the values of a
declared pair of one of its materials and says so.
"""

from __future__ import annotations

import csv
import io
import json
import re
from pathlib import Path

from ..benchtests.common import modulus_flags, property_lines, size_classes
from ..execution.build import build_run, pair_values
from ..execution.store import write_json, write_text
from ..execution.profile import MACHINE_FIELDS
from ..manifest import campaign_sha256
from ..materials import rayleigh_time, rolling_in, youngs_modulus
from ..numbers import fmt, fmt_interval, unit_of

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


def pair_style_args(cohesion: bool, rolling_model: str, tangential_reduce: bool = True) -> str:
    """The `pair_style` arguments as every bench-test template writes them
    (templates/*.j2): `gran model hertz tangential history [cohesion sjkr] rolling_friction
    <model> [tangential_reduce on]`; `tangential_reduce on` (the tests' default) with
    cohesion keeps SJKR with epsd2 from injecting energy (DESIGN section 5); a campaign's
    tests may turn it off (LIGGGHTS' default), so that friction holds the cohesive load."""
    return ("gran model hertz tangential history " + ("cohesion sjkr " if cohesion else "")
            + f"rolling_friction {rolling_model}" + (" tangential_reduce on" if cohesion and tangential_reduce else ""))


def tangential_reduce(campaign) -> bool:
    """The campaign's `tangential_reduce` (one for all its tests: the schema refuses two)."""
    return all(getattr(s, "tangential_reduce", True) for s in campaign.tests.values())


def wall_model_args(cohesion: bool, rolling_model: str) -> str:
    """The model part of a `fix wall/gran` line as the templates write it: `wall/gran model
    hertz tangential history [cohesion sjkr] rolling_friction <model>` (the templates' walls
    carry `cohesion sjkr` where the wall contact's cohesion acts, and never
    `tangential_reduce`)."""
    return ("wall/gran model hertz tangential history " + ("cohesion sjkr " if cohesion else "")
            + f"rolling_friction {rolling_model}")


#: the placeholders of the card's mesh-wall line, for the user to replace
MESH_PLACEHOLDERS = ("<N_MESHES>", "<MESH_IDS>")


def wall_mesh_line(wall_model: str) -> str:
    """`fix walls all <wall model> mesh n_meshes <N_MESHES> meshes <MESH_IDS>`: LIGGGHTS
    allows one `wall/gran` of style mesh, so every mesh goes into it; the placeholders are the
    count and the IDs of the deck's `fix mesh/surface` meshes (each `type` a wall material's
    atom type)."""
    return f"fix walls all {wall_model} mesh n_meshes {MESH_PLACEHOLDERS[0]} meshes {MESH_PLACEHOLDERS[1]}"


def _wall_cohesion(pairs: dict, types: list[str] | None = None) -> bool:
    """Whether a wall contact has cohesion: a declared pair of two different materials (the
    pairs the rolling conventions treat as particle-wall) with cohesion > 0, among the
    `types` of a deck when given."""
    keep = set(types) if types else None
    for name, entry in pairs.items():
        a, _, b = name.partition("-")
        if a != b and entry["declared"] and entry["cohesion"]["value_liggghts"] > 0 \
                and (keep is None or {a, b} <= keep):
            return True
    return False


_TIMESTEP = re.compile(r"^\s*timestep\s+(\S+)", re.MULTILINE)


def deck_timestep(text: str) -> float | None:
    """The value of a deck's `timestep` command (s), or None."""
    m = _TIMESTEP.search(text)
    try:
        return float(m.group(1)) if m else None
    except ValueError:
        return None


def _test_decks(result) -> dict[str, tuple[str, list[str]]]:
    """test -> (source, the decks its runs used): the finished runs' runs/<key>/in.deck
    ("runs"); a test without one gets its deck rendered at the calibrated values, as a run
    would get it ("rendered"; no LIGGGHTS runs)."""
    c, out = result.campaign, {}
    runs = result.runs
    if len(runs) and {"key", "test"} <= set(runs.columns):
        done = runs[runs.status == "done"] if "status" in runs else runs
        for test, key in zip(done.test, done.key):
            try:
                deck = (Path(result.out) / "runs" / str(key) / "in.deck").read_text()
            except OSError:
                continue
            if test in c.tests:
                out.setdefault(test, ("runs", []))[1].append(deck)
    values = {n: p["value"] for n, p in ((result.calibration or {}).get("parameters") or {}).items()}
    for test in c.tests:
        if test not in out:
            try:
                deck = build_run(c, test, values, 0, "unknown").files.get("in.deck", "")
            except (ValueError, KeyError, TypeError):
                continue
            out[test] = ("rendered", [deck])
    return out


def run_timesteps(result) -> list[dict]:
    """Per bench test: the timestep its runs used (s; the largest where runs differ) and
    its fraction of the Rayleigh time (`materials.rayleigh_time`) of the test material's
    smallest grain (the radius the decks choose their timestep for: the material's radius,
    less the radius spread where one is set)."""
    c, out = result.campaign, []
    for test, (source, decks) in _test_decks(result).items():
        dts = [dt for dt in map(deck_timestep, decks) if dt]
        if not dts:
            continue
        settings = c.tests[test]
        name = settings.material
        m = c.materials[name]
        entry = {"test": test, "material": name, "timestep_s": max(dts), "source": source,
                 "runs": len(dts) if source == "runs" else 0}
        if min(dts) != max(dts):
            entry["timestep_s_smallest"] = min(dts)
        radius = getattr(m, "radius", None)
        if radius:
            r = min(size_classes(radius, getattr(settings, "radius_spread", 0.0) or 0.0).radii)
            t_r = rayleigh_time(r, m.density, m.shear_modulus, m.poisson)
            entry |= {"radius_m": r, "rayleigh_time_s": t_r, "rayleigh_fraction": max(dts) / t_r}
        out.append(entry)
    return out


TIMESTEP_RULE = ("the test whose runs used the smallest fraction of the Rayleigh time: a production deck at or "
                 "under that fraction of the Rayleigh time of its own smallest grains integrates every contact at "
                 "least as finely as the calibration did")


def _timestep(result) -> dict | None:
    """material.json's `timestep`: the headline (`TIMESTEP_RULE`) and every test's."""
    tests = run_timesteps(result)
    if not tests:
        return None
    rated = [t for t in tests if "rayleigh_fraction" in t]
    head = min(rated, key=lambda t: t["rayleigh_fraction"]) if rated else min(tests, key=lambda t: t["timestep_s"])
    return {**{k: head[k] for k in ("timestep_s", "rayleigh_fraction", "rayleigh_time_s", "radius_m", "material",
                                     "test", "source") if k in head},
            "rule": TIMESTEP_RULE, "by_test": tests}


def _rolling_entry(v: dict, source: str, p: dict | None, convention: str) -> dict:
    """Rolling friction under both conventions' keys: value_liggghts and value_edem (and
    interval_95_liggghts, interval_95_edem where calibrated), by the source pair's geometry
    (`materials.rolling_in`: particle-particle halves, particle-wall keeps)."""
    to_edem = lambda x: rolling_in(source, x, "liggghts", "edem")  # noqa: E731
    v["value_edem"] = to_edem(v["value_liggghts"])
    if p is not None:
        iv = p.get("interval_95")
        lig = p.get("interval_95_liggghts") or (iv if convention == "liggghts" else None)
        v["interval_95_liggghts"] = lig
        v["interval_95_edem"] = (iv if convention == "edem" else [to_edem(x) for x in lig] if lig else None)
    return v


CONVENTIONS = {
    "liggghts": "LIGGGHTS' rolling convention: torque limit mu_r |Fn| R*, R* = R1 R2/(R1+R2) (R/2 for two equal "
                "spheres); value_liggghts, interval_95_liggghts; what material.liggghts holds",
    "edem": "EDEM's rolling convention: torque limit mu_r |Fn| R (the particle's radius); value_edem, "
            "interval_95_edem; a particle-particle value is half LIGGGHTS', a particle-wall value the same",
    "value": "value and interval_95 are in the campaign's rolling_friction_convention (named in `convention`)",
}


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
                    v["informed"] = bool(p.get("informed", True))
                if prop == "rolling_friction":
                    v = _rolling_entry(v, source, p, c.rolling_friction_convention)
                entry[prop] = dict(sorted(v.items()))
            pairs[f"{a}-{b}"] = entry
    mats = {}
    for name, m in c.materials.items():
        d = m.model_dump()
        mats[name] = {"atom_type": types[name], "youngs_modulus": youngs_modulus(m.shear_modulus, m.poisson),
                      "poisson": m.poisson, "shear_modulus": m.shear_modulus, "density": m.density,
                      **({"radius": d["radius"]} if d.get("radius") else {})}
    cohesion = any(pairs[p]["cohesion"]["value_liggghts"] > 0 for p in pairs)
    wall_cohesion = _wall_cohesion(pairs)
    models = _rolling_models(c)
    reduce = tangential_reduce(c)
    wall = wall_model_args(wall_cohesion, models[0])
    evidence = [{k: v.get(k) for k in ("test", "response", "conditions", "measured", "measured_std", "simulated_mean",
                                       "simulated_std", "n", "error", "error_percent", "tolerance", "met", "held_out")}
                for v in cal.get("verification", [])]
    return {"campaign": c.name, "campaign_sha256": campaign_hash(c), "liggghts_version": liggghts_version(result),
            "calibrated": bool(calibrated), "met": cal.get("met"),
            "rolling_friction_convention": c.rolling_friction_convention,
            "rolling_friction_conventions": CONVENTIONS,
            "timestep": _timestep(result),
            "contact_model": {"pair_style": pair_style_args(cohesion, models[0], reduce), "pair_coeff": "* *",
                              "rolling_model": models[0], "rolling_models_of_tests": models,
                              "cohesion_model": "sjkr" if cohesion else None, "tangential_reduce": cohesion and reduce,
                              "wall": wall, "wall_cohesion": wall_cohesion, "wall_mesh_line": wall_mesh_line(wall),
                              "wall_placeholders": list(MESH_PLACEHOLDERS)},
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


def _timestep_comments(card: dict) -> list[str]:
    """The card's timestep as comments: the calibration's (`TIMESTEP_RULE`), its fraction
    of the Rayleigh time and for which grains, and every test's."""
    t = card.get("timestep")
    if not t:
        return ["# timestep: not known to this card (no run's deck was found, or its material.json predates it); "
                "0.15-0.3 of the Rayleigh time T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766) of the smallest grains "
                "is safe for heaps"]
    if "rayleigh_fraction" not in t:
        return [f"# timestep: the calibration's runs used {t['timestep_s']:.6g} s (test {t['test']})"]
    out = [f"# timestep: the calibration's runs used {t['timestep_s']:.6g} s = {t['rayleigh_fraction']:.6g} of the "
           f"Rayleigh time {t['rayleigh_time_s']:.6g} s of {t['material']} grains of radius {t['radius_m']:.6g} m "
           f"(test {t['test']}, the smallest fraction of any test)",
           f"#   a production deck: timestep <= {t['rayleigh_fraction']:.6g} * T_R of its own smallest grains, "
           "T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766)"]
    if len(t.get("by_test", [])) > 1:
        out.append("#   per test: " + "; ".join(
            f"{x['test']} {x['timestep_s']:.6g} s" + (f" ({x['rayleigh_fraction']:.6g} T_R, r {x['radius_m']:.6g} m)"
                                                       if "rayleigh_fraction" in x else "")
            for x in t["by_test"]))
    return out


def _wall_types(card: dict, types: list[str]) -> str:
    walls = [f"{i} = {x}" for i, x in enumerate(types, 1) if not card["materials"][x].get("radius")]
    return ", ".join(walls) if walls else "a wall material's type"


def card_liggghts(card: dict, types: list[str] | None = None) -> str:
    """material.liggghts: comments naming the atom types, the values' provenance and the
    calibration's timestep, the soft/hard particle switches the moduli need, the property
    lines, the contact model's `pair_style` and `pair_coeff` lines (as the bench-test
    templates write them; `cohesion sjkr ... tangential_reduce on` where the deck's
    cohesion line is written) and a commented `fix wall/gran` line for meshes with its
    placeholders marked, for a deck whose atom type i + 1 is material `types[i]` (default:
    the campaign's order)."""
    types = types or campaign_types(card)
    used = {frozenset((a, b)) for a in types for b in types}
    model = card["contact_model"]
    rolling_model = model.get("rolling_model") or "epsd2"
    properties = card_lines(card, types)
    cohesion = any(" cohesionEnergyDensity " in line for line in properties)
    wall = wall_model_args(_wall_cohesion(card["pairs"], types), rolling_model)
    out = [f"# dem-calib material card of campaign {card['campaign']} (campaign sha256 {card['campaign_sha256']})",
           f"# calibrated with LIGGGHTS {card['liggghts_version'] or 'unknown'}; include after create_box "
           f"with {len(types)} atom types",
           "# atom types: " + ", ".join(f"{i} = {x}" for i, x in enumerate(types, 1)),
           *(f"# {x}: {_material_text(card['materials'][x])}" for x in dict.fromkeys(types)),
           *_timestep_comments(card),
           "# rolling friction below is in LIGGGHTS' convention (torque limit mu_r |Fn| R*, R* = R/2 for equal spheres); "
           "EDEM's (R) beside it"]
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
            if prop == "rolling_friction" and "value_edem" in v:
                text += f" (EDEM's {fmt(v['value_edem'])})"
            elif v.get("convention") == "edem" and v["value"] != v["value_liggghts"]:
                text += f" (EDEM's {fmt(v['value'])})"
            if v["calibrated"] and not v.get("informed", True):
                text += " declared value, not informed by the measurements (measure what answers to it)"
            elif v["calibrated"]:
                text += (f" calibrated {fmt_interval(v.get('interval_95_liggghts') or v.get('interval_95'), v['unit'])}"
                         + ("" if v.get("identified") else " NOT identified"))
            out.append(f"# {pair} {text}")
    flags = modulus_flags([card["materials"][x]["youngs_modulus"] for x in types])
    if flags["soft_particles"]:
        out.append("soft_particles  yes")
    if flags["hard_particles"]:
        out.append("hard_particles  yes")
    out += properties
    out += ["# the contact model the calibration ran (a later pair_style in the deck replaces it):",
            f"pair_style      {pair_style_args(cohesion, rolling_model, model.get('tangential_reduce', True))}",
            "pair_coeff      * *",
            f"# walls: mesh walls of wall-material types ({_wall_types(card, types)}) take this model. LIGGGHTS allows "
            "one wall/gran of style mesh: REPLACE <N_MESHES> with the number of your fix mesh/surface meshes and "
            "<MESH_IDS> with their IDs, then uncomment:",
            f"# {wall_mesh_line(wall)}",
            f"#   (a primitive wall takes the same model: fix ID all {wall} primitive type T zplane Z)"]
    return "\n".join(out) + "\n"


EDEM_COLUMNS = ("kind", "material", "other", "poisson", "shear_modulus_Pa", "density_kg_m3", "restitution",
                "static_friction", "rolling_friction_edem", "rolling_friction_liggghts", "note")


def edem_rows(card: dict) -> list[dict]:
    """The card as EDEM's two tables in one: a `material` row per material of a declared
    pair (Poisson ratio, shear modulus, density) and an `interaction` row per declared pair
    (restitution, static friction, rolling friction in EDEM's convention with LIGGGHTS'
    beside it). Stand-in pairs are left out (they never acted); cohesion (LIGGGHTS' SJKR
    energy density) has no EDEM equivalent and is named in the note."""
    held = [m for m in card["materials"] if any(m in p.split("-") for p, e in card["pairs"].items() if e["declared"])]
    rows = [{"kind": "material", "material": m, "poisson": card["materials"][m]["poisson"],
             "shear_modulus_Pa": card["materials"][m]["shear_modulus"],
             "density_kg_m3": card["materials"][m]["density"]} for m in held]
    for pair, e in card["pairs"].items():
        if not e["declared"]:
            continue
        a, _, b = pair.partition("-")
        rf = e["rolling_friction"]
        note = (f"cohesion {e['cohesion']['value_liggghts']:.6g} J/m3 is LIGGGHTS' SJKR energy density; EDEM's "
                "cohesion models differ: calibrate them in EDEM") if e["cohesion"]["value_liggghts"] > 0 else ""
        rows.append({"kind": "interaction", "material": a, "other": b,
                     "restitution": e["restitution"]["value_liggghts"],
                     "static_friction": e["static_friction"]["value_liggghts"],
                     "rolling_friction_edem": rf.get("value_edem", rolling_in(f"{a}-{b}", rf["value_liggghts"], "liggghts", "edem")),
                     "rolling_friction_liggghts": rf["value_liggghts"], "note": note})
    return rows


def card_edem_csv(card: dict) -> str:
    """material_edem.csv: `edem_rows` with numbers to 6 significant digits."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=EDEM_COLUMNS, lineterminator="\n")
    w.writeheader()
    for row in edem_rows(card):
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    return buf.getvalue()


def write_card(result) -> list[Path]:
    """The card's three files in the output folder: material.json, material.liggghts and
    material_edem.csv (EDEM's convention)."""
    card, out = material_card(result), Path(result.out)
    write_json(out / "material.json", card)
    write_text(out / "material.liggghts", card_liggghts(card))
    write_text(out / "material_edem.csv", card_edem_csv(card))
    return [out / "material.json", out / "material.liggghts", out / "material_edem.csv"]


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
