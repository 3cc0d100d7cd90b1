# The study's soil at two moisture contents (`levels`): soil-soil cohesion (SJKR) calibrated
# on the funnel heap at each, the contact friction held at fang2025-soil.yaml's answer (mu
# 0.875, EDEM mu_r 0.523), by the sequential design; the levels share one run store, so the
# second starts from the first's runs.
#
# The measurements are SYNTHETIC: simulated here (LIGGGHTS 3.8.0) from a hidden truth,
# cohesion 15,000 J/m3 at 5 % and 37,300 J/m3 at 9 % (fang2025-soil's answer): each the
# mean of 3 seeds (indices 100-102) with their spread as std (38.4 +- 0.55 and
# 42.7 +- 0.80 deg).
#
# What it gave here (LIGGGHTS 3.8.0, 2 cores, about 12 minutes, 20 LIGGGHTS runs):
# - m5: 6 runs (3 of them the verification's replicates), cohesion 20,000 J/m3, 95 %
#   interval 10,400-26,300 (35 % of the range, the truth inside), verified 38.8 +- 0.5 deg.
# - m9: started from m5's 6 runs and made 14 new ones: 2 exploring, 11 replicates at the
#   four points it moved through (41,200, 33,200, 35,500 and 36,500 J/m3; its budget of 12
#   spent) and 1 verification run: 36,500 J/m3, 32,600-41,600 (20 %, the truth inside),
#   verified 42.5 +- 0.2 deg. Warm starting did not save runs here: m5's runs lie around
#   its own answer (one near m9's), and the sequential stage replicates each point it
#   tries.
# levels.csv and levels.pdf give cohesion against moisture.
name: soil-moisture
description: The study's soil-soil cohesion at two moisture contents, from the funnel heap at each
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}   # Section 2.3
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                # 65Mn
interactions:
  soil-steel: {restitution: 0.384, static_friction: 0.494, rolling_friction: 0.173}   # soil-steel-wall.yaml
  soil-soil: {restitution: 0.5, static_friction: 0.875, rolling_friction: 0.523, cohesion: 30000}  # fang2025-soil.yaml
parameters:
  soil-soil.cohesion: {low: 5000, high: 50000}          # J/m3 (SJKR)
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.03, n_particles: 4000}
levels:
  - name: m5
    moisture: 0.05
    measurements:
      - {test: funnel, response: height_angle, value: 38.4, std: 0.55, n: 3}
  - name: m9
    moisture: 0.09
    measurements:
      - {test: funnel, response: height_angle, value: 42.7, std: 0.80, n: 3}
stages:
  - {kind: sequential, replicates: 3, tolerance: 1.0, budget: 12}
  - {kind: verify, replicates: 3, tolerance: 1.0}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 900, jobs: 2}
