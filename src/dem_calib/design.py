"""`dem-calib design`: the design matrix of a campaign's first design stage, before any run.

Only the first design stage (Plackett-Burman or Box-Behnken) can be known in advance: it
works in the campaign's declared factor space. Every later stage's design depends on the
results of the stages before it (screening holds factors, the ascent moves the region,
verification solves the fitted surface).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .schema import BoxBehnkenStage, Campaign, PlackettBurmanStage
from .doe import box_behnken, plackett_burman
from .pipeline import design_runs
from .space import FactorSpace


@dataclass(frozen=True)
class StageDesign:
    """stage: the pipeline's stage name (`<index>-<kind>`); table: one row per run (std_order,
    run_order, point, replicate, then each factor actual and `_coded`), or None when the
    design is not known before the run; note: why not, or what the table is."""
    stage: str
    table: pd.DataFrame | None
    note: str


def stage_designs(campaign: Campaign) -> list[StageDesign]:
    """Every stage in order: the first design stage's matrix, the others explained."""
    space = FactorSpace.of(campaign)
    k = len(space.names)
    out, first = [], None
    for index, stage in enumerate(campaign.stages):
        name = f"{index + 1}-{stage.kind}"
        if first is None and isinstance(stage, (PlackettBurmanStage, BoxBehnkenStage)):
            if isinstance(stage, PlackettBurmanStage):
                coded = plackett_burman(k)[:, :k]
                what = f"Plackett-Burman, {len(coded)} points"
            else:
                coded = box_behnken(k, stage.centre_points)
                what = f"Box-Behnken, {len(coded)} points with {stage.centre_points} centre points"
            table = design_runs(coded, space, stage.replicates)
            first = name
            out.append(StageDesign(name, table, f"{what} x {stage.replicates} seed replicates = "
                                   f"{len(table)} runs per test, in the declared ranges of {k} factors"))
        elif first is None:
            out.append(StageDesign(name, None, "comes before any design stage: nothing to design"))
        else:
            before = ", ".join(d.stage for d in out)
            out.append(StageDesign(name, None, f"its design depends on the results of the stages before "
                                   f"it ({before}); it is known only when the campaign runs"))
    return out


def write_designs(designs: list[StageDesign], out: Path) -> list[Path]:
    """`out/design_<stage>.csv` for every stage with a known design."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for d in designs:
        if d.table is not None:
            path = out / f"design_{d.stage}.csv"
            d.table.to_csv(path, index=False)
            written.append(path)
    return written
