"""Conformance suites for the parts a lab may add in its own package (a bench test, a
stage kind), the ones every shipped part passes: `bench_test_checks(name)` and
`stage_checks(kind, launcher)` give the checks one by one (for pytest's parametrize),
`check_bench_test` and `check_stage` run them all."""

from .bench_tests import Check, bench_test_checks, check_bench_test
from .stages import check_stage, stage_checks

__all__ = ["Check", "bench_test_checks", "check_bench_test", "check_stage", "stage_checks"]
