# soil-identify.yaml with a measurement the advisor ranks among its first: the slip angle
# of a raft of soil grains on a plate of the same soil (its grains glued to the plate),
# which reads the soil-soil static friction directly, solved jointly with the heap.
#
# The measurements are SYNTHETIC, from soil-identify's hidden truth (soil-soil mu 0.5,
# mu_r 0.2 LIGGGHTS, e 0.5): the heap as there; the slip simulated at the truth, 26.76 deg
# (the raft's deck is deterministic), with the std of a mean of five lab slips.
#
# What it gave here (LIGGGHTS 3.8.0, 2 cores: 19 new runs, 73 s, run into soil-identify's
# folder, whose heap runs and advice it reuses): both readings verified (heap 22.5 +- 1.0
# for 22.08, slip 26.76 for 26.76); 95 % intervals static friction 0.491-0.509 (heap alone
# 0.316-0.887), identified, 0.0185 wide where soil-identify's advisor predicted 0.0163
# (calibration.json advice_check: as predicted); rolling friction 0.150-0.423 (heap alone
# 0.108-0.437) and restitution 0.311-0.689, still not identified (the drop on the same
# plate reads restitution). The truth lies inside each. The chosen point is one member of
# what is left of the family, not the truth: read the intervals.
name: soil-identify-slip
description: The heap and the slip on the soil's own grains, solved jointly, pin the static friction.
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
  slip: {template: incline_slip, material: soil, wall: soil}     # a plate of the soil's own grains
measurements:
  - {test: lift, response: height_angle, value: 22.08, std: 1.0, n: 5}
  - {test: slip, response: slip_angle, value: 26.76, std: 0.5, n: 5}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 3, tolerance: 1.0}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 2}
