"""The factor space a stage works in: which calibrated parameters vary, over which ranges,
and at which values the others are held.

A campaign starts with every parameter active over its declared range. Screening fixes
the factors it finds inactive; steepest ascent moves the region to the best step of its
path. Each stage reads the space the stage before it left (data flows one way).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .doe.coding import to_actual
from .materials import MIN_RESTITUTION

#: physical limits of each calibrated property (a moved range is clipped to them)
PHYSICAL = {"restitution": (MIN_RESTITUTION * 1.02, 1.0),   # strictly above LIGGGHTS' 0.05
            "static_friction": (0.0, np.inf), "rolling_friction": (0.0, np.inf),
            "cohesion": (0.0, np.inf)}


def physical_limits(name: str) -> tuple[float, float]:
    """(lowest, highest) allowed value of parameter `<pair>.<property>`."""
    return PHYSICAL[name.rpartition(".")[2]]


def round6(values) -> np.ndarray:
    """Values to 6 significant digits, so that a resumed campaign renders the same decks."""
    return np.array([float(f"{v:.6g}") for v in np.ravel(values)])


def on_bound(coded: float | None) -> str | None:
    """'low' or 'high' when a chosen coded value is on its range's bound, else None."""
    if coded is None or abs(coded) < 1 - 1e-6:
        return None
    return "high" if coded > 0 else "low"


def _plain(values) -> list[float]:
    return [float(v) for v in values]


@dataclass(frozen=True)
class FactorSpace:
    """Active factors with their low/high (actual units) and the held parameters."""
    names: tuple[str, ...]
    lows: np.ndarray
    highs: np.ndarray
    fixed: dict[str, float] = field(default_factory=dict)

    @classmethod
    def of(cls, campaign) -> "FactorSpace":
        """Every calibrated parameter of `campaign`, over its declared range."""
        ranges = campaign.parameters
        return cls(tuple(ranges), np.array([r.low for r in ranges.values()]),
                   np.array([r.high for r in ranges.values()]))

    def actual(self, coded) -> np.ndarray:
        """A coded point (one value per active factor) in actual units, 6 digits."""
        return round6(to_actual(np.asarray(coded, dtype=float)[None, :], self.lows, self.highs)[0])

    def values(self, coded) -> dict[str, float]:
        """Every calibrated parameter's value at a coded point of the active factors."""
        return dict(self.fixed) | dict(zip(self.names, _plain(self.actual(coded))))

    def reduced(self, keep: list[str]) -> "FactorSpace":
        """Only `keep` stay active; the others are held at the centre of their range."""
        idx = [self.names.index(n) for n in keep]
        held = {n: v for n, v in zip(self.names, _plain(self.actual(np.zeros(len(self.names)))))
                if n not in keep}
        return FactorSpace(tuple(keep), self.lows[idx], self.highs[idx], dict(self.fixed) | held)

    def recentred(self, coded_centre, half_coded: float) -> "FactorSpace":
        """The region centred on a coded point, `half_coded` old coded units wide on each
        side, clipped to the physical limits (a clipped side stays at least a quarter of
        the half width, so the new range never collapses)."""
        centre = to_actual(np.asarray(coded_centre, dtype=float)[None, :], self.lows, self.highs)[0]
        half = half_coded * (self.highs - self.lows) / 2.0
        lows, highs = [], []
        for n, c, h in zip(self.names, centre, half):
            lo_lim, hi_lim = physical_limits(n)
            c = min(max(c, lo_lim + h / 4.0), hi_lim - h / 4.0)
            lows.append(max(c - h, lo_lim))
            highs.append(min(c + h, hi_lim))
        return FactorSpace(self.names, round6(lows), round6(highs), dict(self.fixed))

    def inside_limits(self, coded) -> bool:
        """Whether a coded point (possibly outside the box) is physically valid."""
        return all(physical_limits(n)[0] <= v <= physical_limits(n)[1]
                   for n, v in zip(self.names, to_actual(np.asarray(coded, float)[None, :],
                                                         self.lows, self.highs)[0]))

    def describe(self) -> dict:
        """JSON-ready summary for calibration.json and the report."""
        return {"factors": {n: [float(lo), float(hi)] for n, lo, hi in zip(self.names, self.lows, self.highs)},
                "held": dict(self.fixed)}
