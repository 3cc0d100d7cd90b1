"""One real LIGGGHTS run per named point, two at once, for the *_liggghts tests."""

from dem_calib.execution.build import build_run
from dem_calib.execution.launcher import Launcher
from dem_calib.execution.local import LocalExecutor


def run_points(campaign, test: str | None, points: dict, folder, timeout_s: float = 300,
               settings: dict | None = None) -> dict:
    """{name: (responses, run folder)} of one run per point; every run must finish. A point
    is parameter values of `test`, or (test, values), or (test, values, settings); the
    `settings` given here apply to every point."""
    launcher = Launcher()
    specs = {}
    for name, point in points.items():
        t, values, own = (test, point, {}) if isinstance(point, dict) else (tuple(point) + ({},))[:3]
        specs[name] = build_run(campaign, t, values, 0, launcher.version,
                                settings_override=(settings or {}) | own or None)
    records = {s.key: r for s, r in LocalExecutor(2).map(list(specs.values()), folder / "out", launcher, timeout_s)}
    out = {}
    for name, spec in specs.items():
        rec = records[spec.key]
        assert rec["state"] == "done", (name, rec)
        out[name] = (rec["responses"], folder / "out" / "runs" / spec.key)
    return out
