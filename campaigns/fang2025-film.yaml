# The reference study's film-film calibration (Fang et al. 2025, Section 3.1, Table 1):
# restitution and rolling friction of residual film against the stacking angle of a
# cylinder lift (43 degrees, ten lab heaps), with the film as flakes: flat rigid clumps
# (fix multisphere) of 3 x 3 spheres, 4 mm square, weighing what 10 um film of 915 kg/m3
# weighs (0.146 mg), not what their spheres would.
#
# Conventions: rolling friction is given in EDEM's convention, as the study reports it
# (rolling_friction_convention: edem); dem-calib doubles particle-particle values for
# LIGGGHTS (R* = R/2 for two equal spheres) and keeps particle-wall ones. So the film-film
# 0.57 and Table 1's 0.4-0.8 are EDEM numbers that run as 1.14 and 0.8-1.6 in LIGGGHTS;
# film-steel 0.40 runs as 0.40. Caveat for clumps: EDEM's lever arm is the distance from
# the contact to the clump's centre of mass, LIGGGHTS' the spheres' R*, so for flakes the
# factor 2 is the sphere-level reading of an EDEM number, not an exact equivalence.
#
# What differs from the study, and why (measured on LIGGGHTS 3.8.0 here):
# - A Box-Behnken design needs three factors: film-film static friction is the third.
#   The study fixed it at 0.52 (slip angle 27.5 deg); on flakes it is the factor the heap
#   answers to most (21.9 -> 35.6 deg for 0.1 -> 0.7), rolling friction much less
#   (26.7 -> 31.8 deg for 0.2 -> 2.0 in LIGGGHTS' convention), so its range is widened to
#   where LIGGGHTS flakes can reach 43 degrees.
# - The study's film model (its Figure 8b) and cylinder size are not given: the flake
#   size, the 30 mm tube and the 0.05 m/s lift speed are choices. Set lift_speed to the
#   lab's: slower lifts give steeper heaps (DESIGN section 6).
# - The measured angle is 43.0 deg (Section 3.1: "the average stacking angle from ten
#   measurements was 43"); the same section later calls 43.7 the experiment and 43 the
#   simulation. 43.0 is used, as for the soil, whose measured 43.6 the study later also
#   labels the simulation.
#
# Cost: light flakes need a short timestep (0.3 of the Rayleigh time at the film's mass,
# 2.3e-6 s): one lift of 400 flakes (3,600 spheres, about 1.05 s simulated) took 224-231 s
# with both cores busy, so the 21 runs below take about 45 minutes on 2 cores (27 runs,
# about 55 minutes, if verify's corrective step runs). The centre point gave 42.7 deg
# (sector spread 6.6, atan(H/R98) 36.2); seed-to-seed scatter of the slope on smaller flake
# heaps was about 3 deg: add replicates to the Box-Behnken stage if the surface is noisy.
# Run here in full (27 runs, 51 minutes on 2 cores): the Box-Behnken put 43.0 deg at
# e 0.58, mu_r 0.80 (EDEM), mu 0.89, but verification gave 38.2 +- 3.8 deg (n=6) and the
# surface was not significant (model p 0.28, predicted R2 -0.77): on 400-flake heaps the
# seed scatter outweighs the factors' effects. Add `replicates: 2` to the Box-Behnken
# stage, more flakes, or calibrate to height_angle.
name: fang2025-film
description: Film-film restitution and rolling friction by cylinder lift (film as flakes)
rolling_friction_convention: edem
materials:
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}   # Section 2.3; radius: the flakes' spheres
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                 # 65Mn: the plate and the tube
interactions:
  film-steel: {calibration: ../out/film-steel-wall/calibration.json}   # film-steel-wall.yaml (2.4.3), run first
  film-film: {restitution: 0.4, static_friction: 0.52, rolling_friction: 0.57}   # Section 3.1 (rolling: EDEM)
parameters:
  film-film.restitution: {low: 0.2, high: 0.6}        # Table 1
  film-film.rolling_friction: {low: 0.4, high: 0.8}   # Table 1, EDEM convention (LIGGGHTS 0.8-1.6)
  film-film.static_friction: {low: 0.5, high: 1.0}    # widened from the measured 0.52 (see above)
tests:
  lift: {template: cylinder_lift, material: film, wall: steel, cylinder_radius: 0.015, n_particles: 400,
         lift_speed: 0.05, flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
measurements:
  - {test: lift, response: angle_of_repose, value: 43.0, n: 10}   # Section 3.1, ten heaps
stages:
  - {kind: box_behnken, centre_points: 3}
  - {kind: verify, replicates: 6, tolerance: 1.0, refine: 1}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 1800, jobs: 2}
