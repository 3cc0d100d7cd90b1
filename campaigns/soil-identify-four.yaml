# Four parameters, three measurements: soil-identify-joint.yaml with the soil-steel static
# friction calibrated too (the heap's base, the drum's and the silo's walls are steel). The
# measurements are the same SYNTHETIC readings, simulated from the hidden truth soil-soil
# mu 0.5, mu_r 0.2 (LIGGGHTS), e 0.5 with soil-steel mu 0.5, the value held in
# soil-identify-joint.yaml: so the truth lies inside these ranges too.
#
# bench/run_count.py calibrates it by a Box-Behnken (25 points, 3 tests each, then
# verification) and by a sequential stage (campaigns/soil-identify-four-sequential.yaml),
# each with three seed sets.
name: soil-identify-four
description: Four parameters (soil-soil e, mu, mu_r and soil-steel mu) from the heap, the drum and the bulk density.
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
  soil-steel.static_friction: {low: 0.3, high: 0.7}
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
