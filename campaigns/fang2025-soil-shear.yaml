# The study's soil (fang2025-soil.yaml: its heap alone leaves a family) with the readings a
# soil lab adds: a direct shear series (ASTM D3080, 2.5, 5 and 10 kPa) and the sample's bulk
# density in the box, solved jointly with the funnel heap by one Box-Behnken.
#
# The measurements are SYNTHETIC: simulated here (LIGGGHTS 3.8.0) from a hidden truth the
# calibration does not know, soil-soil mu 0.85, mu_r 0.30 (EDEM), cohesion 38,000 J/m3,
# restitution 0.5: each the mean of 5 seeds (indices 100-104) with their spread as std.
# The seeds: heap 41.9, 40.9, 39.1, 40.0, 40.7 deg; shear strength 2.36-2.83 kPa at 2.5 kPa,
# 4.19-5.04 at 5, 6.87-8.52 at 10 (c 1.1 +- 0.3 kPa, phi 33.1 +- 2.1 deg by `dem-calib
# measure shear`); bulk density 839-858 kg/m3. The shear box is the default 24 mm box (12
# grain diameters, about 1,300 grains, 12-18 s a run); the soil-steel pair is
# soil-steel-wall.yaml's answer, written out so that this campaign stands alone.
#
# What it gave here (LIGGGHTS 3.8.0, 2 cores; 60 Box-Behnken runs and 16 verification runs,
# 19.4 minutes):
# - The heap answers to cohesion (F 158), rolling friction (69) and static friction (7.2,
#   p 0.04); the box's bulk density to static friction (F 314), rolling friction (46) and
#   cohesion (34): both fit (model p 0.0009 and 0.0003).
# - The shear strength does not: model p 0.05 at 2.5 kPa (static and rolling friction, p
#   0.03 and 0.02), 0.34 at 5 kPa, 0.25 at 10 kPa, cohesion p 0.21-0.47 at every stress.
#   Its seed sd, 8-10 % (244-600 Pa in the truth's five seeds), is as large as what the
#   contact parameters do to it over these ranges. And SJKR cohesion adds no shear strength
#   under compression: LIGGGHTS' tangential model takes the contact's net normal force,
#   which under a load is the load whatever the cohesion (README, the direct_shear test).
# - 95 % intervals, the truth inside each, none identified: static friction 0.61-0.98 (61 %
#   of its range), rolling friction 0.21-0.58 (92 %), cohesion 16,100-48,900 J/m3 (82 %).
#   The chosen point sits on two bounds (mu_r 0.20, cohesion 49,800): a family, as the heap
#   alone gave (fang2025-soil: 94, 94 and 73 % of its ranges).
# - Verified at it: heap 40.1 +- 1.1 deg for 40.5 (met), shear 2.25 / 4.29 / 7.41 kPa for
#   2.56 / 4.57 / 7.53 (the first missed), bulk density 855.7 +- 3.3 for 847.8 (missed).
# So a 12-diameter shear box does not pin this soil: what would is a shear reading with a
# quarter of this noise per core-second (a larger box, every stress on one prepared
# sample), and a reading of cohesion that SJKR gives, a tensile one (the unconfined column
# stands only above about 100,000 J/m3: soil-strength.yaml).
name: fang2025-soil-shear
description: The study's soil-soil contact from the funnel heap and a direct shear series, solved jointly
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}   # Section 2.3
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                # 65Mn
interactions:
  soil-steel: {restitution: 0.384, static_friction: 0.494, rolling_friction: 0.173}   # soil-steel-wall.yaml
  soil-soil: {restitution: 0.5, static_friction: 0.7, rolling_friction: 0.4, cohesion: 30000}
parameters:
  soil-soil.static_friction: {low: 0.4, high: 1.0}
  soil-soil.rolling_friction: {low: 0.2, high: 0.6}     # EDEM convention
  soil-soil.cohesion: {low: 10000, high: 50000}         # J/m3 (SJKR)
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.03, n_particles: 4000}
  shear_2p5kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 2500}
  shear_5kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 5000}
  shear_10kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 10000}
measurements:   # the mean of 5 seeds at the hidden truth, their spread as std (see above)
  - {test: funnel, response: height_angle, value: 40.5, std: 1.0, n: 5}
  - {test: shear_2p5kpa, response: shear_strength, value: 2563, std: 244, n: 5}
  - {test: shear_5kpa, response: shear_strength, value: 4570, std: 423, n: 5}
  - {test: shear_10kpa, response: shear_strength, value: 7534, std: 600, n: 5}
  - {test: shear_5kpa, response: bulk_density, value: 847.8, std: 7.1, n: 5}
stages:
  - {kind: box_behnken, centre_points: 3}
  - {kind: verify, replicates: 4}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 900, jobs: 2}
