"""Whether a bench test's geometry can give its readings, estimated before any run.

Each bench test's `geometry_warnings` (`base.BenchTest`) uses these shares: the angles a
heap is estimated at, the lowest heap whose slope can be read, the narrowest orifice that
does not jam, the cone of a heap on a plate. `geometry_findings` collects them for a
campaign, located at the settings they name, for `validate` (`config.check_campaign`).
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass

from ..responses.angle_of_repose import heap_angle

#: the flattest and steepest angles of repose a heap is estimated at (soils and sands pour
#: at 30-45 degrees): the flattest gives the lowest heap, the steepest the widest-reaching
#: demand on grains (a steep cone needs the most of them to reach the plate's edge)
PLAUSIBLE_REPOSE_DEG = (30.0, 45.0)
#: a heap lower than this many grain diameters is a layer whose "slope" is the roughness of
#: its top (issue 30: a 5.3-degree "angle" from a layer three grains thick)
MIN_HEAP_DIAMETERS = 5.0
#: solid fraction of a poured heap (random loose to poured packings of spheres: 0.55-0.62)
POURED_PACKING = 0.6
#: grains arch across an orifice narrower than this many grain diameters and stop the flow
#: now and then (the chance of a jam falls steeply with D/d; Beverloo's k d, 1.5 d of it,
#: is the annulus at the rim the flow does not use)
MIN_ORIFICE_DIAMETERS = 6.0
#: a heap's toe within this many grain diameters of its plate's edge reaches the edge: the
#: radial bin of `heap_angle`, which then counts the heap truncated by the plate
EDGE_DIAMETERS = inspect.signature(heap_angle).parameters["bin_diameters"].default


@dataclass(frozen=True)
class HeapEstimate:
    """A cone of poured grains at an angle of repose: its height and toe radius (m), the
    grains the plate's cone holds (`capacity`; inf without a plate) and whether the heap is
    the plate's cone (`full`: more was poured, the rest rolls off)."""
    angle_deg: float
    height: float
    base_radius: float
    capacity: float
    full: bool


def cone_grains(base_radius: float, angle_deg: float, grain_volume: float, packing: float) -> float:
    """Grains of `grain_volume` (m3) at `packing` in a cone of `base_radius` (m) with sides
    at `angle_deg`: packing x (pi R^3 tan(theta) / 3) / grain_volume."""
    return packing * math.pi * base_radius ** 3 * math.tan(math.radians(angle_deg)) / 3.0 / grain_volume


def grains_for_height(height: float, angle_deg: float, grain_volume: float, packing: float) -> float:
    """Grains that pour a free cone `height` (m) high at `angle_deg` (base h / tan(theta))."""
    return cone_grains(height / math.tan(math.radians(angle_deg)), angle_deg, grain_volume, packing)


def heap_estimate(bulk_volume: float, angle_deg: float, plate_radius: float | None, grain_volume: float,
                  packing: float) -> HeapEstimate:
    """The cone of a heap of `bulk_volume` (m3, grains and pores) at `angle_deg` on a plate
    of `plate_radius` (m; None: no edge): V = pi h^3 / (3 tan^2 theta), its height held to
    R tan(theta) by the plate."""
    tan = math.tan(math.radians(angle_deg))
    height = (3.0 * bulk_volume * tan * tan / math.pi) ** (1.0 / 3.0)
    capacity = math.inf if plate_radius is None else cone_grains(plate_radius, angle_deg, grain_volume, packing)
    if plate_radius is not None and height / tan >= plate_radius:
        return HeapEstimate(angle_deg, plate_radius * tan, plate_radius, capacity, True)
    return HeapEstimate(angle_deg, height, height / tan, capacity, False)


def mm(x: float) -> str:
    """A length (m) as mm for a message, three digits: '20', '17.3', '0.25'."""
    v = x * 1e3
    return f"{v:.0f}" if abs(v) >= 1000 else f"{v:.3g}"


def geometry_findings(campaign) -> list[tuple[tuple, str]]:
    """(loc, warning) of every test's geometry (`BenchTest.geometry_warnings`) at the
    setting it names, ('tests', test, setting); and of every measurement whose conditions
    change a test's geometry into one that warns anew, once per case, at the condition
    (('measurements', i, setting), or ('levels', j, 'measurements', i, setting)) or at the
    measurement when the setting is the test's."""
    from .base import REGISTRY

    def warnings_of(settings) -> list[tuple[str, str]]:
        material = campaign.materials.get(settings.material)
        if material is None or material.radius is None:
            return []
        try:
            return REGISTRY[settings.template].geometry_warnings(settings, material)
        except ValueError:                      # a deck that cannot be built: its own check says why
            return []

    out: list[tuple[tuple, str]] = []
    own: dict[str, set[str]] = {}
    for name, settings in campaign.tests.items():
        found = warnings_of(settings)
        own[name] = {msg for _, msg in found}
        out += [(("tests", name, field), msg) for field, msg in found]
    views = [((), campaign.measurements)] + [(("levels", j), level.measurements)
                                             for j, level in enumerate(campaign.levels)]
    seen: set = set()
    for prefix, measurements in views:
        for i, m in enumerate(measurements):
            case = (m.test, tuple(sorted(m.conditions.items())))
            if not m.conditions or m.test not in campaign.tests or case in seen:
                continue
            seen.add(case)
            test = campaign.tests[m.test]
            try:
                settings = type(test).model_validate(test.model_dump() | m.conditions)
            except ValueError:                  # the schema says what is wrong with it
                continue
            for field, msg in warnings_of(settings):
                if msg not in own[m.test]:
                    loc = (*prefix, "measurements", i) + ((field,) if field in m.conditions else ())
                    out.append((loc, f"{m.test} at these conditions: {msg}"))
    return out
