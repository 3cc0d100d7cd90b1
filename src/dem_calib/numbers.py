"""How the report, the material card's comments and the run log round numbers.

One rule per kind of quantity, so that a number means the same wherever it is printed:
angles to 0.1 deg, coefficients (restitution, friction, ratios) to 3 significant digits,
cohesion energy densities (J/m3), forces (N), lengths (m), times (s) and moduli (Pa) to 3
significant digits, counts as integers. A missing value (None, NaN) prints blank.
"""

from __future__ import annotations

import math

#: the unit of each contact property (`<pair>.<property>` keys end in these)
PROPERTY_UNITS = {"restitution": "1", "static_friction": "1", "rolling_friction": "1", "cohesion": "J/m3"}
#: short symbols of the contact properties, for narrow table columns
PROPERTY_SYMBOLS = {"restitution": "e", "static_friction": "mu_s", "rolling_friction": "mu_r",
                    "cohesion": "cohesion"}


def missing(value) -> bool:
    """None, NaN or a value that is not a number."""
    if value is None:
        return True
    try:
        return math.isnan(float(value))
    except (TypeError, ValueError):
        return True


def significant(value: float, digits: int = 3) -> str:
    """`value` to `digits` significant digits in fixed notation, trailing zeros kept
    (0.4996 -> '0.500', 42.957 -> '43.0', 50000 -> '50000'); very large or small
    magnitudes in e notation (2.72e+06)."""
    if missing(value):
        return ""
    v = float(value)
    if v == 0:
        return "0"
    exponent = math.floor(math.log10(abs(v)))
    if exponent >= 6 or exponent <= -4:
        return f"{v:.{digits - 1}e}"
    places = digits - 1 - exponent
    rounded = round(v, places)
    if rounded != 0 and math.floor(math.log10(abs(rounded))) > exponent:   # 0.9996 -> 1.00
        places -= 1
        rounded = round(v, places)
    return f"{rounded:.{max(0, places)}f}"


def unit_of(name: str) -> str:
    """The unit of a contact property or `<pair>.<property>` key ('1' when unknown)."""
    prop = name.rpartition(".")[2]
    return PROPERTY_UNITS.get(prop, "1")


def fmt(value, unit: str = "1", with_unit: bool = False) -> str:
    """`value` rounded by the rule of its `unit` ('deg', '1', 'J/m3', 'N', 'm', 's', 'Pa',
    'count', 'kg/m3'); `with_unit` appends the unit (not for '1' and 'count')."""
    if missing(value):
        return ""
    v = float(value)
    if unit == "deg":
        text = f"{v:.1f}"
    elif unit == "count":
        text = f"{round(v):d}"
    else:
        text = significant(v, 3)
    if with_unit and unit not in ("1", "count", ""):
        text += " deg" if unit == "deg" else f" {unit}"
    return text


def fmt_pm(mean, spread, unit: str = "1", with_unit: bool = False) -> str:
    """'mean +- spread': angles to 0.1 degree, counts whole; otherwise the spread to two
    significant digits and the mean to the same decimal place (910.6 +- 8.0, not 911 +-
    8.00). The spread alone, when the mean is missing, is not printed."""
    if missing(mean):
        return ""
    if missing(spread) or unit in ("deg", "count") or float(spread) <= 0:
        text = fmt(mean, unit) + ("" if missing(spread) else f" +- {fmt(spread, unit)}")
    else:
        decimals = _two_digit_decimals(float(spread))
        text = f"{float(mean):.{decimals}f} +- {float(spread):.{decimals}f}"
    if with_unit and unit not in ("1", "count", ""):
        text += " deg" if unit == "deg" else f" {unit}"
    return text


def fmt_difference(value, unit: str = "1", with_unit: bool = False) -> str:
    """An error or tolerance beside a measurement: angles to 0.1 degree, otherwise two
    significant digits in fixed notation, never e notation (-0.00020, not -2.01e-04), so
    it reads against the measured value's decimals; `with_unit` as for `fmt`."""
    if missing(value) or unit in ("deg", "count"):
        return fmt(value, unit, with_unit)
    v = float(value)
    text = "0" if v == 0 else f"{v:.{_two_digit_decimals(v)}f}"
    return text + (f" {unit}" if with_unit and unit not in ("1", "") else "")


def _two_digit_decimals(v: float) -> int:
    """Decimal places that show a nonzero `v` to two significant digits."""
    return max(0, 1 - math.floor(math.log10(abs(v))))


def fmt_interval(bounds, unit: str = "1") -> str:
    """'[lo, hi]' or blank."""
    if not bounds or any(missing(b) for b in bounds):
        return ""
    return f"[{fmt(bounds[0], unit)}, {fmt(bounds[1], unit)}]"


def fmt_p(p) -> str:
    """A p value as Design-Expert prints it: '< 0.0001' or four decimals."""
    if missing(p):
        return ""
    return "< 0.0001" if float(p) < 1e-4 else f"{float(p):.4f}"


def fmt_stat(value, digits: int = 4) -> str:
    """Sums of squares, mean squares and F values: `digits` significant digits."""
    return significant(value, digits)
