# Identification on the study's soil: which soil-soil parameters does one heap pin, and
# which measurement pins the rest?
#
# The measurements are SYNTHETIC: simulated here (LIGGGHTS 3.8.0) from a hidden truth the
# calibration does not know, soil-soil mu 0.5, mu_r 0.2 (LIGGGHTS convention), e 0.5:
# the mean of 3 seeds for each reading, with the std of a mean of 5 lab readings.
#
# soil-identify.yaml with the drum's dynamic angle measured too, solved jointly. What it
# gave here (LIGGGHTS 3.8.0, 2 cores: 26 + 6 runs, 10 minutes): both readings verified
# (heap 22.01 +- 0.50 against 22.08, drum 37.01 +- 0.93 against 36.66); rolling friction
# now identified, 0.16-0.33 (was 0.18-0.39), static friction still not, 0.31-0.86 (was
# 0.31-0.89), the truth inside both. The drum reads rolling friction much as the heap
# does (its surface: rolling friction's sum of squares 296 against static friction's 26)
# and its Box-Behnken surface has 3 residual degrees of freedom, so the joint family
# narrows little; the advisor predicted as much (0.58 -> 0.45 for static friction).
name: soil-identify-joint
description: The heap and the drum the advisor named, solved jointly, break the friction family.
rolling_friction_convention: liggghts
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.5, rolling_friction: 0.31}   # Section 2.4.1
  soil-soil: {restitution: 0.5, static_friction: 0.5, rolling_friction: 0.2}
parameters:
  soil-soil.restitution: {low: 0.3, high: 0.7}
  soil-soil.static_friction: {low: 0.3, high: 0.9}
  soil-soil.rolling_friction: {low: 0.05, high: 0.45}
tests:
  lift: {template: cylinder_lift, material: soil, wall: steel, cylinder_radius: 0.01, n_particles: 1500,
         lift_speed: 0.05}
  drum: {template: drum, material: soil, wall: steel}
  discharge: {template: discharge, material: soil, wall: steel, silo_radius: 0.02, orifice_diameter: 0.016,
              n_particles: 3000}
measurements:
  - {test: lift, response: height_angle, value: 22.08, std: 1.0, n: 5}
  - {test: drum, response: dynamic_angle, value: 36.66, std: 1.0, n: 5}
  - {test: discharge, response: bulk_density, value: 910.6, std: 8.0, n: 5}   # seeds 906.3, 905.9, 919.5
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 3, tolerance: 1.0}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 2}
