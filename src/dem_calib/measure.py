"""`dem-calib measure`: repeated lab readings reduced to contact parameters with their mean,
standard deviation and count (the formulas are `responses.lab`'s; SI in, SI out).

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
from .responses import lab

#: a reading's quantity, by the option's unit suffix
_INPUT_QUANTITY = {"_deg": "angle", "_m": "length", "_s": "time"}
#: the bench test a reduction's rows belong to, and the readings that are its responses
_BENCH = {"slip": "incline_slip", "roll": "incline_roll", "collision": "collision"}
_INPUT_RESPONSES = {"angle_deg": "slip_angle", "landing_distance_m": "landing_distance",
                    "flight_time_s": "flight_time"}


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
        """name -> {mean, std (sample; None for one repeat: unknown), n}."""
        out = {}
        for name, values in self.results.items():
            v = np.asarray(values, dtype=float)
            out[name] = {"mean": float(v.mean()), "std": float(v.std(ddof=1)) if v.size > 1 else None,
                         "n": int(v.size)}
        return out

    def rows(self) -> list[dict]:
        """Measurement rows (test, response, value, std, n) for a campaign's CSV: the
        reduction's results and readings that are responses of the simulated bench test."""
        from .benchtests import REGISTRY
        bench = _BENCH.get(self.test)
        if bench is None:
            return []
        responses = REGISTRY[bench].responses
        table = dict(self.summary())
        for name, response in _INPUT_RESPONSES.items():
            if name in self.inputs:
                v = np.asarray(self.inputs[name], dtype=float)
                table[response] = {"mean": float(v.mean()), "std": float(v.std(ddof=1)) if v.size > 1 else None,
                                   "n": int(v.size)}
        return [{"test": bench, "response": k, "value": s["mean"], "std": s["std"], "n": s["n"]}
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
