"""`dem-calib design`: the design matrix of a campaign's first design stage, before any run.

Only the first design stage (Plackett-Burman, Box-Behnken, central composite) can be known in advance: it
works in the campaign's declared factor space. Every later stage's design depends on the
results of the stages before it (screening holds factors, the ascent moves the region,
verification solves the fitted surface).
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .analysis.terms import factor_letters
from .doe.table import output_table
from .space import FactorSpace
from .stages import stages_of
from .stages.common import design_runs


@dataclass(frozen=True)
class StageDesign:
    """stage: the pipeline's stage name (`<index>-<kind>`); table: one row per run (std_order,
    run_order, point, replicate, then each factor actual and `_coded`), or None when the
    design is not known before the run; note: why not, or what the table is."""
    stage: str
    table: pd.DataFrame | None
    note: str


def stage_designs(campaign) -> list[StageDesign]:
    """Every stage in order: the first design stage's matrix (its numbers at 12 significant
    digits: 0.2, not 0.19999999999999996), the others explained."""
    space = FactorSpace.of(campaign)
    out, first = [], None
    for stage in stages_of(campaign):
        preview = stage.preview(space) if first is None else None
        if preview is not None:
            coded, what = preview
            replicates = stage.design_replicates
            table = output_table(design_runs(coded, space, replicates))
            first = stage.name
            out.append(StageDesign(stage.name, table, f"{what} x {replicates} seed replicates = {len(table)} "
                                   f"runs per test, in the declared ranges of {len(space.names)} factors"))
        elif first is None:
            out.append(StageDesign(stage.name, None, "comes before any design stage: nothing to design"))
        else:
            before = ", ".join(d.stage for d in out)
            out.append(StageDesign(stage.name, None, f"its design depends on the results of the stages before "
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


def designs_text(designs: list[StageDesign], names, written: list[Path], width: int = 100) -> str:
    """The designs as `dem-calib design` prints them: no line wider than `width`."""
    wrap = textwrap.TextWrapper(width=width, subsequent_indent="    ", break_long_words=False,
                                break_on_hyphens=False)
    text = "\n".join(wrap.fill(f"{d.stage}: {d.note}") + ("" if d.table is None else "\n"
                     + design_text(d.table, names, width)) for d in designs)
    return text + ("\n" + wrap.fill("wrote " + ", ".join(str(p) for p in written)) if written else "")


def design_text(table: pd.DataFrame, names: Sequence[str], width: int = 100) -> str:
    """A design table printed for a person, no line wider than ``width``: factor columns
    named by letter (A, B, ... with a legend), coded values beside the actual ones
    (``A_coded``), and the columns wrapped into blocks when they do not fit."""
    names = [n for n in names if n in table.columns]
    letters = factor_letters(len(names))
    legend = [textwrap.shorten(f"  {letter} = {name}", width, placeholder="...")
              for letter, name in zip(letters, names)]
    renamed = {}
    for letter, name in zip(letters, names):
        renamed[name] = letter
        renamed[f"{name}_coded"] = f"{letter}_coded"
    shown = output_table(table).rename(columns=renamed)
    body = shown.to_string(index=False, line_width=width)
    lines = [line.rstrip() for line in body.splitlines()]
    return "\n".join(legend + lines)
