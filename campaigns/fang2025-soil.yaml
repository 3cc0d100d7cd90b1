# The reference study's soil calibration end to end (Fang et al. 2025, Sections 2.3, 2.4.1
# and 3.2; Tables 4-6): Plackett-Burman screening of the soil-soil contact, steepest ascent
# toward the measured funnel heap (43.6 degrees, 5 heaps x 4 directions), Box-Behnken on
# the three factors kept, verification with fresh seeds.
#
# Two campaigns, run in order: soil-steel-wall.yaml first, then this one.
# The soil-steel contact comes from the lab's raw wall readings (slip 26.5 deg, roll
# S = 158 mm, collision S1 = 9.8 mm), solved jointly by soil-steel-wall.yaml
# (e 0.384, mu 0.494, mu_r 0.173). A campaign calibrates one factor space and screening
# and ascent follow its first target only, so the wall tests cannot share a stage with the
# heap; and the wall tests involve no soil-soil contact (one ball, or a raft whose spheres
# do not move against each other), so calibrating them first and holding them here loses
# nothing. The soil-steel values are taken from that campaign's calibration.json
# (out/soil-steel-wall, as scripts/reference-study.sh runs it): it must have run and
# converged first, or this campaign is refused (exit 2) naming both files.
#
# What differs from the study, and why (measured on LIGGGHTS 3.8.0 here):
# - Cohesion (SJKR energy density) is a fourth screened factor: the soil holds 9 %
#   moisture, and dry LIGGGHTS spheres stay near 35-39 degrees on this heap even at
#   mu = mu_r = 0.9. Pilot runs at the screening centre (e 0.4, mu 0.5, mu_r 0.27,
#   20,000 J/m3): 34.8 deg; mu 0.7: 35.8; mu_r 0.40: 37.4; 40,000 J/m3: 39.4; 90,000 J/m3
#   jams the funnel. Its range, 5,000-35,000 J/m3, is narrow enough that the ascent
#   moves friction and cohesion together instead of cohesion alone into jamming.
# - Static and rolling friction span the study's literature ranges (Section 3.2,
#   ref. [15]: 0.3-0.7 and 0.14-0.4); rolling friction in EDEM's convention as the study
#   gives it (doubled for LIGGGHTS' particle-particle contacts). Restitution spans Table
#   4's 0.4-0.6, not the literature's 0.2-0.6: at 0.2 with mu 0.7 and 35,000 J/m3 the heap
#   never came to rest (settling 3.8-4.8 s instead of 1.1, slopes of 8-9 degrees), and two
#   such runs in a 12-run screening swamp every effect.
#   The measured 43.6 lies above this box, as it did for the study's pre-experiment; the
#   ascent finds the region that reaches it instead of Table 4's hand-refined ranges.
# - Screening keeps 3 factors (max_factors) for a 15-run Box-Behnken, as the study's.
# - The ascent takes whole coded steps (base_step 1.0), so the Box-Behnken box around
#   the best step is one step wide on each side: with half a step (tried) the path
#   overshot onto the heap's plateau (44.9 and 44.7 deg at its last two steps), the box
#   moved the angle by little more than the seed spread, and the surface was noise
#   (model p 0.77, predicted R2 -5.2; verified 44.9 +- 0.8 against 43.6).
# - The heap is the demo's (4,000 grains of 2 mm on a 60 mm plate, 33-55 s a run with both
#   cores busy), not the lab's 2 kg: sized so that the whole campaign runs in about
#   12-15 minutes on 2 cores. On 3,000 grains / 54 mm the seed spread at 50,000 J/m3 was
#   3 degrees (44.0, 50.1, 44.9).
# - The reading is the fixed-base cone angle atan(H / R98), not the sector slope fit: its
#   seed-to-seed spread is lower on a heap this small (0.4 against 1.9 degrees at the
#   demo's point, soil-funnel-demo.yaml), so single runs can screen and step. Here, with
#   cohesion, it was 1.0-1.6 degrees (verification, Box-Behnken centre). The slope
#   (angle_of_repose) is in runs.csv for every run.
# - Box-Behnken centre points each have their own seed: the study's five identical
#   centre runs (44.71 each, Table 5) give zero pure error.
#
# What it gave here (LIGGGHTS 3.8.0, 2 cores; 37 runs, 1,360 s of run time, about
# 12 minutes from scratch):
# - Screening (height angle, mean 31.8 deg): rolling friction +6.7 deg (p 6e-6), static
#   friction +5.5 (p 2e-5), cohesion +5.1 (p 4e-5) kept; restitution -1.2 (p 0.07) held
#   at 0.5 (significant at alpha 0.10, but fourth).
# - Ascent from 34.2 deg: 40.8, 44.1, 44.7; step 2 (mu 0.83, mu_r 0.53, 43,090 J/m3) is
#   the nearest and centres the Box-Behnken on mu 0.63-1.03, mu_r 0.40-0.66,
#   28,090-58,090 J/m3.
# - Box-Behnken: model p 0.003, R2 0.967, adjusted 0.907, predicted 0.838, adequate
#   precision 12.8, lack of fit p 0.92; only cohesion is significant (p 8e-5; static and
#   rolling friction p 0.19 and 0.20 in this box), so the solution set spans the whole
#   friction ranges and fixes cohesion: mu 0.838, mu_r 0.523 (EDEM; 1.046 LIGGGHTS),
#   38,115 J/m3, restitution 0.5 (the study: 0.52, 0.74, 0.22, no cohesion).
# - Verified with 6 fresh seeds: 43.63 +- 1.01 deg against 43.6 (no corrective step);
#   the slope reading at that point, 42.96 +- 1.32.
# Run again on 2026-12-15 with soil-steel taken from soil-steel-wall's calibration.json
# (unrounded, e 0.3844, mu 0.4943, mu_r 0.1729): mu 0.875, mu_r 0.523 (EDEM), 37,300 J/m3,
# verified 43.5 +- 0.8 deg (n = 6). The family (95 %): mu 0.68-1.06, mu_r 0.41-0.65,
# cohesion 27,400-49,400 J/m3, none identified. `dem-calib advise out/fang2025-soil` (36
# runs): no candidate pins them; the slip on the soil's own grains does not slide (its
# cohesion holds the raft at 80 degrees), the drop on them moves 23 times its seed noise
# along the family but off the family's thickness. A reading of the cohesion itself (a
# shear or tensile test of the moist soil) is what this family needs.
name: fang2025-soil
description: Soil-soil contact by screening, steepest ascent and Box-Behnken on the funnel heap
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}   # Section 2.3
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                # 65Mn
interactions:
  soil-steel: {calibration: ../out/soil-steel-wall/calibration.json}   # soil-steel-wall.yaml
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22, cohesion: 20000}  # all calibrated below; 3.2's result
parameters:
  soil-soil.restitution: {low: 0.4, high: 0.6}          # Table 4 (see above)
  soil-soil.static_friction: {low: 0.3, high: 0.7}      # Section 3.2
  soil-soil.rolling_friction: {low: 0.14, high: 0.40}   # Section 3.2, EDEM convention
  soil-soil.cohesion: {low: 5000, high: 35000}          # J/m3 (SJKR): 9 % moisture
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.03, n_particles: 4000}
measurements:
  - {test: funnel, response: height_angle, value: 43.6, n: 20}   # Section 2.3: 5 heaps x 4 directions
stages:
  - {kind: plackett_burman, alpha: 0.10, max_factors: 3}
  - {kind: steepest_ascent, steps: 3, base_step: 1.0}
  - {kind: box_behnken, centre_points: 3}
  - {kind: verify, replicates: 6, tolerance: 1.0, refine: 1}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 900, jobs: 2}
