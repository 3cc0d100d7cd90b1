# The reference study's materials and every contact it measured (Fang et al. 2025,
# Sections 2.3-2.4 and 3.1-3.2), with the seven bench tests declared, so that each can be
# tried on its own:
#   dem-calib simulate campaigns/reference-materials.yaml --test slip --out out/slip
#   dem-calib simulate campaigns/reference-materials.yaml --test peel \
#       --set soil-film.static_friction=0.7 --set burial_depth=0.012 --out out/peel
# The values are the study's, as it reports them (rolling friction in EDEM's convention:
# same-material particle pairs run doubled in LIGGGHTS, particle-wall values as they are).
# They are EDEM's numbers reduced with the study's formulas: in LIGGGHTS they do not
# reproduce the lab (soil-steel-wall.yaml calibrates the wall contacts from the raw
# readings: e 0.38, mu 0.49, mu_r 0.17; soil-funnel*.yaml and fang2025-film.yaml the heaps).
# The measurements are the study's raw lab readings, for `dem-calib simulate` comparisons;
# no stage runs here.
name: reference-materials
description: The study's soil, residual film and 65Mn steel, every measured contact, all seven bench tests
rolling_friction_convention: edem
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}      # Section 2.3 (0.5-1 mm grains: 1 mm radius)
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}     # Section 2.3; radius of the flakes' spheres
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}                   # 65Mn, the elastic tooth
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}   # 2.4.1: slip 26.5 deg, roll S 158 mm, collision
  soil-film: {restitution: 0.50, static_friction: 0.55, rolling_friction: 0.46}    # 2.4.2: slip 28.8 deg, roll S 120 mm, collision
  film-steel: {restitution: 0.50, static_friction: 0.45, rolling_friction: 0.40}   # 2.4.3: slip 24 deg, roll S 150 mm, collision
  film-film: {restitution: 0.40, static_friction: 0.52, rolling_friction: 0.57}    # 3.1: calibrated to the 43 deg cylinder lift
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22}    # 3.2: calibrated to the 43.6 deg funnel heap
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.04, n_particles: 9000, funnel_top_radius: 0.045}
  lift: {template: cylinder_lift, material: film, wall: steel, cylinder_radius: 0.015, n_particles: 400,
         lift_speed: 0.05, flake: {side: 0.004, spheres_per_side: 3, thickness: 1.0e-5}}
  slip: {template: incline_slip, material: soil, wall: steel}
  roll: {template: incline_roll, material: soil, wall: steel, slope_angle_deg: 45, slope_length: 0.100}
  collision: {template: collision, material: soil, wall: steel, drop_height: 0.200, plate_length: 0.170,
              plate_angle_deg: 45}
  peel: {template: peel, material: soil, wall: film}
  picking: {template: film_picking, material: soil, wall: steel, film: film}   # 3.3-3.4, the default 1:5 pass
  # the same pass with finer model grains, and at 3/4 of the scale with grains and pieces
  # scaled alike (bench/picking_convergence.py: does the torque converge, does k^-4 hold)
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
  - {test: funnel, response: angle_of_repose, value: 43.6, n: 20}       # 2.3: 5 heaps x 4 directions
  - {test: lift, response: angle_of_repose, value: 43.0, n: 10}         # 3.1
  - {test: slip, response: slip_angle, value: 26.5}                     # 2.4.1
  - {test: roll, response: roll_distance, value: 0.158}                 # 2.4.1
  - {test: collision, response: landing_distance, value: 0.0098}        # 2.4.1 (S1)
  - {test: peel, response: peel_force, value: 0.37}                     # 3.4, peak force
parameters: {}                 # nothing is calibrated here
stages: []
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 1800, jobs: 2}
