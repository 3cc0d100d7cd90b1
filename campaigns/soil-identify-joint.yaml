# Identification on the study's soil: which soil-soil parameters does one heap pin, and
# which measurement pins the rest?
#
# The measurements are SYNTHETIC: simulated here (LIGGGHTS 3.8.0) from a hidden truth the
# calibration does not know, soil-soil mu 0.5, mu_r 0.2 (LIGGGHTS convention), e 0.5:
# the mean of 3 seeds for each reading, with the std of a mean of 5 lab readings.
#
# soil-identify.yaml with the advisor's lab-measurable candidates measured too: the
# drum's dynamic angle and the poured bulk density of the discharge test's bed (truth
# 906.3, 905.9 and 919.5 kg/m3 for seeds 0-2), solved jointly with the heap.
# What it gave here (LIGGGHTS 3.8.0, 2 cores: 39 + 9 runs, 5 minutes with the heap's and
# the drum's design runs reused from the two-measurement run): the 95 % intervals contain
# the truth; rolling friction identified, 0.15-0.30 (heap alone 0.18-0.39, heap and drum
# 0.16-0.33), static friction still not, 0.33-0.83 (0.31-0.89, 0.31-0.86), restitution
# 0.30-0.67. Verified: heap 22.26 +- 0.84 for 22.08, drum 36.35 +- 0.79 for 36.66, bulk
# density 919.9 +- 3.6 for 910.6 (+1.0 %, missed: the surface's 911.2 was off). The
# heap and the drum answer to rolling friction (sums of squares 45 and 296 against 1.0
# and 26 for static friction), the bulk density to all three (restitution 1,280, static
# 5,100, rolling 5,170 (kg/m3)^2): with rolling friction pinned, static friction stays a
# family with restitution. A direct restitution measurement (soil on soil) or a test in
# which sliding dominates is what would pin it. The advisor predicted about this
# (0.58 -> 0.41 for static friction with the bulk density).
name: soil-identify-joint
description: The heap, the drum and the bulk density the advisor named, solved jointly.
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
  - {test: drum, response: dynamic_angle, value: 36.66, std: 1.0, n: 5}
  - {test: discharge, response: bulk_density, value: 910.6, std: 8.0, n: 5, tolerance: 8.0}   # seeds 906.3, 905.9, 919.5
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 3, tolerance: 1.0}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 2}
