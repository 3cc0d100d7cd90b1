# The reference study's residual film-65Mn steel contact (Fang et al. 2025, Section 2.4.3)
# from the lab's raw readings, with the film as what it is on steel: a flake, a flat rigid
# clump (fix multisphere) of 3 x 3 spheres 4 mm square weighing what 10 um film weighs
# (as in fang2025-film.yaml), not a sphere:
#   slip:      the film slid at 24 degrees (Eq. 11 gives 0.45): the flake lies flat on the
#              tilting plate (incline_slip with `flake`);
#   collision: dropped from H1 = 150 mm onto a 45-degree plate, S2 = 140 mm along the plate
#              above the floor, the piece landed S1 = 30 mm beyond the plate's foot after
#              t = 0.16 s (collision with `flake`: it falls parallel to the plate);
#   roll:      released L = 140 mm up a 45-degree slope (H = 100 mm), the piece went
#              S = 150 mm on the flat (Eq. 12 gives 0.40).
# What the readings can pin: the slip pins static friction, S1 the restitution. Rolling
# friction is a third factor only because Box-Behnken needs three; a flake slides, it does
# not roll, so no reading sees it (reported unidentified).
# The roll/slide reading is checked (target: false), not solved for: `roll` (incline_roll
# with the flake) lays the flake on the slope and lets it slide; the verification runs it
# at the calibrated point. Sliding from L = 140 mm at 45 degrees with no loss at the
# slope's foot goes S = L (sin - mu cos) / mu = 124 mm at tan 24 = 0.45; S = 150 mm needs
# mu = H / (L cos + S) = 0.40 (Eq. 12 is exactly this lossless slide) and any loss at the
# foot asks less. LIGGGHTS has one friction coefficient, so the 24-degree slip and
# S = 150 mm cannot both hold; the study's 0.40 is a sliding (kinetic) friction below its
# static 0.45. Simulated at the calibrated point the flake goes S = 25 mm (-83 %): a rigid
# flake loses most of its speed where its leading edge meets the floor (it hops), which a
# real film, bending over the foot, does not (tests/test_wall_flakes_liggghts.py: 24.5 and
# 6.4 mm at mu 0.35 and 0.50, against 184 and 99 mm lossless).
# The collision: LIGGGHTS damps each sphere's contact with the whole clump's mass, so a
# flake landing flat on its 9 spheres rebounds far below the deck's coefficientRestitution
# (0.10 at 0.5, 0.77 at 0.9): the deck value here is a model parameter, not the film's
# restitution. S1 and t2 together ask a down-slope rebound ratio of 0.37 (dem-calib measure
# collision: normal restitution 0.57, speed ratio 0.48); t2 is only checked.
# The tilt runs at 10 deg/s (flakes need a 1.5e-6 s timestep: 4 s a slip run).
# Run here (31 runs: 26 Box-Behnken, 2 verify, 2 after one corrective step, the slide; 85 s
# on one core): film-steel static friction 0.440 (tan 24 = 0.445), deck restitution 0.83 (the
# flake's own normal restitution 0.61, speed ratio 0.46, down-slope ratio 0.22), rolling
# friction unidentified (0.49, the point nearest the centre). Verified: slip 23.69 deg
# (-1.3 %), S1 29.8 mm (-0.7 %); t2 0.180 s against 0.16 (+12.8 %): the flake keeps less
# of its down-slope speed (0.22) than the readings ask (0.37) and flies longer. `met` is
# false on t2 and S. Not reached: S = 150 mm (out of reach of one friction coefficient and
# of a rigid flake, above).
name: film-steel-wall
description: Film-steel restitution and static friction from the slip and collision tests, film as flakes
materials:
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}   # Section 2.3; the flake's spheres
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                  # 65Mn
interactions:
  film-steel: {restitution: 0.50, static_friction: 0.45, rolling_friction: 0.40}  # the study's values
  film-film: {restitution: 0.40, static_friction: 0.52, rolling_friction: 0.57}   # unused by these tests
parameters:
  film-steel.restitution: {low: 0.6, high: 0.95}
  film-steel.static_friction: {low: 0.35, high: 0.55}
  film-steel.rolling_friction: {low: 0.2, high: 0.6}
tests:
  slip: {template: incline_slip, material: film, wall: steel, tilt_rate_deg_s: 10,
         flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
  collision: {template: collision, material: film, wall: steel, drop_height: 0.150, plate_length: 0.140,
              plate_angle_deg: 45, flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
  roll: {template: incline_roll, material: film, wall: steel, slope_length: 0.140,
         flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
measurements:                # solved jointly, each weighed by 1 % of its value (no std given)
  - {test: slip, response: slip_angle, value: 24.0}
  - {test: collision, response: landing_distance, value: 0.030}
  - {test: collision, response: flight_time, value: 0.16, target: false}
  - {test: roll, response: roll_distance, value: 0.150, target: false}   # S on the flat, checked
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 1, tolerance_percent: 3, refine: 2}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 300, jobs: 1}
