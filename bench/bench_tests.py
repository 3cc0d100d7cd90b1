"""Runtime of every bench test of a campaign at its declared size: each test run once,
one LIGGGHTS process at a time, with its wall time, particle count where it reports one,
and its responses. Usage: python bench/bench_tests.py [CAMPAIGN.yaml] [TEST ...]
(default: campaigns/reference-materials.yaml, every test)."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from common import header  # noqa: E402

from dem_calib.campaign.loading import load_campaign  # noqa: E402
from dem_calib.simulate import simulate_once  # noqa: E402

DEFAULT = Path(__file__).parents[1] / "campaigns" / "reference-materials.yaml"


def main(argv: list[str]) -> None:
    path = Path(argv[0]) if argv else DEFAULT
    campaign = load_campaign(path)
    tests = argv[1:] or list(campaign.tests)
    print(header(f"bench tests of {path.name} at their declared sizes, one run each"))
    print(f"{'test':12s} {'template':14s} {'status':8s} {'wall s':>8s}  responses")
    with tempfile.TemporaryDirectory() as tmp:
        for test in tests:
            r = simulate_once(campaign, test, {}, {}, 0, Path(tmp) / test)
            shown = ", ".join(f"{k}={v:.4g}" for k, v in sorted(r["responses"].items()))
            print(f"{test:12s} {campaign.tests[test].template:14s} {r['status']:8s} "
                  f"{r['wall_s'] or 0:8.1f}  {shown or r['reason']}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
