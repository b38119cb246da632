# The goal stands inside a closed pen of walls: once the navigator has seen the pen all
# round it must say so (failure, reason unreachable) rather than drive until the time runs out.
name: unreachable
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 30, size_y_m: 30, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    # A 4 x 4 m pen round (4, 0), walls 0.3 m thick and 1.2 m high.
    - {name: west, shape: box, size_m: [0.3, 4.3, 1.2], material: concrete, pose: {x: 2, y: 0}}
    - {name: east, shape: box, size_m: [0.3, 4.3, 1.2], material: concrete, pose: {x: 6, y: 0}}
    - {name: south, shape: box, size_m: [4.3, 0.3, 1.2], material: concrete, pose: {x: 4, y: -2}}
    - {name: north, shape: box, size_m: [4.3, 0.3, 1.2], material: concrete, pose: {x: 4, y: 2}}
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -4, y: 0}
mission:
  goal: {x: 4, y: 0}
  # Driving round the pen to see all its sides is about 20 m; 120 s leaves ample time, so a
  # time_limit here would mean the navigator never gave up.
  time_limit_s: 120

# It must give up, and before its time limit (120 s): a navigator that never gives up fails.
expect:
  result: failure
  reason: unreachable
  max_time_s: 110
