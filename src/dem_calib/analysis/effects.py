"""Candidate effects a calibrated model may lack, each a change to the decks with one
parameter and a plausible range.

An effect is a parameter `<pair>.<property>` that the campaign holds fixed (so the
calibration could not move it), or a test setting switched to another model. `probe` is
the value at which its sensitivity is simulated; `bounds` limit the attribution's step.
A held value may be wrong either way, and heap responses are far from linear in it
(a plate's friction matters much more below 0.5 than above), so each side with room
is its own candidate, probed on that side and bounded by it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: cohesion energy density of moist soils in SJKR, J/m3 (prototypes: 20-60 kJ/m3 at 9 % water)
COHESION_RANGE_J_M3 = (0.0, 60_000.0)
#: particle-wall friction coefficients that soils on steel or plastic show
WALL_FRICTION_RANGE = (0.2, 1.0)
#: the size distribution's radius spread: r(1-s)..r(1+s) spans a factor 2 in diameter at 1/3,
#: as the study's soil band 0.5-1 mm that holds over 70 % of it (Section 2.3)
SIZE_SPREAD = 1.0 / 3.0


@dataclass(frozen=True)
class Candidate:
    """One effect applied to one campaign: a parameter key (or a setting), its value in
    the calibrated model, the probe value and the bounds of the value it may take."""
    effect: str
    key: str               # '<pair>.<property>' or 'setting:<name>'
    current: float
    probe: float
    bounds: tuple[float, float]
    description: str
    settings: dict = field(default_factory=dict)   # the test settings a switch changes

    @property
    def direction(self) -> str:
        """'higher' or 'lower' than the current value, or 'switch'."""
        return "switch" if self.is_setting else ("higher" if self.probe > self.current else "lower")

    @property
    def label(self) -> str:
        """'cohesion (higher)' or 'rolling_model': names its runs in runs.csv."""
        return self.effect if self.is_setting else f"{self.effect} ({self.direction})"

    @property
    def is_setting(self) -> bool:
        return self.key.startswith("setting:")

    def step_bounds(self) -> tuple[float, float]:
        """Its bounds in probe steps (value = current + step x (probe - current))."""
        if self.is_setting:
            return 0.0, 1.0
        span = self.probe - self.current
        return tuple(sorted(((self.bounds[0] - self.current) / span, (self.bounds[1] - self.current) / span)))


def _material_pairs(campaign, tests):
    """(particle material, wall material) of each test."""
    return sorted({(campaign.tests[t].material, campaign.tests[t].wall) for t in tests})


def _pair_name(campaign, a: str, b: str) -> str | None:
    for name in (f"{a}-{b}", f"{b}-{a}"):
        if name in campaign.interactions:
            return name
    return None


def _held_pair_value(campaign, tests, effect, prop, partner, bounds, probe_step, description):
    """Candidates for a pair property the campaign holds fixed: the test material against
    `partner(test settings)`, one per side of the current value with room for a probe
    `probe_step` away (the probe stops at the bound)."""
    out = []
    for material, wall in _material_pairs(campaign, tests):
        pair = _pair_name(campaign, material, partner(material, wall))
        key = f"{pair}.{prop}"
        if pair is None or key in campaign.parameters:
            continue
        current = getattr(campaign.interactions[pair], prop)
        for side, bound in ((1, bounds[1]), (-1, bounds[0])):
            room = side * (bound - current)
            if room > 0.25 * probe_step:
                probe = current + side * min(probe_step, room)
                out.append(Candidate(effect, key, current, probe, tuple(sorted((current, bound))),
                                     f"{description}: {'higher' if side > 0 else 'lower'}"))
    return out


def cohesion(campaign, tests) -> list[Candidate]:
    """Cohesion between grains (SJKR energy density): moisture holds grains together."""
    lo, hi = COHESION_RANGE_J_M3
    return _held_pair_value(campaign, tests, "cohesion", "cohesion", lambda m, w: m, COHESION_RANGE_J_M3,
                            0.5 * (hi - lo), "cohesion between grains (SJKR cohesion energy density, J/m3)")


def wall_friction(campaign, tests) -> list[Candidate]:
    """Particle-wall static friction other than the value assumed."""
    return _held_pair_value(campaign, tests, "wall_friction", "static_friction", lambda m, w: w,
                            WALL_FRICTION_RANGE, 0.15, "particle-wall static friction differs from the assumed value")


def rolling_model(campaign, tests) -> list[Candidate]:
    """The other rolling-resistance model (epsd2 <-> cdt): a switch, taken whole or not."""
    models = {campaign.tests[t].model_dump().get("rolling_model") for t in tests}
    if len(models) != 1 or None in models:
        return []
    (current,) = models
    other = "cdt" if current == "epsd2" else "epsd2"
    return [Candidate("rolling_model", "setting:rolling_model", 0.0, 1.0, (0.0, 1.0),
                      f"rolling resistance by {other} instead of {current}", {"rolling_model": other})]


def size_distribution(campaign, tests) -> list[Candidate]:
    """Three sphere sizes instead of one (`radius_spread`, a third of the grains each): a
    switch, when every test is of one sphere size."""
    specs = [campaign.tests[t] for t in tests]
    if any(getattr(t, "radius_spread", None) != 0 or getattr(t, "flake", None) is not None for t in specs):
        return []
    return [Candidate("size_distribution", "setting:radius_spread", 0.0, 1.0, (0.0, 1.0),
                      f"three grain sizes, radius x {1 - SIZE_SPREAD:.2f} / 1 / {1 + SIZE_SPREAD:.2f} in equal numbers, "
                      "instead of one", {"radius_spread": SIZE_SPREAD})]


#: effect name -> function(campaign, tests) -> candidates that apply
EFFECTS = {"cohesion": cohesion, "wall_friction": wall_friction, "rolling_model": rolling_model,
           "size_distribution": size_distribution}


def candidates(campaign, tests, names=None) -> list[Candidate]:
    """Every candidate of the named effects (default all) that applies to these tests."""
    return [c for name in (names or EFFECTS) for c in EFFECTS[name](campaign, tests)]
