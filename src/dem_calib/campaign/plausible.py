"""Physical domains and plausible ranges of what users type, in one place.

Every quantity a campaign, a measurement, `simulate --set` or `measure` takes has a
physical domain (outside it the number cannot be meant: an error) and a plausible range.
Outside the plausible range a number that a unit slip brings back into it (a density in
g/cm3, a radius in mm, an angle in radians, a friction typed as its angle, a restitution
in percent) is a "slip", which a campaign refuses unless its line is marked
`# dem-calib: plausible` (config); any other implausible number is a warning. Every
message names the likely slip. `campaign_findings` adds the campaign's other warnings:
a friction range from 0, a measurement without a std.

`check(quantity, value)` gives a `Finding` or None; `setting_quantity`,
`response_quantity` and `PROPERTY_QUANTITY` say which quantity a field is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

from ..materials import MIN_RESTITUTION


@dataclass(frozen=True)
class Finding:
    level: str            # "error", "slip" (implausible, explained by a unit slip) or "warning"
    message: str


@dataclass(frozen=True)
class Slip:
    """A unit a number is often typed in by mistake: `convert` takes it to the quantity's
    unit, `say` tells the converted value ("mm (0.001 m)")."""
    say: Callable[[float, float], str]
    convert: Callable[[float], float]


@dataclass(frozen=True)
class Quantity:
    what: str
    unit: str
    domain: tuple[float, float]           # physical: outside is an error
    plausible: tuple[float, float]        # outside (inside the domain) is a warning, or a slip
    low_open: bool = False                # the domain excludes its lower end
    slips: tuple[Slip, ...] = ()

    def range_text(self, lo: float, hi: float, low_open: bool = False) -> str:
        u = f" {self.unit}" if self.unit not in ("", "1") else ""
        return f"{'above' if low_open else 'at least'} {lo:g}{u}" if math.isinf(hi) else \
            f"{'(' if low_open else '['}{lo:g}, {hi:g}]{u}"

    def hint(self, v: float) -> str | None:
        """'did you mean mm (0.001 m)?': the unit slips that bring `v` into the plausible
        range, or None when none does."""
        lo, hi = self.plausible
        says = []
        for slip in self.slips:
            try:
                c = slip.convert(v)
            except (ValueError, OverflowError):
                continue
            if math.isfinite(c) and lo <= c <= hi and not (self.low_open and c <= lo):
                says.append(slip.say(v, c))
        return f"did you mean {' or '.join(says)}?" if says else None


def _unit(v: float, unit: str) -> str:
    return f"{v:g} {unit}" if unit not in ("", "1") else f"{v:g}"


def _typed_in(unit: str, factor: float, si: str, fmt: str = "g") -> Slip:
    """A value typed in `unit`, `factor` of which make one of the SI unit `si`."""
    return Slip(lambda v, c: f"{unit} ({c:{fmt}} {si})", lambda v: v * factor)


MM = _typed_in("mm", 1e-3, "m")
RADIANS = Slip(lambda v, c: f"radians ({c:.3g} deg)", math.degrees)
G_CM3 = _typed_in("g/cm3", 1e3, "kg/m3")
MPA, GPA = _typed_in("MPa", 1e6, "Pa"), _typed_in("GPa", 1e9, "Pa")
MM_S = _typed_in("mm/s", 1e-3, "m/s")
FRICTION_ANGLE = Slip(lambda v, c: f"an angle in degrees (tan({v:g} deg) = {c:.3g})",
                      lambda v: math.tan(math.radians(v)) if 0 < v < 90 else math.nan)
PERCENT = Slip(lambda v, c: f"a percentage ({c:g})", lambda v: v / 100 if v > 1 else math.nan)

INF = math.inf

QUANTITIES: dict[str, Quantity] = {
    "density": Quantity("density", "kg/m3", (25, 25_000), (100, 20_000), slips=(G_CM3,)),
    "shear_modulus": Quantity("shear modulus", "Pa", (100, 1e12), (1e4, 5e11), slips=(MPA, GPA)),
    "youngs_modulus": Quantity("Young's modulus", "Pa", (100, 3e12), (2.5e4, 1.5e12), slips=(MPA, GPA)),
    "grain_radius": Quantity("grain radius", "m", (1e-6, 0.1), (1e-5, 0.02), slips=(MM,)),
    "length": Quantity("length", "m", (0, 10), (0, 3), slips=(MM,)),
    "speed": Quantity("speed", "m/s", (0, 50), (1e-4, 20), low_open=True, slips=(MM_S,)),
    "angle": Quantity("angle", "deg", (0, 90), (2, 88), slips=(RADIANS,)),
    "setting_angle": Quantity("angle", "deg", (0, 90), (0, 90)),
    "angle_spread": Quantity("angle spread", "deg", (0, 90), (0, 20)),
    "time": Quantity("time", "s", (0, 1e4), (0, 100)),
    "mass_flow": Quantity("mass flow rate", "kg/s", (0, 1e4), (0, 100)),
    "fraction": Quantity("fraction", "1", (0, 1), (0, 1)),
    "count": Quantity("count", "", (0, INF), (0, INF)),
    "restitution": Quantity("restitution", "1", (MIN_RESTITUTION, 1), (MIN_RESTITUTION, 1), low_open=True,
                            slips=(PERCENT,)),
    "measured_restitution": Quantity("restitution", "1", (0, 1), (0.05, 1), slips=(PERCENT,)),
    "static_friction": Quantity("static friction", "1", (0, 10), (0, 1.5), slips=(FRICTION_ANGLE,)),
    "rolling_friction": Quantity("rolling friction", "1", (0, 10), (0, 1.0), slips=(FRICTION_ANGLE,)),
    "cohesion": Quantity("cohesion energy density", "J/m3", (0, 1e8), (0, 1e6)),
}

#: contact properties (interactions, parameters, `--set <pair>.<property>`)
PROPERTY_QUANTITY = {"restitution": "restitution", "static_friction": "static_friction",
                     "rolling_friction": "rolling_friction", "cohesion": "cohesion"}

#: material fields
MATERIAL_QUANTITY = {"density": "density", "shear_modulus": "shear_modulus", "youngs_modulus": "youngs_modulus",
                     "radius": "grain_radius"}

_LENGTH_WORDS = ("radius", "height", "length", "diameter", "depth", "width", "distance", "clearance",
                 "penetration", "margin", "burial_top", "burial_bottom")


def setting_quantity(name: str, description: str | None = None) -> str | None:
    """The quantity of a bench-test setting, by its name (and description), or None."""
    desc = description or ""
    if "in radii" in desc or "fraction" in name or "spread" in name:
        return None
    if name == "grain_radius":
        return "grain_radius"
    if name.endswith("_deg"):
        return "setting_angle"
    if name.endswith("_speed"):
        return "speed"
    if any(name.endswith(w) or name == w for w in _LENGTH_WORDS):
        return "length"
    return None


_RESPONSE_BY_NAME = {"restitution": "measured_restitution", "static_friction": "static_friction",
                     "rolling_friction": "rolling_friction", "rolling_friction_eq12": "rolling_friction",
                     "pick_rate": "fraction", "exposed_rate": "fraction", "solid_fraction": "fraction",
                     "fill_fraction_actual": "fraction", "discharged_fraction": "fraction",
                     "clears_plate": "fraction", "rolled": "fraction"}
_RESPONSE_BY_UNIT = {"deg": "angle", "m": "length", "s": "time", "kg/s": "mass_flow", "kg/m3": "density",
                     "count": "count"}


def response_quantity(name: str, unit: str) -> str | None:
    """The quantity of a measured response of unit `unit` (a bench test's `responses`)."""
    if name in _RESPONSE_BY_NAME:
        return _RESPONSE_BY_NAME[name]
    if unit == "deg" and name.endswith("_spread"):
        return "angle_spread"
    if unit in ("kg/s",) and name.endswith("_spread"):
        return "mass_flow"
    return _RESPONSE_BY_UNIT.get(unit)


def is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check(quantity: str, value: Any, name: str | None = None) -> Finding | None:
    """An error outside the quantity's physical domain; outside its plausible range a
    "slip" when a unit slip brings it back (the message names the unit), else a warning;
    None when `value` is fine or not a number. A campaign refuses slips unless marked
    (config); a command-line value only warns."""
    if not is_number(value):
        return None
    v = float(value)
    if not math.isfinite(v):
        return Finding("error", f"{value} is not a finite number")
    q = QUANTITIES[quantity]
    what = name or q.what
    lo, hi = q.domain
    below = v <= lo if q.low_open else v < lo
    if below or v > hi:
        hint = q.hint(v)
        if v < 0 and lo >= 0:
            text = f"{what} {_unit(v, q.unit)} is negative: it must be {q.range_text(lo, hi, q.low_open)}"
        else:
            text = f"{what} {_unit(v, q.unit)} is not physical: it must be {q.range_text(lo, hi, q.low_open)}"
        return Finding("error", text + (f": {hint}" if hint else ""))
    plo, phi = q.plausible
    if v < plo or v > phi:
        hint = q.hint(v)
        return Finding("slip" if hint else "warning", f"{what} {_unit(v, q.unit)} is implausible (usual range "
                       f"{q.range_text(plo, phi)})" + (f": {hint}" if hint else ""))
    return None


def campaign_findings(data: dict) -> list[tuple[str, tuple, str]]:
    """(level, loc, message) of every number of a campaign's plain data outside its
    domain (error) or plausible range (warning), and every non-finite number (error);
    loc is the field's path, as pydantic's error locations are."""
    from ..benchtests import REGISTRY
    out: list[tuple[str, tuple, str]] = []

    def add(loc, quantity, value, name=None):
        f = check(quantity, value, name)
        if f:
            out.append((f.level, loc, f.message))

    def walk(node, loc):
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, (*loc, k))
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, (*loc, i))
        elif isinstance(node, float) and not math.isfinite(node):
            out.append(("error", loc, f"{node} is not a finite number"))

    walk(data, ())
    finite = {loc for level, loc, _ in out}

    def fine(loc):
        return loc not in finite

    materials = data.get("materials") if isinstance(data.get("materials"), dict) else {}
    for name, m in materials.items():
        if isinstance(m, dict):
            for field, q in MATERIAL_QUANTITY.items():
                if fine(("materials", name, field)):
                    add(("materials", name, field), q, m.get(field), field)
    inter = data.get("interactions") if isinstance(data.get("interactions"), dict) else {}
    for pair, vals in inter.items():
        if isinstance(vals, dict):
            for prop, q in PROPERTY_QUANTITY.items():
                if fine(("interactions", pair, prop)):
                    add(("interactions", pair, prop), q, vals.get(prop), prop)
    params = data.get("parameters") if isinstance(data.get("parameters"), dict) else {}
    for key, rng in params.items():
        prop = str(key).rpartition(".")[2]
        if isinstance(rng, dict) and prop in PROPERTY_QUANTITY:
            for end in ("low", "high"):
                if fine(("parameters", key, end)):
                    add(("parameters", key, end), PROPERTY_QUANTITY[prop], rng.get(end), f"{prop} {end}")
            if prop.endswith("friction") and rng.get("low") == 0:
                out.append(("warning", ("parameters", key, "low"),
                            f"the range includes 0: the design runs {prop.replace('_', ' ')} 0, no friction at "
                            "all (grains roll or slide away); start it above 0 unless that is meant"))
    tests = data.get("tests") if isinstance(data.get("tests"), dict) else {}

    def settings_of(template):
        t = REGISTRY.get(template) if isinstance(template, str) else None
        return t.Settings.model_fields if t else {}

    for name, t in tests.items():
        if not isinstance(t, dict):
            continue
        fields = settings_of(t.get("template"))
        for field, value in t.items():
            q = setting_quantity(field, fields[field].description) if field in fields else None
            if q and fine(("tests", name, field)):
                add(("tests", name, field), q, value, field)
    rows = [(("measurements", i), m) for i, m in enumerate(_list(data.get("measurements")))]
    rows += [(("levels", j, "measurements", i), m) for j, level in enumerate(_list(data.get("levels")))
             if isinstance(level, dict) for i, m in enumerate(_list(level.get("measurements")))]
    for where, m in rows:
        if not isinstance(m, dict):
            continue
        t = tests.get(m.get("test")) if isinstance(m.get("test"), str) else None
        template = t.get("template") if isinstance(t, dict) else None
        bench = REGISTRY.get(template) if isinstance(template, str) else None
        if bench is None:
            continue
        unit = bench.responses.get(m.get("response"))
        if unit and is_number(m.get("value")):
            out += _std_findings(where, m, unit)
        q = response_quantity(m.get("response"), unit) if unit else None
        if q and fine((*where, "value")):
            add((*where, "value"), q, m.get("value"), f"measured {m.get('response')}")
        fields = bench.Settings.model_fields
        for field, value in m.items():
            sq = setting_quantity(field, fields[field].description) if field in fields else None
            if sq and fine((*where, field)):
                add((*where, field), sq, value, field)
    return out


def _std_findings(where: tuple, m: dict, unit: str) -> list[tuple[str, tuple, str]]:
    """A measurement without a std is weighed by 1 % of its value
    (`measurements.target_scale`): a warning that says so (std 0 is refused: `Measurement`)."""
    if m.get("std") is not None:
        return []
    scale = _unit(0.01 * abs(float(m["value"])) or 1.0, "" if unit in ("count", "1") else unit)
    n = f"; its n ({m['n']}) is kept but does not narrow it without a std" if is_number(m.get("n")) else ""
    return [("warning", where, f"no std: the reading is weighed by 1 % of its value ({scale}) as its standard "
             f"error{n}: give the spread of its repeats as std")]


def _list(v) -> list:
    return v if isinstance(v, list) else []
