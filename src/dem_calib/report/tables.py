"""CSV and JSON outputs of a campaign (DESIGN section 4)."""

from __future__ import annotations

from pathlib import Path

from ..execution.store import write_json


def write_tables(result) -> list[Path]:
    """runs.csv, screening_<stage>.csv (effects), ascent_<stage>.csv (path),
    anova_<stage>_<response>.csv and calibration.json into the output folder."""
    out = Path(result.out)
    written = [out / "runs.csv"]
    result.runs.to_csv(written[0], index=False)
    for kind, tables in (("screening", result.screening), ("ascent", result.ascent)):
        for stage, table in tables.items():
            written.append(out / f"{kind}_{stage}.csv")
            table.to_csv(written[-1], index=False)
    for (stage, test, response), surface in result.surfaces.items():
        path = out / f"anova_{stage}_{response}.csv"
        surface.anova.to_csv(path, index=False)
        written.append(path)
    for name, data in (("calibration.json", result.calibration), ("loop.json", result.loop)):
        if data:
            written.append(out / name)
            write_json(written[-1], data)
    return written
