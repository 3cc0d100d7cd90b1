"""CSV and JSON outputs of a campaign (DESIGN section 4)."""

from __future__ import annotations

import re
from pathlib import Path

from ..execution.store import write_json


def write_tables(result) -> list[Path]:
    """runs.csv, screening_<stage>.csv (effects), ascent_<stage>.csv (path),
    anova_<stage>_<response>.csv, family.csv (samples of the parameter sets consistent with
    the measurements), calibration.json, loop.json and advise.json into the output folder."""
    out = Path(result.out)
    written = [out / "runs.csv"]
    result.runs.to_csv(written[0], index=False)
    for kind, tables in (("screening", result.screening), ("ascent", result.ascent)):
        for stage, table in tables.items():
            written.append(out / f"{kind}_{stage}.csv")
            table.to_csv(written[-1], index=False)
    for (stage, case, response), surface in result.surfaces.items():
        slug = "" if "[" not in case else re.sub(r"[^A-Za-z0-9.=_-]+", "_", case).strip("_") + "_"
        path = out / f"anova_{stage}_{slug}{response}.csv"
        surface.anova.to_csv(path, index=False)
        written.append(path)
    if result.family is not None:
        written.append(out / "family.csv")
        result.family.samples.to_csv(written[-1], index=False)
    for name, data in (("calibration.json", result.calibration), ("loop.json", result.loop),
                       ("advise.json", result.advice)):
        if data:
            written.append(out / name)
            write_json(written[-1], data)
    return written
