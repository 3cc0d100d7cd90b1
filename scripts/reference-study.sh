#!/usr/bin/env bash
# The reference study (Fang et al. 2025) end to end, as a chain of campaigns that build on
# each other: the three wall contacts (soil-steel, soil-film, film-steel) first, then the
# soil and film calibrations, which take their wall pairs from those calibrations; then
# the validation runs (film picking with ten seeds, peel with two) on every pair dem-calib
# calibrated, and the replication table beside the study's published values.
# A campaign whose upstream calibration is missing or did not converge is refused (exit 2)
# and the chain goes on with the rest; every finished run is reused when run again.
# The campaigns name their upstream calibrations as out/<campaign>/calibration.json, so
# the outputs go to out/ of this checkout. Usage: bash scripts/reference-study.sh
set -uo pipefail
cd "$(dirname "$0")/.."
out=out
dc=.venv/bin/dem-calib
status=0
for c in soil-steel-wall soil-film-wall film-steel-wall fang2025-soil fang2025-film; do
  $dc run "campaigns/$c.yaml" --out "$out/$c" || status=1     # 1: an unmet target, reported
done
picks=()               # the pick rate over 10 repeats, as the study's lab measured it (Section 3.4)
for seed in 0 1 2 3 4 5 6 7 8 9; do
  $dc simulate campaigns/fang2025-validation.yaml --test picking --seed "$seed" --out "$out/picking-$seed" || status=1
  picks+=("picking-$seed")
done
# the torque's convergence with grain size, the k^-4 law at a second scale, and what the
# pick rate answers to (bench/picking_convergence.py reads the same tests), elastic teeth
# and film sheets, 3 seeds each
for test in picking_d3mm picking_d2p5mm picking_scale0p15 picking_one_row picking_shallow picking_100rpm \
            picking_elastic picking_sheets picking_sheets_shallow; do
  for seed in 0 1 2; do
    $dc simulate campaigns/fang2025-validation.yaml --test "$test" --seed "$seed" --out "$out/$test-$seed" || status=1
    picks+=("$test-$seed")
  done
done
for seed in 0 1; do
  $dc simulate campaigns/fang2025-validation.yaml --test peel --seed "$seed" --out "$out/peel-$seed" || status=1
done
outputs=()            # the table names what is missing; a refused campaign left no folder
for d in soil-steel-wall soil-film-wall film-steel-wall fang2025-soil fang2025-film "${picks[@]}" peel-0 peel-1; do
  [ -d "$out/$d" ] || continue
  case $d in peel-*) outputs+=("peel=$out/$d") ;; *) outputs+=("$out/$d") ;; esac
done
$dc replicate campaigns/fang2025-study.yaml "${outputs[@]}" --out "$out/replication" || status=1
exit $status
