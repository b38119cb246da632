# A short drive over a link that loses a share `severity` of the slices from 2 s on, for
# good: the world of the link-loss sweep (tests/cli_test, `crossbench sweep`). At 0.5 the
# navigator now and then finds the scanner silent for six periods and waits; with every
# slice lost it is blind, and stops for good after the 3 s recovery timeout.
name: fault_lossy_link
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: carton, friction: 0.6, rolling_resistance: 0.02, reflectivity: 0.7, critical_incidence_deg: 80}
  terrain: {size_x_m: 16, size_y_m: 12, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: box, shape: box, size_m: [0.6, 0.6, 0.6], material: carton, pose: {x: 0, y: 0.3}}
sensors:
  - {preset: rotating_utm30, name: utm30}
faults:
  - {type: link_loss, sensor: utm30, at_s: 2, severity: 0.5}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -4, y: 0}
mission:
  goal: {x: 4, y: 0}
  recovery_timeout_s: 3
  time_limit_s: 60

# 8 m round one box, about 8.5 m at 0.6 m/s: 14 s; at half speed (the rate has fallen to
# half, below 0.6 of its best) from 2 s on: 28 s. Six lost slices in a row come about once
# in 64 slices at 0.5 (0.6 per second), each a stop, a wait for data and a restart: random
# waits, so the limit is twice the half-speed drive, 56 s. (Seeds 1-6: 34-46 s.)
expect:
  result: success
  reason: goal_reached
  max_time_s: 56
