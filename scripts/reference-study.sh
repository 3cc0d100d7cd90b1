#!/usr/bin/env bash
# The reference study (Fang et al. 2025) end to end: the wall contacts, the soil and film
# calibrations, the validation runs (film picking and peel, two seeds each) and the
# replication table beside the study's published values. About 75 minutes on 2 cores
# (the film campaign takes most of it); every finished run is reused when run again.
# Usage: bash scripts/reference-study.sh [OUT]   (default out/)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out}
dc=.venv/bin/dem-calib
status=0
for c in soil-steel-wall fang2025-soil fang2025-film; do
  $dc run "campaigns/$c.yaml" --out "$out/$c" || status=1     # 1: an unmet target, reported
done
for seed in 0 1; do
  for t in picking peel; do
    $dc simulate campaigns/fang2025-validation.yaml --test "$t" --seed "$seed" --out "$out/$t-$seed" || status=1
  done
done
$dc replicate campaigns/fang2025-study.yaml "$out/soil-steel-wall" "$out/fang2025-soil" "$out/fang2025-film" \
  "$out/picking-0" "$out/picking-1" "peel=$out/peel-0" "peel=$out/peel-1" --out "$out/replication"
exit $status
