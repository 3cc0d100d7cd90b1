# Your own material, step 2 of 2 (README, "Calibrate your own material"): dry quartz sand,
# 1 mm grain radius, grain on grain, from the heap it forms on a steel plate. The sand-steel
# contact comes from step 1's calibration (campaigns/own-material-steel.yaml, run into
# out/own-material-steel first); the reading is an example's, not a real lab's: five heaps
# poured through a funnel onto a 60 mm steel disc read a fixed-base cone angle atan(H / R98)
# of 33.0 +- 0.8 degrees.
# One heap angle cannot pin two frictions: the answer is a family of (static, rolling)
# friction pairs, which calibration.json reports as not identified. The advise stage then
# simulates the candidates listed (measurements this lab can take: the slip of a sand
# sample on a plate of glued sand grains, and the heap on a 90 mm disc) along that family
# and ranks them by how much they would narrow it.
# Runs: 11 heaps (face-centred central composite, 3 centre points), 4 verification heaps, then
# the advisor's 2 candidates at 4 members of the family x 2 seeds (8 heaps, 8 slips of about a
# second): 23 heaps of 4,000 grains. Measured here (LIGGGHTS 3.8.0, 2 cores): 31 runs in
# 16.5 minutes; verified 32.0 +- 0.3 deg (n = 4), met; static friction 0.677 (95 %
# 0.483-0.891, not identified), rolling friction 0.414 (0.338-0.495); the advisor names the
# slip on sand grains first (52 times its seed noise along the family; static friction's
# interval 0.407 -> 0.013 wide).
name: own-material-example
description: Sand-sand static and rolling friction from the heap on a steel plate, and what to measure next
rolling_friction_convention: liggghts   # the default; edem doubles particle-particle rolling friction
materials:                   # the same as step 1's (a different material is warned)
  sand: {density: 2650, poisson: 0.25, youngs_modulus: 1.0e7, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, youngs_modulus: 2.0e11}
interactions:
  sand-steel: {calibration: ../out/own-material-steel/calibration.json}   # relative to this file
  sand-sand: {restitution: 0.5, static_friction: 0.6, rolling_friction: 0.2}
parameters:
  sand-sand.static_friction: {low: 0.3, high: 0.9}
  sand-sand.rolling_friction: {low: 0.05, high: 0.5}
tests:
  heap: {template: funnel, material: sand, wall: steel, plate_radius: 0.03, n_particles: 4000}
measurements:
  - {test: heap, response: height_angle, value: 33.0, std: 0.8, n: 5}
stages:
  - {kind: central_composite, centre_points: 3}
  - {kind: verify, replicates: 4, tolerance: 1.0}
  - {kind: advise, candidates: [{test: incline_slip, wall: sand}, {test: heap, conditions: {plate_radius: 0.045}}]}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 900, jobs: 2}
