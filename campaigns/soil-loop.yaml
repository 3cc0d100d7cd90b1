# Closing the loop on the study's soil (Fang et al. 2025, Section 2.3 materials): the
# campaign declares restitution and soil-soil friction only, as the study did, and the
# loop stage tests whether that model can reproduce every measurement.
#
# The study reports one heap angle, too little to tell effects apart, so these
# measurements are SYNTHETIC: they were simulated here (LIGGGHTS 3.8.0, 3 seeds per plate)
# from a hidden truth the campaign does not declare, soil-soil cohesion 50,000 J/m3 (the
# soil holds 9 % water), with mu 0.5, mu_r 0.3 (LIGGGHTS), e 0.5, plus the noise of a
# mean of 5 lab readings. Two plate sizes and three readings per heap (fixed-base angle,
# slope, grains kept on the plate = heap mass) give the loop more measurements than
# parameters. The calibration fits the angle, as a lab calibrates; the other readings are
# `target: false`, checked by the loop. Replace them with lab data of the same shape.
#
# What it gave here (LIGGGHTS 3.8.0, 2 cores: 123 runs of 3-10 s, 6.3 minutes): the angle is
# unreachable without cohesion; misfit chi2 2030 on 4 df; scores cohesion 1986, a rougher
# plate (wall friction higher) 1648, the rolling model and the size distribution negative.
# Recalibrated with cohesion among the factors (Box-Behnken over restitution, rolling
# friction and cohesion, 13 points per plate; static friction held, its probe moved no
# reading): cohesion 54,700 J/m3, e 0.53, mu_r 0.21 (truth 50,000, 0.5, 0.3); misfit 7.4
# on 2 df (p 0.024), RMS error 17.4 % -> 2.3 %, RMS scaled residual 20.1 -> 1.2. With only
# heap readings a rougher plate nearly explains the data too: tests/test_loop_liggghts.py
# adds the slip angle on the plate, which drops wall friction to 516 and brings the
# misfit to the noise (3.7 on 3 df). At 30,000 J/m3 these small heaps cannot tell
# cohesion from a different friction: the loop then says the declared parameters explain
# the misfit and adds nothing.
name: soil-loop
description: Does the declared soil model fit every heap? The loop finds the missing cohesion.
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.5, rolling_friction: 0.31}   # Section 2.4.1
  soil-soil: {restitution: 0.5, static_friction: 0.5, rolling_friction: 0.3}      # no cohesion declared
parameters:
  soil-soil.restitution: {low: 0.4, high: 0.6}
  soil-soil.static_friction: {low: 0.3, high: 0.8}
  soil-soil.rolling_friction: {low: 0.15, high: 0.6}
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.02, n_particles: 1500}
measurements:
  - {test: funnel, response: height_angle, value: 36.607, std: 1.0, n: 5}
  - {test: funnel, response: particles_on_plate, value: 1301.5, std: 15.0, n: 5, tolerance: 15, target: false}
  - {test: funnel, response: angle_of_repose, value: 35.18, std: 2.0, n: 5, target: false}
  - {test: funnel, response: height_angle, value: 33.469, std: 1.0, n: 5, plate_radius: 0.015, n_particles: 1000, target: false}
  - {test: funnel, response: particles_on_plate, value: 562.72, std: 10.0, n: 5, tolerance: 10, plate_radius: 0.015, n_particles: 1000, target: false}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 2, tolerance: 1.0, refine: 2}
  - {kind: loop, replicates: 3, steps: 4}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 300, jobs: 2}
