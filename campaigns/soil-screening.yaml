# The reference study's full route (Fang et al. 2025, Section 3.2) on a small funnel heap:
# Plackett-Burman screening of six contact parameters, steepest ascent on the significant
# ones toward the measured angle, Box-Behnken around the best step, verification.
# Measured here (LIGGGHTS 3.8.0, 2 cores): 86 runs in 9 minutes. The screening found all six
# effects significant on this small heap (rolling friction +5.8, cohesion +4.5, soil-soil
# restitution -3.9, wall friction +3.1 degrees), the ascent climbed from 31.5 to 42.1 degrees
# in 3 steps, and the 6-factor Box-Behnken around it verified at 43.66 +- 0.91 (n = 4).
#
# The ranges start low on purpose (dry-looking soil, small friction): the measured 43.6
# degrees lies outside them, and the ascent has to find the region that reaches it.
# Rolling friction in EDEM's convention as the study reports it (doubled for LIGGGHTS'
# particle-particle contacts). Reading: fixed-base cone angle atan(H / R98), the seed-stable
# one on a small heap (see soil-funnel-demo.yaml).
name: soil-screening
description: Screening, steepest ascent and Box-Behnken on the funnel heap (small heap)
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}   # Section 2.3
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                # 65Mn
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}  # Section 2.4.1
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22, cohesion: 20000}
parameters:
  soil-soil.restitution: {low: 0.3, high: 0.7}
  soil-soil.static_friction: {low: 0.4, high: 0.8}
  soil-soil.rolling_friction: {low: 0.10, high: 0.25}
  soil-soil.cohesion: {low: 0, high: 40000}          # J/m3 (SJKR): the soil holds 9 % water
  soil-steel.restitution: {low: 0.3, high: 0.6}
  soil-steel.static_friction: {low: 0.4, high: 0.6}  # measured 0.50 (Section 2.4.1)
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.02, n_particles: 1500}
measurements:
  - {test: funnel, response: height_angle, value: 43.6, n: 20}
stages:
  - {kind: plackett_burman, alpha: 0.10}
  - {kind: steepest_ascent, steps: 6, base_step: 0.6}
  - {kind: box_behnken, centre_points: 3}
  - {kind: verify, replicates: 4, tolerance: 1.0, refine: 1}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 2}
