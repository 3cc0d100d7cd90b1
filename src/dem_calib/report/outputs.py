"""Every output of a finished campaign, written in order and closed by the manifest."""

from __future__ import annotations

from pathlib import Path

from .. import __version__
from ..manifest import write_manifest
from .material import campaign_hash, liggghts_version
from .pdf import write_report
from .tables import write_tables


def write_outputs(result) -> list[Path]:
    """Tables, report and figures of `result`, then outputs.json listing them (last)."""
    out = Path(result.out)
    written = write_tables(result) + [write_report(result)]
    keys = sorted(set(result.runs.key)) if "key" in result.runs else []
    extra = [out / "campaign.json", out / "input_warnings.json", *sorted((out / "figures").glob("*.png"))]
    write_manifest(out, written + extra, campaign=result.campaign.name, campaign_sha256=campaign_hash(result.campaign),
                   dem_calib=__version__, liggghts_version=liggghts_version(result), run_keys=keys)
    return written
