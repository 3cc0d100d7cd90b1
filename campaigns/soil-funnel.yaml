# The reference study's soil-soil calibration (Fang et al. 2025, Section 3.2) done by
# LIGGGHTS: Box-Behnken over restitution, static and rolling friction on the funnel heap's
# slope (sector free-surface fit), with seed replicates of every point so that pure error
# and lack of fit are real (the study's five identical centre runs made them zero).
# About 40 runs of ~90 s: roughly 30-40 minutes on 2 cores.
#
# Differences from the study, measured on LIGGGHTS 3.8.0 here:
# - Rolling friction in EDEM's convention as the study reports it; particle-particle
#   values are doubled for LIGGGHTS (R* = R/2 for equal spheres).
# - Cohesion 50,000 J/m3 fixed (9 % soil moisture): dry LIGGGHTS spheres stay below 40
#   degrees. Ranges widened from Table 4 to where LIGGGHTS heaps reach 43.6 degrees.
# - A 80 mm plate with ~9,000 grains: small heaps are dome shaped and noisy.
name: soil-funnel
description: Soil-soil contact by Box-Behnken on the funnel heap slope
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22, cohesion: 50000}
parameters:
  soil-soil.restitution: {low: 0.4, high: 0.6}
  soil-soil.static_friction: {low: 0.6, high: 1.0}
  soil-soil.rolling_friction: {low: 0.20, high: 0.45}
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.04, n_particles: 9000,
           funnel_top_radius: 0.045}
measurements:
  - {test: funnel, response: angle_of_repose, value: 43.6, n: 20}
stages:
  - {kind: box_behnken, centre_points: 5, replicates: 2}
  - {kind: verify, replicates: 8, tolerance: 1.0, refine: 2}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 1800, jobs: 2}
