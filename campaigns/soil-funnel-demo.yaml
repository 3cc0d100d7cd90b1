# Demo: the reference study's soil-soil calibration (Fang et al. 2025, Section 3.2) on a
# small funnel heap, sized to finish in about 7 minutes on 2 cores (21 LIGGGHTS runs; 379 s measured
# from a clean clone, set-up included).
# Same factors as the study's Box-Behnken (restitution, static and rolling friction).
#
# What differs from the study, and why (all measured on LIGGGHTS 3.8.0 here):
# - Rolling friction is given in EDEM's convention, as the study reports it; dem-calib
#   doubles particle-particle values for LIGGGHTS (R* = R/2 for equal spheres).
# - Cohesion 50,000 J/m3 (SJKR) is fixed: the soil holds 9 % moisture, and dry LIGGGHTS
#   spheres top out near 35-39 degrees on this heap even at mu = 0.9, mu_r = 0.9, short of
#   the measured 43.6 (the closing-the-loop stage is meant to find such an effect).
# - Ranges are widened from Table 4 (static 0.70-0.80, rolling 0.20-0.32) to 0.6-1.0 and
#   0.20-0.45, where LIGGGHTS heaps reach the measured angle.
# - The calibrated reading is the fixed-base cone angle atan(H / R98) (ISO 4324 style) of a
#   heap that fills its 60 mm plate, quieter than the sector slope fit on this small heap
#   (at the declared values, 12 seeds: sd 1.2 degrees against 2.9, bench/noise.py). Its own
#   spread varies over the factor space: 5 seeds at one point spread 0.4 degrees, but one
#   demo run's centre points read 43.1 / 44.8 / 45.1 and its verification seeds 40.7-45.5
#   (sd 1.5): its Box-Behnken surface was not significant
#   (model p 0.054, predicted R2 -0.37), and the answer rested on the verification runs
#   (page 1 of report.pdf says which). Both readings are in runs.csv; soil-funnel.yaml
#   calibrates the slope on a larger heap.
name: soil-funnel-demo
description: Soil-soil contact by Box-Behnken on the funnel heap (demo size)
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}   # Section 2.3, 2 mm grains
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                # 65Mn
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}  # Section 2.4.1
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22, cohesion: 50000}
parameters:
  soil-soil.restitution: {low: 0.4, high: 0.6}
  soil-soil.static_friction: {low: 0.6, high: 1.0}
  soil-soil.rolling_friction: {low: 0.20, high: 0.45}
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.03, n_particles: 4000}
measurements:
  - {test: funnel, response: height_angle, value: 43.6, n: 20}   # 5 heaps x 4 directions
stages:
  - {kind: box_behnken, centre_points: 3}
  - {kind: verify, replicates: 6, tolerance: 1.0, refine: 1}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 900, jobs: 2}
