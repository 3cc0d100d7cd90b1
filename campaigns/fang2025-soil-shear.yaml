# The study's soil (fang2025-soil.yaml: its heap alone leaves a family) with the readings a
# soil lab adds: a direct shear series (ASTM D3080, 2.5, 5 and 10 kPa) with the sample's bulk
# density in the box at each stress, and the 45-degree drop of a grain on a plate of the
# soil (the study's collision test, Eqs. 13-16), solved jointly with the funnel heap by one
# Box-Behnken.
#
# The contact model is SJKR with `tangential_reduce: false` (LIGGGHTS' own default): the
# Coulomb limit takes the elastic normal force, so friction holds the cohesive load. With
# the tests' default (`on`) the consolidated sample packs as cohesionless grains do (834
# kg/m3 with and without 10,000 J/m3 at one seed) and this campaign's earlier form, on that
# model, stayed a family (README, the shear box as a calibration reading). Off, cohesion
# loosens the sample (bulk density at 2.5 kPa: 828, 809, 779, 753 kg/m3 at 0, 10,000,
# 20,000, 30,000 J/m3, one seed) and steepens the heap. It costs range: from about 30,000
# J/m3 a rough funnel jams, and at 40,000 SJKR with epsd2 loses grains ("Lost atoms"), so
# the search stops at 25,000.
#
# The measurements are SYNTHETIC: simulated here (LIGGGHTS 3.8.0) from a hidden truth the
# calibration does not know, soil-soil mu 0.85, mu_r 0.30 (EDEM), cohesion 20,000 J/m3,
# restitution 0.5, tangential_reduce off: each the mean of 5 seeds (indices 100-104) with
# their spread as std. The seeds: heap 41.6, 40.3, 39.8, 40.4, 41.3 deg; shear strength
# 2.59-2.97 kPa at 2.5 kPa, 4.46-5.66 at 5, 6.89-9.09 at 10 (c 1.3 +- 0.3 kPa, phi
# 33.7 +- 1.8 deg by `dem-calib measure shear`); bulk density 779-792, 812-820 and 858-866
# kg/m3 at 2.5, 5 and 10 kPa. The drop is deterministic (one grain on a mesh plate: every
# seed 0.404); its std, 0.02, is a lab's repeat spread of the recovery coefficient
# (assumed). Restitution is held at the truth's 0.5: the drop's speed ratio answers to it
# too, so a campaign that calibrates it needs the drop's normal restitution as well. The
# shear box is the default 24 mm box (12 grain diameters, about 1,300 grains, 8-14 s a
# run); the soil-steel pair is soil-steel-wall.yaml's answer, written out so that this
# campaign stands alone.
#
# What it gave here (LIGGGHTS 3.8.0, 2 cores; 75 Box-Behnken runs and 20 verification runs,
# in two parts: 18.2 minutes for the heap and shear runs with their first verification and
# report, 3.5 minutes for the drops and the second verification; the heaps take 50 s a run,
# the shear boxes 8-14 s, the drops under 1 s):
# - Every surface is significant (model p 0.0003 or less, shear strengths 0.02): the heap
#   answers to cohesion (F 286) and rolling friction (70); the bulk densities to static
#   friction (F 161-336), cohesion (131-137) and rolling friction (24-37); the drop's speed
#   ratio to rolling friction (F 1,010) and cohesion (202); the shear strengths to static
#   friction (F 29-48) and, at 10 kPa, cohesion (28).
# - Without the drop (the first 76 runs): static friction 0.72-0.96 and cohesion
#   13,000-22,300 J/m3 identified, rolling friction 0.24-0.59 (88 % of its range) not;
#   `dem-calib advise` (120 runs, 32 minutes) named the drop of a grain on the soil itself.
# - With it, 95 % intervals, the truth inside each, all identified: static friction
#   0.74-0.97 (39 % of its range; chosen 0.848), rolling friction 0.26-0.37 (29 %; 0.307),
#   cohesion 16,000-22,700 J/m3 (33 %; 19,200).
# - Verified at the chosen point, 4 seeds each, all met: heap 40.4 +- 1.3 deg for 40.7,
#   shear strength 2.61 / 4.84 / 8.30 kPa for 2.76 / 4.85 / 7.84, bulk density 785.3 /
#   816.7 / 860.3 kg/m3 for 784.6 / 816.7 / 860.9, drop 0.402 for 0.404. (The bulk
#   densities' measured seed sd, 0.3-0.6 %, is tighter than 4 runs' mean resolves, so the
#   tolerance is 1 % of the measured value or the measured std, the larger.)
name: fang2025-soil-shear
description: The study's soil-soil contact from the funnel heap and a direct shear series, solved jointly
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}   # Section 2.3
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                # 65Mn
interactions:
  soil-steel: {restitution: 0.384, static_friction: 0.494, rolling_friction: 0.173}   # soil-steel-wall.yaml
  soil-soil: {restitution: 0.5, static_friction: 0.7, rolling_friction: 0.4, cohesion: 15000}
parameters:
  soil-soil.static_friction: {low: 0.4, high: 1.0}
  soil-soil.rolling_friction: {low: 0.2, high: 0.6}     # EDEM convention
  soil-soil.cohesion: {low: 5000, high: 25000}          # J/m3 (SJKR, tangential_reduce off)
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.03, n_particles: 4000, tangential_reduce: false}
  shear_2p5kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 2500, tangential_reduce: false}
  shear_5kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 5000, tangential_reduce: false}
  shear_10kpa: {template: direct_shear, material: soil, wall: steel, normal_stress: 10000, tangential_reduce: false}
  drop: {template: collision, material: soil, wall: soil, tangential_reduce: false}   # 45-degree plate of soil
measurements:   # the mean of 5 seeds at the hidden truth, their spread as std (see above)
  - {test: funnel, response: height_angle, value: 40.69, std: 0.73, n: 5}
  - {test: shear_2p5kpa, response: shear_strength, value: 2760, std: 178, n: 5}
  - {test: shear_5kpa, response: shear_strength, value: 4848, std: 481, n: 5}
  - {test: shear_10kpa, response: shear_strength, value: 7840, std: 797, n: 5}
  - {test: shear_2p5kpa, response: bulk_density, value: 784.6, std: 4.9, n: 5}
  - {test: shear_5kpa, response: bulk_density, value: 816.7, std: 3.3, n: 5}
  - {test: shear_10kpa, response: bulk_density, value: 860.9, std: 2.9, n: 5}
  - {test: drop, response: speed_ratio, value: 0.404, std: 0.02, n: 5}   # deterministic; std a lab's (assumed)
stages:
  - {kind: box_behnken, centre_points: 3}
  - {kind: verify, replicates: 4, tolerance_percent: 1}   # or the measurement's std, if larger
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 900, jobs: 2}
