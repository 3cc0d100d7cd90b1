"""`dem-calib measure`: repeated lab readings reduced to contact parameters with their mean,
standard deviation and count (the formulas are `responses.lab`'s; SI in, SI out), and
direct shear rows to a Mohr-Coulomb line (`shear`, `responses.mohr_coulomb`).

Each function takes one list per repeated reading (equal lengths, or one value that holds
for every repeat) and returns a `Reduction`; a reading the formulas refuse raises
ValueError naming the repeat.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

from . import plausible
from ..responses import lab, mohr_coulomb

#: a reading's quantity, by the option's unit suffix
_INPUT_QUANTITY = {"_deg": "angle", "_m": "length", "_s": "time"}


def lab_bench(reduction: str):
    """The bench test whose measurements a `measure` reduction gives (its declaration
    `lab_reduction`), or None."""
    from ..benchtests import REGISTRY
    return next((t for t in REGISTRY.values() if t.lab_reduction == reduction), None)


def repeat_stats(values) -> dict:
    """mean, std (sample) and n of a reading's repeats. Repeats that are all one value (one
    value given for every repeat, or readings below the instrument's resolution) are one
    reading of unknown spread: std None, n 1, so that no row claims an exact reading."""
    v = np.asarray(values, dtype=float)
    std = float(v.std(ddof=1)) if v.size > 1 else 0.0
    return {"mean": float(v.mean()), "std": std or None, "n": int(v.size) if std else 1}


@dataclass(frozen=True)
class Reduction:
    """One test's reduction. results: name -> (values per repeat); notes: what the numbers
    mean; warnings: readings that cannot describe the experiment (with the repeat)."""
    test: str
    inputs: dict[str, list[float]]
    results: dict[str, list[float]]
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = field(default=())

    def summary(self) -> dict[str, dict[str, float]]:
        """name -> {mean, std, n} of each result (`repeat_stats`)."""
        return {name: repeat_stats(values) for name, values in self.results.items()}

    def rows(self) -> list[dict]:
        """Measurement rows (test, response, value, std, n) for a campaign's CSV: the
        reduction's results and readings that are responses of the simulated bench test."""
        bench = lab_bench(self.test)
        if bench is None:
            return []
        responses = bench.responses
        table = dict(self.summary())
        for name, response in bench.lab_inputs.items():
            if name in self.inputs:
                table[response] = repeat_stats(self.inputs[name])
        return [{"test": bench.name, "response": k, "value": s["mean"], "std": s["std"], "n": s["n"]}
                for k, s in table.items() if k in responses]

    def as_dict(self) -> dict:
        return {"test": self.test, "inputs": self.inputs, "summary": self.summary(),
                "values": self.results, "notes": list(self.notes), "warnings": list(self.warnings),
                "rows": self.rows()}


def _repeats(**readings: list[float] | float | None) -> tuple[int, dict[str, list[float]]]:
    """Broadcast single readings over the repeats; refuse mismatched counts."""
    given = {k: ([v] if isinstance(v, (int, float)) else list(v)) for k, v in readings.items() if v is not None}
    counts = {len(v) for v in given.values() if len(v) != 1}
    if len(counts) > 1:
        raise ValueError("repeated readings differ in count: " +
                         ", ".join(f"{k} {len(v)}" for k, v in given.items()))
    n = counts.pop() if counts else 1
    for k, v in given.items():
        if not v:
            raise ValueError(f"{k}: no value given")
        if not all(math.isfinite(x) for x in v):
            raise ValueError(f"{k}: values must be finite numbers")
        given[k] = v * n if len(v) == 1 else v
    return n, given


def _judge(x: dict[str, list[float]]) -> list[str]:
    """Readings outside their physical domain raise ValueError (naming the option and
    the repeat); implausible ones are returned as warnings."""
    warnings = []
    for name, values in x.items():
        quantity = next((q for suffix, q in _INPUT_QUANTITY.items() if name.endswith(suffix)), None)
        if quantity is None:
            continue
        option = "--" + re.sub(r"_(m|s|deg)$", "", name).replace("_", "-")   # the command's option
        for i, v in enumerate(values):
            f = plausible.check(quantity, v, option)
            where = f" (repeat {i + 1})" if len(values) > 1 and len(set(values)) > 1 else ""
            if f and f.level == "error":
                raise ValueError(f"{f.message}{where}")
            if f and f"{f.message}{where}" not in warnings:
                warnings.append(f"{f.message}{where}")
    return warnings


def _results_physical(results: dict[str, list[float]], what: str, notes=None) -> None:
    """A reduction giving an impossible coefficient means the readings are wrong."""
    quantity = {"restitution": "measured_restitution", "static_friction": "static_friction",
                "rolling_friction_eq12": "rolling_friction"}
    for name, values in results.items():
        for i, v in enumerate(values):
            f = plausible.check(quantity[name], v) if name in quantity else None
            if f and f.level == "error":
                raise ValueError(f"{what} repeat {i + 1}: these readings give {name} {v:.3g}, which is "
                                 f"impossible ({f.message.split(': ', 1)[-1].split(':')[0]}): check them "
                                 "(units? a reading of another repeat?)"
                                 + "".join(f"; {w}" for w in (notes[i] if notes else ())))


def _each(n: int, fn, what: str):
    out = []
    for i in range(n):
        try:
            out.append(fn(i))
        except ValueError as exc:
            raise ValueError(f"{what} repeat {i + 1}: {exc}") from None
    return out


def slip(angle_deg: list[float]) -> Reduction:
    """Eq. 11: static friction = tan(slip angle) per repeat."""
    n, x = _repeats(angle_deg=angle_deg)
    warnings = _judge(x)
    mu = _each(n, lambda i: lab.static_friction(x["angle_deg"][i]), "slip")
    return Reduction("slip", x, {"static_friction": mu}, warnings=tuple(warnings),
                     notes=("static_friction = tan(slip angle) (Eq. 11), particle-wall",))


def roll(slope_length_m, slope_angle_deg, roll_distance_m, height_m=None) -> Reduction:
    """Eq. 12: rolling friction H / (L cos theta + S) per repeat (H defaults to L sin theta)."""
    n, x = _repeats(slope_length_m=slope_length_m, slope_angle_deg=slope_angle_deg,
                    roll_distance_m=roll_distance_m, height_m=height_m)
    warnings = _judge(x)
    h = x.get("height_m")
    mu = _each(n, lambda i: lab.rolling_friction(x["slope_length_m"][i], x["slope_angle_deg"][i],
                                                 x["roll_distance_m"][i], None if h is None else h[i]), "roll")
    results = {"rolling_friction_eq12": mu, "roll_distance": x["roll_distance_m"]}
    _results_physical(results, "roll")
    return Reduction("roll", x, results, warnings=tuple(warnings),
                     notes=("rolling_friction_eq12 = H / (L cos theta + S) (Eq. 12), particle-wall; "
                            "it assumes no loss where the slope meets the floor, so it is biased high "
                            "against simulation: calibrate by matching the simulated roll_distance (S) "
                            "to the measured one",))


def collision(drop_height_m, landing_distance_m, plate_length_m, flight_time_s,
              plate_angle_deg=45.0, fall_time_s=None) -> Reduction:
    """Eqs. 13-16 per repeat: normal restitution, speed ratio and tangential ratio."""
    n, x = _repeats(drop_height_m=drop_height_m, landing_distance_m=landing_distance_m,
                    plate_length_m=plate_length_m, flight_time_s=flight_time_s,
                    plate_angle_deg=plate_angle_deg, fall_time_s=fall_time_s)
    judged = _judge(x)
    t1 = x.get("fall_time_s")
    cs = _each(n, lambda i: lab.collision(x["drop_height_m"][i], x["landing_distance_m"][i],
                                          x["plate_length_m"][i], x["flight_time_s"][i],
                                          x["plate_angle_deg"][i], None if t1 is None else t1[i]), "collision")
    warnings = tuple(judged) + tuple(f"repeat {i + 1}: {w}" if n > 1 else w
                                     for i, c in enumerate(cs) for w in c.warnings)
    results = {"restitution": [c.restitution for c in cs], "speed_ratio": [c.speed_ratio for c in cs],
               "tangential_ratio": [c.tangential_ratio for c in cs],
               "impact_speed": [c.impact_speed for c in cs], "rebound_speed": [c.rebound_speed for c in cs]}
    _results_physical(results, "collision", [c.warnings for c in cs])
    return Reduction("collision", x, results, warnings=warnings, notes=(
        "restitution: normal rebound over normal impact speed (LIGGGHTS' coefficientRestitution); "
        "speed_ratio: |v_rebound| / |v_impact| (the study's coefficient); speeds in m/s",))


#: the direct shear test's response that a shear row measures, and the material its printed
#: test blocks name (a placeholder)
SHEAR_RESPONSE, SHEAR_MATERIAL = "shear_strength", "soil"


@dataclass(frozen=True)
class ShearReduction:
    """Direct shear rows (Pa) reduced to a Mohr-Coulomb line, the campaign's measurement
    rows (one per distinct normal stress) and the test blocks they need (name -> settings)."""
    normal_stress_pa: list[float]
    shear_stress_pa: list[float]
    fit: mohr_coulomb.MohrCoulomb
    rows: list[dict]
    tests: dict[str, dict]
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()

    def as_dict(self) -> dict:
        f = self.fit
        return {"cohesion": {"value": f.cohesion_pa, "standard_error": f.cohesion_se_pa, "unit": "Pa"},
                "friction_angle": {"value": f.friction_angle_deg, "standard_error": f.friction_angle_se_deg,
                                   "unit": "deg"},
                "slope": {"value": f.slope, "standard_error": f.slope_se, "unit": "1"},
                "residual_sd": f.residual_sd_pa, "r_squared": f.r_squared, "n": f.n,
                "inputs": {"normal_stress": self.normal_stress_pa, "shear_stress": self.shear_stress_pa},
                "rows": self.rows, "tests": self.tests, "notes": list(self.notes), "warnings": list(self.warnings)}


def _kpa_label(stress_pa: float) -> str:
    """A normal stress as a test-name part: kPa to 3 significant figures, '.' as 'p'."""
    kpa = stress_pa / 1000.0
    if kpa == 0:
        return "0"
    digits = max(0, 2 - math.floor(math.log10(abs(kpa))))
    t = f"{kpa:.{digits}f}"
    return (t.rstrip("0").rstrip(".") if "." in t else t).replace(".", "p")


def shear(normal_stress_pa, shear_stress_pa, test_prefix: str = "shear") -> ShearReduction:
    """Direct shear rows (ASTM D3080; one normal and one shear stress at failure per row,
    Pa) to c and phi with standard errors, and a `shear_strength` row per distinct normal
    stress: the mean of its rows, their sample std and n (one row: the fit's residual sd)."""
    sigma, tau = [float(v) for v in normal_stress_pa], [float(v) for v in shear_stress_pa]
    if len(sigma) != len(tau):
        raise ValueError(f"--normal-stress given {_n(len(sigma), 'time')} but --shear-stress "
                         f"{_n(len(tau), 'time')}: give one pair per lab row")
    if not test_prefix or not test_prefix.replace("_", "").isalnum():
        raise ValueError(f"--test-prefix {test_prefix!r} must be letters, digits and underscores "
                         "(a campaign's test name)")
    for option, values in (("--normal-stress", sigma), ("--shear-stress", tau)):
        for v in values:
            if not math.isfinite(v):
                raise ValueError(f"{option} {v}: values must be finite numbers")
            if v < 0:
                raise ValueError(f"{option} {v:g} Pa is negative: give the magnitude at failure")
    if len(sigma) < 3:
        raise ValueError(f"{_n(len(sigma), 'row')}: give at least 3 (--normal-stress S --shear-stress T each) "
                         "at 2 or more normal stresses")
    if len(set(sigma)) < 2:
        raise ValueError(f"every row has --normal-stress {sigma[0]:g} Pa: give rows at 2 or more normal stresses")
    f = mohr_coulomb.fit(sigma, tau)
    warnings = list(f.warnings)
    if max(sigma) < 1000:
        warnings.insert(0, f"every --normal-stress is below 1 kPa (largest {max(sigma):g} Pa): "
                           "given in kPa? the options take Pa")
    levels = sorted(set(sigma))
    names = [f"{test_prefix}_{_kpa_label(s)}kpa" for s in levels]
    for (a, name_a), (b, name_b) in zip(zip(levels, names), zip(levels[1:], names[1:])):
        if name_a == name_b:
            raise ValueError(f"normal stresses {a:g} and {b:g} Pa are both {name_a}: give one value for "
                             "rows of the same load")
    rows, tests, single = [], {}, []
    for s, name in zip(levels, names):
        v = np.asarray([t for sg, t in zip(sigma, tau) if sg == s])
        if v.size > 1:
            std = float(v.std(ddof=1))
        else:
            std = f.residual_sd_pa if f.residual_sd_pa > 0 else None
            single.append(name)
        rows.append({"test": name, "response": SHEAR_RESPONSE, "value": float(v.mean()), "std": std,
                     "n": int(v.size)})
        tests[name] = {"template": lab_bench("shear").name, "material": SHEAR_MATERIAL, "normal_stress": s}
    notes = ["tau = c + sigma tan(phi) by ordinary least squares; se_phi by the delta method"]
    if single:
        notes.append(f"{', '.join(single)}: one row{' each' if len(single) > 1 else ''}, "
                     "std is the fit's residual sd")
    notes.append(f"material {SHEAR_MATERIAL!r} in the test blocks is a placeholder: use the campaign's material")
    return ShearReduction(sigma, tau, f, rows, tests, notes=tuple(notes), warnings=tuple(warnings))


def _n(k: int, word: str) -> str:
    return f"{k or 'no'} {word}{'' if k == 1 else 's'}"


def _pm(value: float, se: float, unit: str = "Pa") -> str:
    """'33.22 +- 0.91 kPa': a stress and its standard error, in kPa from 1 kPa, to the
    precision of the error (2 significant figures)."""
    scale, unit = (1000.0, "k" + unit) if max(abs(value), se) >= 1000 else (1.0, unit)
    v, e = value / scale, se / scale
    digits = min(6, max(0, 1 - math.floor(math.log10(e)))) if e > 0 else 3
    return f"{v:.{digits}f} +- {e:.{digits}f} {unit}"


def _number(v: float) -> str:
    """A number for YAML: no exponent, integers without '.0'."""
    return str(int(v)) if float(v).is_integer() else format(v, ".12g")


def shear_text(r: ShearReduction) -> str:
    """Human-readable: c and phi with their errors, the fit, notes and warnings, then the
    measurement rows and test blocks to paste into a campaign."""
    f = r.fit
    se_phi = f"{f.friction_angle_se_deg:.1f}" if f.friction_angle_se_deg >= 0.05 else f"{f.friction_angle_se_deg:.1g}"
    lines = [f"shear (Mohr-Coulomb, {f.n} rows at {len(r.rows)} normal stresses):",
             f"  cohesion c: {_pm(f.cohesion_pa, f.cohesion_se_pa)}",
             f"  friction angle phi: {f.friction_angle_deg:.1f} +- {se_phi} deg (tan phi {f.slope:.4g})",
             f"  residual sd {mohr_coulomb.stress_text(f.residual_sd_pa)}, "
             + ("R^2 undefined (every shear stress equal)" if f.r_squared is None else f"R^2 {f.r_squared:.4f}")
             + f", n={f.n}"]
    lines += [f"  note: {n}" for n in r.notes]
    lines += [f"  warning: {w}" for w in r.warnings]
    lines.append("measurements rows (Pa; test,response,value,std,n):")
    lines.append("test,response,value,std,n")
    lines += [f"{row['test']},{row['response']},{row['value']:.6g},"
              f"{'' if row['std'] is None else format(row['std'], '.3g')},{row['n']}" for row in r.rows]
    lines.append(f"tests (edit material: {SHEAR_MATERIAL!r} is a placeholder):")
    lines += [f"  {name}: {{" + ", ".join(f"{k}: {_number(v) if isinstance(v, float) else v}" for k, v in t.items())
              + "}" for name, t in r.tests.items()]
    return "\n".join(lines)


def text(r: Reduction) -> str:
    """Human-readable lines: one per result (mean, std, n), then notes and warnings."""
    lines = [f"{r.test}:"]
    for name, s in r.summary().items():
        lines.append(f"  {name}: {s['mean']:.4g}" + (f" +- {s['std']:.2g} (n={s['n']})" if s["n"] > 1 else " (n=1)"))
    lines += [f"  note: {n}" for n in r.notes]
    lines += [f"  warning: {w}" for w in r.warnings]
    rows = r.rows()
    if rows:
        lines.append("measurements rows (test,response,value,std,n; rename test to the campaign's test):")
        lines.append("test,response,value,std,n")
        lines += [f"{row['test']},{row['response']},{row['value']:.6g},"
                  f"{'' if row['std'] is None else format(row['std'], '.3g')},{row['n']}" for row in rows]
    return "\n".join(lines)
