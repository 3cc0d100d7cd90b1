# The reference study's film-film calibration (Fang et al. 2025, Section 3.1, Table 1):
# film-film restitution and static friction against the stacking angle of a cylinder lift
# (43 degrees, ten lab heaps), with the film as flexible flakes: sheets of 3 x 3 spheres of
# 0.7 mm held by springs (flake flexible: true), 4.2 mm square, weighing 100 times what
# 10 um film of 915 kg/m3 weighs (see "The heap" below).
#
# Why sheets and not rigid flakes (measured on LIGGGHTS 3.8.0, bench/film_heap.py,
# RESULTS.md): the slope of a heap of rigid flat or curled flakes saturates near 38
# degrees whatever their friction, restitution, rolling friction, cohesion, curl, count or
# the lift speed, so the lab's 43 was out of their reach (the last rigid campaign: 13 + 6
# runs, 44 minutes, verified at the box's corner at 36.8 +- 0.96 against 43.0). Sheets
# that bend interlock: 1,200 of them heap at 20.3, 32.0 and 44.2 degrees (two seeds each)
# at film-film static friction 0.15, 0.30 and 0.52.
#
# What differs from the study, and why:
# - Rolling friction is not calibrated: a sheet's spheres do not spin (a film element
#   slides, it does not roll on its beads), so rolling friction has no effect on sheets.
#   The study's Table 1 screened film-film restitution and rolling friction and fixed
#   static friction at its measured 0.52 (slip angle 27.5 deg); here static friction is
#   the factor the heap answers to, with restitution beside it.
# - The study's film model (its Figure 8b) and cylinder size are not given: the sheet
#   size, the 43 mm tube and the 0.05 m/s lift speed are choices. Set lift_speed to the
#   lab's.
# - The measured angle is 43.0 deg (Section 3.1: "the average stacking angle from ten
#   measurements was 43"); the same section later calls 43.7 the experiment and 43 the
#   simulation. 43.0 is used, as for the soil.
#
# The heap: 1,200 sheets, 100 times the film's mass (flake mass_scale: DEM's density
# scaling; the timestep 2.4e-5 s instead of 2.4e-6), in a 43 mm tube; about 115 s a run
# with both cores busy. The contact values calibrated here hold for sheets of this size and
# mass scale: use the same in a production deck.
#
# What it gave here (LIGGGHTS 3.8.0, 2 cores, film-steel from out/film-steel-wall on
# sheets): 12 runs in 18 minutes (a 4-run Latin hypercube, then replicates at the point
# most likely to verify; verify reused the last 6). Verified at film-film restitution
# 0.46, static friction 0.459: 43.0 +- 1.8 degrees (n = 6, seeds 39.3-44.1: one heap
# 4 degrees under the other five, within 1.2 of each other) against 43.0; the surrogate's
# seed noise sd 1.5 degrees, the heap over the box 37-48. ANOVA of a linear model on the
# 12 runs (the fit summary's choice): model p 0.003, static friction p 0.005, restitution
# p 0.14, lack of fit p 0.58. 95 % intervals: static friction 0.357-0.622, restitution
# 0.21-0.59, neither identified by one heap angle over these runs (the heap barely rises
# from mu 0.50 to 0.58 at low restitution; measure a 45-degree plate collision of film on
# film to pin restitution). The run before (film-steel on rigid flakes) verified at
# 43.2 +- 0.8 with static friction 0.456-0.519: the seed noise, not the model, moves it.
# Six more seeds at this point (bench/film_heap.py): 42.6 +- 0.92 with 1,200 sheets, 43.0
# +- 0.84 with 2,400 (280 s a run), whose height angle scatters only 0.22.
name: fang2025-film
description: "Film-film restitution and static friction by cylinder lift, the film as 1,200 flexible sheets of 3 x 3 spheres (mass x100), by a sequential design on Gaussian-process surrogates"
rolling_friction_convention: edem
materials:
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}   # Section 2.3; radius: the flakes' spheres
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                 # 65Mn: the plate and the tube
interactions:
  film-steel: {calibration: ../out/film-steel-wall/calibration.json}   # film-steel-wall.yaml (2.4.3), run first
  film-film: {restitution: 0.4, static_friction: 0.52, rolling_friction: 0.57}   # Section 3.1 (rolling: EDEM)
parameters:
  film-film.restitution: {low: 0.2, high: 0.6}        # Table 1
  film-film.static_friction: {low: 0.3, high: 0.7}    # about the measured 0.52 (see above)
tests:
  lift: {template: cylinder_lift, material: film, wall: steel, cylinder_radius: 0.0216, n_particles: 1200,
         lift_speed: 0.05, flake: {side: 0.0042, spheres_per_side: 3, thickness: 1.0e-5, mass_scale: 100, flexible: true}}
measurements:
  - {test: lift, response: angle_of_repose, value: 43.0, n: 10}   # Section 3.1, ten heaps
stages:
  - {kind: sequential, replicates: 6, tolerance: 1.0, budget: 24}
  - {kind: verify, replicates: 6, tolerance: 1.0}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 1800, jobs: 2}
