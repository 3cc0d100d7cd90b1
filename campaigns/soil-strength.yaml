# The reference soil's strength tests, the readings a soil lab takes of a moist soil whose
# heap alone leaves a family (fang2025-soil.yaml): a direct shear box (ASTM D3080) at three
# normal stresses and an unconfined compression (ASTM D2166). The shear box is 24 mm wide
# (12 grain diameters) with frictionless walls, holding a 16 mm sample of 1 mm-radius grains
# (about 1,300) sheared 20 % of its width at the quasi-static speed (inertial number 1e-3);
# 10-18 s a run on one core here. At soil-soil mu 0.5 it read 2.1, 3.8 and 7.2 kPa (phi 34
# degrees, c 0.4 kPa); SJKR cohesion up to 80,000 J/m3 added no intercept (README).
#
# The unconfined compression (ucs) is a 16 mm column 32 mm high (about 890 grains) compacted
# at 10 kPa; at the soil-soil values below (no cohesion) it falls when its mould goes, and
# that run is recorded as failed, column_collapsed: a reading in itself (README).
#
# `dem-calib run campaigns/soil-strength.yaml` runs the four tests at the soil-soil values
# below; `dem-calib measure shear --normal-stress S --shear-stress T ...` turns a lab's rows
# into Mohr-Coulomb c and phi and into the measurement rows such a campaign calibrates on.
name: soil-strength
description: The reference soil in a 24 mm direct shear box at 2.5, 5 and 10 kPa and in unconfined compression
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
  ucs: {template: uniaxial_compression, material: soil, wall: steel}
measurements: []
parameters: {}
stages: []
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 2}
