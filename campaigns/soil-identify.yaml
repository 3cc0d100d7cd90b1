# Identification on the study's soil: which soil-soil parameters does one heap pin, and
# which measurement pins the rest?
#
# The measurements are SYNTHETIC: simulated here (LIGGGHTS 3.8.0) from a hidden truth the
# calibration does not know, soil-soil mu 0.5, mu_r 0.2 (LIGGGHTS convention), e 0.5:
# the mean of 3 seeds for each reading, with the std of a mean of 5 lab readings (heap
# 22.08 deg; the drum's dynamic angle 36.66 +- 0.67 deg and the discharge's 0.02371 +-
# 0.00071 kg/s at the same truth, for the advisor's candidates).
#
# What it gave here (LIGGGHTS 3.8.0: 13 + 3 runs and the advisor's 70, about 20 minutes
# on 2 cores): the heap is reached (verified 22.70 +- 1.58 against 22.08), and the family
# leaves every parameter unidentified: restitution 0.31-0.69, static friction 0.32-0.89,
# rolling friction 0.11-0.44 (95 %; the truth inside each). The advisor (26 readings at 5
# members of the family) ranks first the drop of a soil grain on a plate of soil grains
# (its restitution would narrow from 0.38 to 0.010), then the slip on the same plate (its
# static_friction and slip_angle would narrow static friction from 0.57 to 0.011 and
# 0.016); the lift at other conditions, the drum and the discharge move 2-6 times their
# seed noise and narrow rolling friction at best to 0.15.
# campaigns/soil-identify-slip.yaml measures the slip: static friction 0.491-0.509 (0.0185
# wide, as the advisor predicted).
# campaigns/soil-identify-joint.yaml measures the drum and the bulk density instead.
name: soil-identify
description: One heap leaves a friction family; the advisor names the measurement that breaks it.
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
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 3, tolerance: 1.0}
  - {kind: advise, seeds: 2, points: 3}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 1}
