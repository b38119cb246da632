# Fog (or a dirty window) rolls in from 6 s to 20 s: the UTM-30's declared 30 m shrink to
# 6 m at severity 0.8, 40 % of the echoes are lost and the rest are 4 cm noisier. The
# navigator sees the share of pulses without echo jump, drives at half speed while it
# lasts, and still finds its way through the detour's gap.
name: fault_fog
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 30, size_y_m: 30, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: wall, shape: box, size_m: [0.3, 8.0, 1.2], material: concrete, pose: {x: 0, y: -2}}
sensors:
  - {preset: rotating_utm30, name: utm30}
faults:
  - {type: range_degradation, sensor: utm30, at_s: 6, until_s: 20, severity: 0.8}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -6, y: 0}
mission:
  goal: {x: 6, y: 0}
  time_limit_s: 120

# The detour's way round the wall (12.9 m at least, 1.5 x that allowed, at 0.4 m/s: 48 s),
# with the 14 s of fog at half speed: 7 s more, 55 s.
# The echo share is judged over a 2 s window: noticed within it.
expect:
  result: success
  reason: goal_reached
  max_detection_latency_s: 2.0
  max_time_s: 55
