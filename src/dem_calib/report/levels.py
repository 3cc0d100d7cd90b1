"""A campaign calibrated at several moisture levels: each parameter with its 95 % interval
against moisture (levels.csv, levels.pdf), the runs each level added to the shared store,
read from the levels' own finished folders (out/levels/<name>/)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from .. import __version__  # noqa: E402
from ..execution.store import read_json  # noqa: E402
from ..manifest import atomic, write_manifest  # noqa: E402
from .layout import A4  # noqa: E402
from .material import campaign_hash  # noqa: E402
from ..numbers import fmt, fmt_interval, unit_of  # noqa: E402


def level_rows(campaign, out: Path) -> pd.DataFrame:
    """One row per (level, parameter): value (a rolling friction in the campaign's
    convention, named in `convention`), 95 % interval, identified, whether the
    level verified, the runs its calibration rests on (its own and those its sequential
    stages took from the store) and how many of them no earlier level had made."""
    rows, earlier = [], set()
    for level in campaign.levels:
        folder = Path(out) / "levels" / level.name
        cal = read_json(folder / "calibration.json") or {}
        runs = pd.read_csv(folder / "runs.csv") if (folder / "runs.csv").is_file() else pd.DataFrame()
        keys = set(runs["key"].dropna()) if "key" in runs else set()
        for warm in folder.glob("*_warm_start.json"):        # runs a sequential stage took from the store
            keys |= set((read_json(warm) or {}).get("keys", []))
        new = keys - earlier
        earlier |= keys
        for name, p in (cal.get("parameters") or {}).items():
            lo, hi = p.get("interval_95") or (None, None)
            rolling = name.endswith("rolling_friction")
            rows.append({"level": level.name, "moisture": level.moisture, "parameter": name, "unit": unit_of(name),
                         "convention": campaign.rolling_friction_convention if rolling else "",
                         "value": p.get("value"), "interval_low": lo, "interval_high": hi,
                         "identified": p.get("identified"), "verified": cal.get("verified"),
                         "runs": len(keys), "new_runs": len(new)})
    return pd.DataFrame(rows)


def level_lines(rows: pd.DataFrame) -> list[str]:
    """The log's summary: per level, its runs and each parameter."""
    out = []
    if not len(rows):
        return out
    for (name, moisture), g in rows.groupby(["level", "moisture"], sort=False):
        first = g.iloc[0]
        out.append(f"level {name} (moisture {moisture:.3g} kg/kg): {first['runs']} runs, {first['new_runs']} new; "
                   + "; ".join(f"{r.parameter} {fmt(r.value, r.unit, True)} "
                               f"{fmt_interval((r.interval_low, r.interval_high), r.unit)}"
                               + ("" if r.identified else " NOT identified") for r in g.itertuples()))
    return out


def write_levels(campaign, out: Path) -> list[Path]:
    """levels.csv and levels.pdf (one A4 page: a panel per parameter, its value and 95 %
    interval at each moisture, open markers where not identified), then out/outputs.json."""
    out = Path(out)
    rows = level_rows(campaign, out)
    csv = out / "levels.csv"
    with atomic(csv) as tmp:
        rows.to_csv(tmp, index=False)
    pdf = out / "levels.pdf"
    params = [n for n in campaign.parameters if len(rows) and n in set(rows["parameter"])]
    fig, axes = plt.subplots(max(len(params), 3), 1, figsize=A4, squeeze=False)   # a third of a page each
    for ax in axes[len(params):, 0]:
        ax.set_visible(False)
    fig.suptitle(f"{campaign.name}: calibrated parameters against moisture", fontsize=12)
    for ax, name in zip(axes[:, 0], params):
        g = rows[rows.parameter == name]
        unit = g["unit"].iloc[0]
        low, high = g["interval_low"].astype(float), g["interval_high"].astype(float)
        ax.errorbar(100 * g["moisture"], g["value"], yerr=[g["value"] - low, high - g["value"]],
                    fmt="none", ecolor="0.4", capsize=4)
        for ident in (True, False):
            sel = g[g["identified"].astype(bool) == ident]
            if len(sel):
                ax.plot(100 * sel["moisture"], sel["value"], "o", color="C0", mfc="C0" if ident else "white",
                        label="value, 95 % interval" + ("" if ident else " (NOT identified)"))
        rng = campaign.parameters.get(name)
        if rng is not None:
            ax.axhspan(rng.low, rng.high, color="0.93", zorder=0, label="range searched")
        edem = name.endswith("rolling_friction") and campaign.rolling_friction_convention == "edem"
        ax.set_ylabel(name + ("" if unit == "1" else f" ({unit})") + (" (EDEM)" if edem else ""), fontsize=9)
        ax.set_xlabel("moisture content (%)", fontsize=9)
        ax.margins(x=0.2)
        ax.legend(fontsize=7, loc="best")
    runs = rows.drop_duplicates("level") if len(rows) else rows
    fig.text(0.06, 0.015, "; ".join(f"{r.level}: {r.runs} runs, {r.new_runs} new, "
                                    + ("verified" if r.verified else "NOT verified") for r in runs.itertuples()),
             fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    with atomic(pdf) as tmp, PdfPages(tmp) as book:
        book.savefig(fig)
    png = out / "levels.png"
    with atomic(png) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    write_manifest(out, [csv, pdf, png], campaign=campaign.name, campaign_sha256=campaign_hash(campaign),
                   dem_calib=__version__, levels=[level.name for level in campaign.levels])
    return [csv, pdf, png]
