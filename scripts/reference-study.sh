#!/usr/bin/env bash
# The reference study (Fang et al. 2025) end to end, as a chain of campaigns that build on
# each other: the three wall contacts (soil-steel, soil-film, film-steel) first, then the
# soil and film calibrations, which take their wall pairs from those calibrations; then
# the validation runs (film picking and peel, two seeds each) on every pair dem-calib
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
for seed in 0 1; do
  for t in picking peel; do
    $dc simulate campaigns/fang2025-validation.yaml --test "$t" --seed "$seed" --out "$out/$t-$seed" || status=1
  done
done
outputs=()            # the table names what is missing; a refused campaign left no folder
for d in soil-steel-wall soil-film-wall film-steel-wall fang2025-soil fang2025-film picking-0 picking-1 peel-0 peel-1; do
  [ -d "$out/$d" ] || continue
  case $d in peel-*) outputs+=("peel=$out/$d") ;; *) outputs+=("$out/$d") ;; esac
done
$dc replicate campaigns/fang2025-study.yaml "${outputs[@]}" --out "$out/replication" || status=1
exit $status
