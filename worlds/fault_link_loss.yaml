# The report's unreliable Ethernet link: bursts of lost slices. About every 5 s (Poisson,
# 0.2 Hz) the link drops 80 % of the slices for 2 s. The navigator sees the data rate fall,
# slows to half speed, stops while the gaps leave it blind, and goes on when the link is
# back: it still reaches the goal past a few boxes.
name: fault_link_loss
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: carton, friction: 0.6, rolling_resistance: 0.02, reflectivity: 0.7, critical_incidence_deg: 80}
  terrain: {size_x_m: 24, size_y_m: 16, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: box1, shape: box, size_m: [0.6, 0.6, 0.6], material: carton, pose: {x: -2, y: 0.3}}
    - {name: box2, shape: box, size_m: [0.6, 0.6, 0.6], material: carton, pose: {x: 2, y: -0.4}}
sensors:
  - {preset: rotating_utm30, name: utm30}
faults:
  - {type: link_loss, sensor: utm30, rate_hz: 0.2, duration_s: 2.0, severity: 0.8}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -7, y: 0}
mission:
  goal: {x: 7, y: 0}
  time_limit_s: 90

# 14 m and two boxes: about 15 m at 0.6 m/s, 25 s, and a fifth more for starting and
# turning: 30 s without faults. The link is bad 2 s in every 5 (40 % of the time), and at
# 80 % loss the gaps leave the navigator blind most of that time, so it mostly waits:
# 30 / 0.6 = 50 s; after each of the ~13 bursts in that time it drives 1 s at half speed
# before it trusts the link again: +7 s. Limit 75 s, with margin for bursts that come
# while it turns.
expect:
  result: success
  reason: goal_reached
  max_time_s: 75
