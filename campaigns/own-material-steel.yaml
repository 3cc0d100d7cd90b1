# Your own material, step 1 of 2 (README, "Calibrate your own material"): dry quartz sand,
# 1 mm grain radius, against the steel of the plate, from the lab's slip, roll and drop
# readings. The readings are an example's, not a real lab's; the measurement rows are what
# `dem-calib measure slip`, `measure roll` and `measure collision` print for them:
#   slip:      a sand sample slid on a tilting steel plate at 27.9, 28.6, 27.4, 28.3, 28.1 deg;
#   roll:      a grain released 100 mm up a 45-degree steel slope rolled 152, 149, 160 mm
#              on the steel floor;
#   collision: dropped 200 mm onto a 45-degree steel plate, 170 mm (along the plate) above
#              the floor, it landed 20.1, 18.9, 21.4 mm beyond the plate's foot, 0.162,
#              0.160, 0.165 s after the rebound.
# The simulated raw readings (angle, distances) are matched to the measured ones, not the
# lab formulas' coefficients: Eq. 12 reads rolling friction high, and the drop's speed
# ratio is not LIGGGHTS' restitution. The tests are named after their templates, so that
# measure's rows paste as printed. These decks use no random numbers: one centre point, no
# seed replicates. 13 Box-Behnken points x 3 tests, then the verification and its corrective
# steps. Measured here (LIGGGHTS 3.8.0, 2 cores): 42 runs in 66 s, met; restitution 0.431
# (95 % 0.424-0.438), static friction 0.529 (0.520-0.537), rolling friction 0.180
# (0.175-0.186), each identified.
name: own-material-steel
description: Sand-steel restitution, static and rolling friction from the slip, roll and drop readings
materials:                   # SI: kg/m3, -, Pa (youngs_modulus or shear_modulus), m
  sand: {density: 2650, poisson: 0.25, youngs_modulus: 1.0e7, radius: 0.001}   # quartz grains; a reduced modulus
  steel: {density: 7850, poisson: 0.30, youngs_modulus: 2.0e11}                # a wall: no radius
interactions:                # every pair a test touches; fixed values, or where calibration starts
  sand-steel: {restitution: 0.45, static_friction: 0.53, rolling_friction: 0.15}
  sand-sand: {restitution: 0.5, static_friction: 0.5, rolling_friction: 0.1}   # the slip raft's spheres touch
parameters:                  # calibrated, <pair>.<property>: {low, high}
  sand-steel.restitution: {low: 0.35, high: 0.65}
  sand-steel.static_friction: {low: 0.4, high: 0.7}
  sand-steel.rolling_friction: {low: 0.08, high: 0.3}
tests:                       # the lab's geometry (m, degrees); the rest at the test's defaults
  incline_slip: {template: incline_slip, material: sand, wall: steel}
  incline_roll: {template: incline_roll, material: sand, wall: steel, slope_angle_deg: 45, slope_length: 0.100}
  collision: {template: collision, material: sand, wall: steel, drop_height: 0.200, plate_length: 0.170,
              plate_angle_deg: 45}
measurements:                # value, std (of the repeats) and n (how many)
  - {test: incline_slip, response: slip_angle, value: 28.06, std: 0.451, n: 5}
  - {test: incline_roll, response: roll_distance, value: 0.153667, std: 0.00569, n: 3}
  - {test: collision, response: landing_distance, value: 0.0201333, std: 0.00125, n: 3}
stages:
  - {kind: box_behnken, centre_points: 1}                          # 3 factors, 13 points
  - {kind: verify, replicates: 1, tolerance_percent: 3, refine: 2}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 300, jobs: 2}
