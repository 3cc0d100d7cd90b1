# The reference study's soil-residual film contact (Fang et al. 2025, Section 2.4.2): film
# laid on glass is the surface the soil meets. Calibrated from the lab's raw readings with
# the three single-particle wall tests, solved jointly as in soil-steel-wall.yaml:
#   slip:      the soil slid at 28.8 degrees (5 repeats; Eq. 11 gives 0.55);
#   roll:      released L = 140 mm up a 45-degree film slope (H = 100 mm), the ball rolled
#              S = 120 mm on the flat (Eq. 12 gives 0.46);
#   collision: dropped from H1 = 100 mm onto a 45-degree plate, S2 = 140 mm along the
#              plate above the floor, it landed S1 = 13 mm beyond the plate's foot after
#              t2 = 0.16 s.
# S1 and t2 together fix the rebound velocity (dem-calib measure collision: normal
# restitution 0.62, down-slope ratio 0.38, the study's speed ratio 0.51). A sphere cannot
# leave a 45-degree plate that slowly down the slope (friction stops slowing it once it
# rolls), so S1 = 13 mm comes with a shorter flight: S1 is solved for, t2 only checked
# (target: false). Eq. 12 reads high against simulation (the ball loses energy where
# slope meets floor), so the raw S is matched, not 0.46.
# The soil is the sphere of soil-steel-wall.yaml; the film's elastic values are those of
# reference-materials.yaml (as a wall its radius is unused). These decks use no random
# numbers: a seed replicate repeats its run exactly, so one centre point, no replicates.
# Run here (42 runs, 29 s on two cores): e 0.60, mu 0.545, mu_r 0.249 (LIGGGHTS' = EDEM's
# convention on a wall); verified S 118.3 mm (-1.4 %), slip 28.80 deg (0.0 %), S1 13.0 mm
# (-0.3 %), and t2 0.155 s against 0.16 (-3.4 %: the sphere's down-slope ratio is 0.43,
# the readings' 0.38), so `met` is false on t2 alone. The study's Eq. 12 value (0.46) is
# 1.8 times the rolling friction that reproduces its S; its "restitution" 0.5 is the speed
# ratio (0.52 here), the normal restitution is 0.60.
name: soil-film-wall
description: Soil-film restitution, static and rolling friction from the slip, roll and collision tests
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}   # Section 2.3
  film: {density: 915, poisson: 0.21, shear_modulus: 1.12e6, radius: 0.0007}  # Section 2.3
interactions:
  soil-film: {restitution: 0.50, static_friction: 0.55, rolling_friction: 0.46}  # the study's values
  soil-soil: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.44}  # unused by these tests
parameters:
  soil-film.restitution: {low: 0.35, high: 0.70}
  soil-film.static_friction: {low: 0.45, high: 0.65}
  soil-film.rolling_friction: {low: 0.16, high: 0.36}
tests:
  slip: {template: incline_slip, material: soil, wall: film}
  roll: {template: incline_roll, material: soil, wall: film, slope_angle_deg: 45, slope_length: 0.140}
  collision: {template: collision, material: soil, wall: film, drop_height: 0.100, plate_length: 0.140,
              plate_angle_deg: 45}
measurements:                # solved jointly, each weighed by 1 % of its value (no std given)
  - {test: roll, response: roll_distance, value: 0.120}
  - {test: slip, response: slip_angle, value: 28.8, n: 5}
  - {test: collision, response: landing_distance, value: 0.013}
  - {test: collision, response: flight_time, value: 0.16, target: false}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 1, tolerance_percent: 3, refine: 2}
engine: {executable: liggghts, mpi_ranks: 1, timeout_s: 300, jobs: 1}
