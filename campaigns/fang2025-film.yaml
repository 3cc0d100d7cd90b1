# The reference study's film-film calibration (Fang et al. 2025, Section 3.1, Table 1):
# restitution and rolling friction of residual film against the stacking angle of a
# cylinder lift (43 degrees, ten lab heaps), with the film as flakes: flat rigid clumps
# (fix multisphere) of 3 x 3 spheres, 4 mm square, weighing 100 times what 10 um film of
# 915 kg/m3 weighs (0.146 mg; see "The heap" below), not what their spheres would.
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
#   answers to most (21.9 -> 35.6 deg for 0.1 -> 0.7 on 400 flakes), rolling friction
#   much less (26.7 -> 31.8 deg for 0.2 -> 2.0 in LIGGGHTS' convention), so its range is
#   widened toward the steepest heaps the flakes make.
# - The study's film model (its Figure 8b) and cylinder size are not given: the flake
#   size, the 54 mm tube and the 0.05 m/s lift speed are choices. Set lift_speed to the
#   lab's (for these flakes 0.01 m/s gave the same slope).
# - The measured angle is 43.0 deg (Section 3.1: "the average stacking angle from ten
#   measurements was 43"); the same section later calls 43.7 the experiment and 43 the
#   simulation. 43.0 is used, as for the soil, whose measured 43.6 the study later also
#   labels the simulation.
#
# The heap (bench/film_heap.py, RESULTS.md): 2,400 flakes, 100 times the film's mass
# (flake mass_scale: DEM's density scaling; the timestep 2.3e-5 s instead of 2.3e-6), in
# a 54 mm tube (27 mm radius). Measured at the first calibration's point: the slope's seed-to-seed
# scatter is 0.99 degrees (4.2 on 400 flakes), its mean 38.3 (38.5 unscaled on 400), 282 s
# a run with both cores busy. The contact values calibrated here hold for flakes of this
# size and mass scale: use the same in a production deck.
#
# What the flakes cannot do (measured, RESULTS.md): the slope of a heap of rigid flat
# 3 x 3 flakes saturates near 38 degrees. Static friction 1.0 or 1.5, restitution 0.2,
# rolling friction at Table 1's top, a five times slower lift, film-film cohesion (20,000
# J/m3: 37-38 degrees; 30,000-45,000: 37.6-40.8, lumps; 60,000: the column stands), a
# plate and tube twice as rough (film-steel 0.9) and flakes curled by 90 or 150 degrees
# (bend_deg) all stay at 30-41 degrees. The lab's 43 degrees asks for what the flakes lack (crumpled,
# interlocking, clinging film), so this campaign reports the target unreachable, the
# nearest point and its intervals rather than a calibrated film-film contact; the
# validation runs use the study's film-film values (fang2025-validation.yaml).
# What it gave here (LIGGGHTS 3.8.0, 2 cores: 13 + 6 runs, 44 minutes, film-steel from
# out/film-steel-wall): the surface spans 34.7-39.4 degrees over the box, so 43.0 is not
# reachable; rolling friction is the one factor it answers to (+2.4 degrees over Table 1's
# 0.4-0.8, p 0.03; static friction p 0.26, restitution p 0.87; the quadratic model p 0.26
# on 3 residual df). Verified at the best reachable point, the box's corner (e 0.6, mu_r
# 0.8 EDEM, mu 1.0): 36.8 +- 0.96 degrees (n = 6, seeds 35.3-38.1) against 43.0, under the
# surface's 39.4. The heap is quiet (seed sd 0.96, the issue's 1-degree aim); the model
# is what misses. 95 % intervals: rolling friction 0.76-0.80 (pinned at its bound by the
# unreachable target), restitution and static friction unidentified.
# The first version of this campaign (400 flakes, 10 um film) put 43.0 degrees at e 0.58,
# mu_r 0.80 (EDEM), mu 0.89 on a surface that was not significant (model p 0.28) and
# verified 38.2 +- 3.8 (n = 6) there: the seed scatter had made the surface's 43.
name: fang2025-film
description: "Film-film restitution, rolling and static friction by cylinder lift, the film as 2,400 rigid flat flakes (mass x100). Their heap slope saturates near 38 deg whatever their friction, cohesion, curl or the lift speed (bench/film_heap.py, bench/RESULTS.md): the lab's 43 deg is out of their reach, so this reports the nearest point and its intervals, not a film-film contact to use."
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
  lift: {template: cylinder_lift, material: film, wall: steel, cylinder_radius: 0.0272, n_particles: 2400,
         lift_speed: 0.05, flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5, mass_scale: 100}}
measurements:
  - {test: lift, response: angle_of_repose, value: 43.0, n: 10}   # Section 3.1, ten heaps
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 6, tolerance: 1.0}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 1800, jobs: 2}
