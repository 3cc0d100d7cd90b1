# A rotating drum (dynamic angle of repose) with the reference soil against 65Mn steel, to
# try the drum test on its own:
#   dem-calib simulate campaigns/drum-example.yaml --test drum --out out/drum
#   dem-calib simulate campaigns/drum-example.yaml --test drum_walled --out out/drum-walled
# A 40 mm drum, 8 mm long, 35 % full (1,680 grains of 1 mm) at 15 rpm (Froude number
# 1.0e-2, the rolling regime). Rolling friction in LIGGGHTS' convention. No stage
# runs here.
name: drum-example
description: The reference soil rolling in a slowly turning steel drum, periodic or with end caps
rolling_friction_convention: liggghts
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.44}
tests:
  drum: {template: drum, material: soil, wall: steel}
  drum_walled: {template: drum, material: soil, wall: steel, ends: walled}
measurements: []
parameters: {}
stages: []
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 1}
