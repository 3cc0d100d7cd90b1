# The reference soil in a direct shear box (ASTM D3080) at three normal stresses: the
# readings that pin cohesion and friction of a moist soil, which a heap alone leaves as a
# family (fang2025-soil.yaml). A 24 mm steel box (12 grain diameters) holding a 16 mm
# sample of 1 mm-radius grains (about 1,300), sheared 15 % of its width at the quasi-static
# speed (inertial number 1e-3); about 15-25 s a run on one core here.
#
# `dem-calib run campaigns/shear-example.yaml` runs the three tests at the soil-soil values
# below; `dem-calib measure shear --normal-stress S --shear-stress T ...` turns a lab's rows
# into Mohr-Coulomb c and phi and into the measurement rows such a campaign calibrates on.
name: shear-example
description: The reference soil in a 24 mm steel direct shear box at 2.5, 5 and 10 kPa
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.38, static_friction: 0.49, rolling_friction: 0.17}
  soil-soil: {restitution: 0.5, static_friction: 0.5, rolling_friction: 0.15}
tests:
  shear_2p5kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 2500}
  shear_5kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 5000}
  shear_10kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 10000}
measurements: []
parameters: {}
stages: []
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 2}
