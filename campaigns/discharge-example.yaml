# Silo discharge of the reference study's soil from a flat-bottomed steel silo: the mass
# flow rate through a 16 mm orifice and the poured bulk density, to try on its own:
#   dem-calib simulate campaigns/discharge-example.yaml --test discharge --out out/discharge
#   dem-calib simulate campaigns/discharge-example.yaml --test discharge \
#       --set orifice_diameter=0.012 --set soil-soil.static_friction=0.3 --out out/discharge-12
# The contacts are the study's (rolling friction in EDEM's convention: soil-soil runs
# doubled in LIGGGHTS). One run is one orifice: a measurement row's `orifice_diameter`
# column sets it. No stage runs here.
name: discharge-example
description: The reference soil draining from a 40 mm flat-bottomed steel silo
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22}
tests:
  discharge: {template: discharge, material: soil, wall: steel, silo_radius: 0.02, orifice_diameter: 0.016,
              n_particles: 3000}
measurements: []
parameters: {}
stages: []
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 600, jobs: 1}
