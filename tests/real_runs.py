"""One real LIGGGHTS run per named parameter point of a campaign's test, for the *_liggghts tests."""

from dem_calib.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor


def run_points(campaign, test: str, points: dict[str, dict], folder, timeout_s: float = 300) -> dict:
    """{name: (responses, run folder)} of one run per point, two LIGGGHTS at once; every run
    must finish."""
    launcher = Launcher()
    specs = {name: build_run(campaign, test, values, 0, launcher.version) for name, values in points.items()}
    records = {s.key: r for s, r in LocalExecutor(2).map(list(specs.values()), folder / "out", launcher, timeout_s)}
    out = {}
    for name, spec in specs.items():
        rec = records[spec.key]
        assert rec["state"] == "done", (name, rec)
        out[name] = (rec["responses"], folder / "out" / "runs" / spec.key)
    return out
