# The reference study's residual film-65Mn steel contact (Fang et al. 2025, Section 2.4.3)
# from the lab's raw readings, with the film as what it is in each test:
#   slip:      the film slid at 24 degrees (Eq. 11 gives 0.45): a flat piece on the tilting
#              plate, here a flexible flake (a sheet of 3 x 3 touching 0.7 mm spheres on
#              springs, 4.2 mm square, weighing what 10 um film weighs; benchtests.flake);
#   collision: films of "different morphologies" dropped from H1 = 150 mm onto a 45-degree
#              plate, S2 = 140 mm along the plate above the floor, landed S1 = 30 mm beyond
#              the plate's foot after t = 0.16 s: the sheet, falling parallel to the plate;
#   roll:      "five different forms" of film released L = 140 mm up a 45-degree slope
#              (H = 100 mm) went S = 150 mm on the flat (Eq. 12 gives 0.40): a crumpled
#              piece, a ball of the film's spheres.
# Why these shapes. A flat piece cannot go 150 mm: a Coulomb slider at the slip's friction
# goes at most L (sin / mu - cos) = 124 mm from there with no loss where the slope meets
# the floor, and a sheet or a rigid flake loses most of its speed there (20 and 25 mm
# simulated); the distance is a rolling piece's. A rolling ball's deceleration on the flat,
# 5/7 mu_r g, depends on neither its size nor its mass (Coulomb and epsd2 contacts), so a
# ball of the film's spheres stands for a crumpled piece. A sheet's spheres carry their own
# mass, so LIGGGHTS damps each contact with it and the sheet's normal rebound is the deck's
# coefficientRestitution (a rigid clump's is far below it: tests/test_wall_flakes_liggghts.py);
# its spheres do not spin, so rolling friction acts on the ball only.
# What the study's method gets wrong: Eq. 12 books the ball's loss where the slope meets
# the floor as rolling friction (the calibrated ball rolls S = 150 mm at a smaller
# coefficient than Eq. 12's 0.40); its "collision recovery coefficient" 0.5 is the speed
# ratio, not the normal restitution (0.57 from S1 and t by the same equations).
# t2 is only checked: S1 and t together ask a down-slope rebound ratio of 0.37
# (dem-calib measure collision: normal restitution 0.57, speed ratio 0.48), which a flat
# sheet gives at friction 0.36, not at the slip's 0.44 (measured; a kinetic friction in
# the impact below the static one, or the study's mix of forms: LIGGGHTS has one
# coefficient). Solving t2 too makes a compromise that misses the slip and t2 by 6-8 %.
# The tilt runs at 10 deg/s (a sheet needs a 1.5e-6 s timestep: 5 s a slip run).
name: film-steel-wall
description: Film-steel restitution, static and rolling friction from the slip, collision and roll tests
materials:
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}   # Section 2.3; the flake's spheres
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                  # 65Mn
interactions:
  film-steel: {restitution: 0.50, static_friction: 0.45, rolling_friction: 0.40}  # the study's values
  film-film: {restitution: 0.40, static_friction: 0.52, rolling_friction: 0.57}   # unused by these tests
parameters:
  film-steel.restitution: {low: 0.4, high: 0.8}
  film-steel.static_friction: {low: 0.35, high: 0.55}
  film-steel.rolling_friction: {low: 0.1, high: 0.4}
tests:
  slip: {template: incline_slip, material: film, wall: steel, tilt_rate_deg_s: 10,
         flake: {side: 0.0042, spheres_per_side: 3, thickness: 1.0e-5, flexible: true}}
  collision: {template: collision, material: film, wall: steel, drop_height: 0.150, plate_length: 0.140,
              plate_angle_deg: 45, flake: {side: 0.0042, spheres_per_side: 3, thickness: 1.0e-5, flexible: true}}
  roll: {template: incline_roll, material: film, wall: steel, slope_length: 0.140}   # a crumpled piece: a ball
measurements:                # solved jointly, each weighed by 1 % of its value (no std given)
  - {test: slip, response: slip_angle, value: 24.0}
  - {test: collision, response: landing_distance, value: 0.030}
  - {test: collision, response: flight_time, value: 0.16, target: false}
  - {test: roll, response: roll_distance, value: 0.150}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 1, tolerance_percent: 3, refine: 2}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 300, jobs: 1}
