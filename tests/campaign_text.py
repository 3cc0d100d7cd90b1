"""A small valid campaign as text, for tests to write and break."""

CAMPAIGN = """\
name: tiny
materials:
  soil: {density: 1610, poisson: 0.36, shear_modulus: 1.0e6, radius: 0.001}
  steel: {density: 7850, poisson: 0.30, shear_modulus: 7.9e10}
interactions:
  soil-steel: {restitution: 0.43, static_friction: 0.50, rolling_friction: 0.31}
  soil-soil: {restitution: 0.5, static_friction: 0.75, rolling_friction: 0.5, cohesion: 50000}
parameters:
  soil-soil.restitution: {low: 0.4, high: 0.6}
  soil-soil.static_friction: {low: 0.5, high: 1.0}
  soil-soil.rolling_friction: {low: 0.2, high: 0.9}
tests:
  funnel: {template: funnel, material: soil, wall: steel, plate_radius: 0.02, n_particles: 1500}
measurements:
  - {test: funnel, response: angle_of_repose, value: 38.0, std: 1.0, n: 20}
stages:
  - {kind: box_behnken, centre_points: 1}
  - {kind: verify, replicates: 2, tolerance: 1.0}
engine: {jobs: 2, timeout_s: 300}
"""


def write_campaign(folder, text=CAMPAIGN, name="campaign.yaml"):
    path = folder / name
    path.write_text(text)
    return path
