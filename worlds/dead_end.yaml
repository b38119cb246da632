# A dead end: the goal stands inside a pen of walls open on the far side. The straight way
# runs into the pen's back wall; only once the navigator has mapped it does a plan round to
# the open side exist. The same pen closed is worlds/unreachable.yaml.
name: dead_end
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 30, size_y_m: 30, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    # A 4 x 4 m pen round (4, 0), walls 0.3 m thick and 1.2 m high, open to the east.
    - {name: west, shape: box, size_m: [0.3, 4.3, 1.2], material: concrete, pose: {x: 2, y: 0}}
    - {name: south, shape: box, size_m: [4.3, 0.3, 1.2], material: concrete, pose: {x: 4, y: -2}}
    - {name: north, shape: box, size_m: [4.3, 0.3, 1.2], material: concrete, pose: {x: 4, y: 2}}
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -4, y: 0}
mission:
  goal: {x: 4, y: 0}
  # Round the pen to its open side and in is about 19 m; at 0.4 m/s or more that is 48 s,
  # and 120 s leaves room for the turns and the replans.
  time_limit_s: 120

# Round the pen's north-east corner and in: 15 m corner to corner at the footprint's margin,
# about 19 m keeping the cost map's caution margin (0.6 m) from the walls; 1.5 times that at
# 0.4 m/s is 71 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 75
