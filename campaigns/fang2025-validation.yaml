# The reference study's validation runs (Fang et al. 2025, Sections 3.3-3.4): the film
# peel at a lab-size strip and the film-picking pass, for `dem-calib simulate`; the test
# names are the ones campaigns/fang2025-study.yaml reads (`peel`, `picking`):
#   dem-calib simulate campaigns/fang2025-validation.yaml --test peel --seed 0 --out out/peel-0
#   dem-calib simulate campaigns/fang2025-validation.yaml --test picking --seed 0 --out out/picking-0
# Every contact is the one dem-calib calibrated, taken from the calibrations' out folders
# (scripts/reference-study.sh runs them first, in order). Film-film was calibrated on
# flexible sheets (fang2025-film.yaml); the picking pass's film pieces are rigid flakes
# (picking_sheets: the same pass with sheets, bench/film_picking.md compares them),
# and meet one another rarely, so the film-film value changes little there. The study's
# values for every pair are in reference-materials.yaml (EDEM convention).
#
# The peel (Section 3.4): the study gives only the pull speed, 0.01 m/s; not the film's
# size, its burial depth, nor whether 0.37 N is the peak or the mean. Drawn along its
# plane the strip resists with about the soil-film friction times its cover's weight
# (README, the peel test), so the force measures strip area x depth, not the contacts:
# 100 x 40 mm under 20 mm is chosen so that mu x W is about the measured 0.37 N (0.55 x
# cover weight; the bed weighs about 8,450 N/m3 over the strip, so W is about 0.67 N).
# It checks that the DEM force is friction times cover, not that the study's size is met.
# The bed is periodic: only the soil beside the strip (2 x bed_margin wide, sliding on the
# base) holds the cover back, so the margins must satisfy soil-soil mu x 2 x bed_margin >
# soil-film mu x strip_width, or the cover rides along with the strip and the force falls
# short of mu x W. Measured (seed 0, 1): 100 x 80 mm under 10 mm with the default 8 mm
# margins, 0.116 / 0.122 N = 0.30 mu W; 100 x 40 under 20 mm, 8 mm margins, 0.255 / 0.257 N
# = 0.69 mu W; hence bed_margin 20 mm here.
# Grains: the soil material's 1 mm radius (2 mm grains, as the study's own EDEM coupling
# used, Section 3.3), 2-4 times the measured 0.5-1 mm: about 24,000 grains, where the
# measured sizes would need about 20 times as many and a 2.7 times shorter timestep (about
# 50 times the cost). The cover's weight, which sets the force, does not depend on the
# grain size; the strip's grain-scale roughness and the cover's surface do.
# Measured here (LIGGGHTS 3.8.0, one process each, 5 mm pull): 24,350 grains, 112-114 s a
# run; see the `peel` line below.
#
# The picking pass (Sections 3.3-3.4): the default film_picking model, 1:5 Froude-scaled,
# 4 mm grains, 16 film pieces (bench/film_picking.md gives its size and what the scale
# changes).
name: fang2025-validation
description: The study's validation runs - the film peel at a lab-size strip and the film-picking pass
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}      # Section 2.3
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}     # Section 2.3
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                   # 65Mn, the elastic tooth
interactions:
  soil-steel: {calibration: ../out/soil-steel-wall/calibration.json}   # 2.4.1
  soil-film: {calibration: ../out/soil-film-wall/calibration.json}     # 2.4.2
  film-steel: {calibration: ../out/film-steel-wall/calibration.json}   # 2.4.3
  film-film: {calibration: ../out/fang2025-film/calibration.json}     # 3.1
  soil-soil: {calibration: ../out/fang2025-soil/calibration.json}      # 3.2
tests:
  # expected peak: 0.55 x W, W about 0.67 N -> about 0.37 N. Seeds 0, 1, every pair
  # calibrated: W 0.672 / 0.676 N, peak 0.338 / 0.331 N (0.335 N against the lab's 0.37 N),
  # mean over the pull 0.270 / 0.265 N
  peel: {template: peel, material: soil, wall: film, strip_length: 0.100, strip_width: 0.040,
         burial_depth: 0.020, bed_margin: 0.020, pull_speed: 0.01, grain_radius: 0.001}
  # seeds 0, 1 (about 65 s each), every pair calibrated (film-steel on sheets and a ball,
  # film-film on sheets): torque_mean 123.2 / 116.7 N m full size (the study 5-6),
  # torque_peak 275 / 223 N m, pick_rate 1.00 / 0.94 (the study 0.90 simulated, 0.92 lab);
  # with the study's film-film values they were 123.3 / 120.4, 238 / 172 and 1.00 / 1.00
  picking: {template: film_picking, material: soil, wall: steel, film: film}
  # the same pass with finer model grains, and at 3/4 of the scale with grains and pieces
  # scaled alike (bench/picking_convergence.py: does the torque converge, does k^-4 hold);
  # reference-materials.yaml has the same tests at the study's contact values
  picking_d3mm: {template: film_picking, material: soil, wall: steel, film: film, grain_radius: 0.0015}
  picking_d2p5mm: {template: film_picking, material: soil, wall: steel, film: film, grain_radius: 0.00125}
  picking_scale0p15: {template: film_picking, material: soil, wall: steel, film: film, scale: 0.15,
                      grain_radius: 0.0015, flake: {side: 0.006, spheres_per_side: 3, thickness: 0.001125}}
  # what the pick rate answers to: one row of teeth, tips half as deep, the field test's 100 rpm
  picking_one_row: {template: film_picking, material: soil, wall: steel, film: film, tooth_rows: 1}
  picking_shallow: {template: film_picking, material: soil, wall: steel, film: film, penetration: 0.08}
  picking_100rpm: {template: film_picking, material: soil, wall: steel, film: film, rpm: 100}
  # elastic teeth: each turns back about its root by its root torque over 50 N m/rad (a spring
  # tine of 6-8 mm wire, about 2 N/mm at a 150 mm tip; the study gives no stiffness)
  picking_elastic: {template: film_picking, material: soil, wall: steel, film: film, tooth_stiffness: 50}
  # film pieces as the film-film calibration's flexible sheets (3 x 3 touching spheres held by
  # springs, the same 8 mm and mass as the rigid pieces), at the default depth and shallow:
  # bench/film_picking.md compares them with the rigid pieces
  picking_sheets: {template: film_picking, material: soil, wall: steel, film: film,
                   flake: {side: 0.008, spheres_per_side: 3, thickness: 0.0015, flexible: true}}
  picking_sheets_shallow: {template: film_picking, material: soil, wall: steel, film: film, penetration: 0.08,
                           flake: {side: 0.008, spheres_per_side: 3, thickness: 0.0015, flexible: true}}
measurements:
  - {test: peel, response: peel_force, value: 0.37}      # 3.4: five lab pulls
  - {test: picking, response: pick_rate, value: 0.92}    # 3.4: ten lab tests
parameters: {}                 # nothing is calibrated here
stages: []
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 1800, jobs: 1}
