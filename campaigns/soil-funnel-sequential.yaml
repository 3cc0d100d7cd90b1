# The demo (soil-funnel-demo.yaml) by a sequential design instead of its Box-Behnken: a
# 6-run Latin hypercube, then batches placed on Gaussian-process surrogates, the point
# most likely to verify replicated 4 times (the verify stage reuses those runs), then a
# batch that explores while the parameter intervals still narrow. The README's first
# command. Measured here (bench/run_count.py, three seed sets): verified within 1 degree
# after 10, 14 and 10 LIGGGHTS runs, 12, 16 and 12 in all, 5.0-5.8 minutes on 2 cores
# (the Box-Behnken route: 21-27 runs, 7-9 minutes).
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
#   heap that fills its 60 mm plate: at the declared values its seed-to-seed sd is 1.2
#   degrees against 2.9 for the sector slope fit on this small heap (12 seeds,
#   bench/noise.py; 0.4 at one other point), 2.5 times quieter at the same cost. Both
#   readings are in runs.csv; soil-funnel.yaml calibrates the slope on a larger heap.
name: soil-funnel-sequential
description: Soil-soil contact by a sequential design on Gaussian-process surrogates, the demo heap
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
  - {kind: sequential, replicates: 4, tolerance: 1.0, budget: 24}
  - {kind: verify, replicates: 4, tolerance: 1.0, refine: 1}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 900, jobs: 2}
