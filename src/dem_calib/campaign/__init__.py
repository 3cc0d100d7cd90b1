"""The campaign file: its schema (built from the bench-test and stage registries), loading
with lines and plausibility, interactions chained from another calibration, and the lab
readings `dem-calib measure` reduces to measurement rows."""
