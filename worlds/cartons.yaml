# The seed report's first test field: carton boxes of several sizes standing about a hall
# floor, seen by the spiral scanner (Table 1) on the mast. Boxes lower than the 15 cm
# obstacle height are driven round all the same: they are steps higher than the tyres climb.
name: cartons
seed: 2
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.015, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: carton, friction: 0.6, rolling_resistance: 0.1, reflectivity: 0.7, critical_incidence_deg: 75}
  terrain: {size_x_m: 20, size_y_m: 16, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: c1, shape: box, size_m: [0.6, 0.4, 0.4], material: carton, pose: {x: -4, y: 0.3, yaw_deg: 15}}
    - {name: c2, shape: box, size_m: [0.5, 0.5, 0.5], material: carton, pose: {x: -2.5, y: -1.2}}
    - {name: c3, shape: box, size_m: [0.8, 0.6, 0.3], material: carton, pose: {x: -1, y: 1.0, yaw_deg: 40}}
    - {name: c4, shape: box, size_m: [0.4, 0.4, 0.12], material: carton, pose: {x: 0.2, y: -0.2}}
    - {name: c5, shape: box, size_m: [0.6, 0.4, 0.8], material: carton, pose: {x: 1.5, y: 0.8, yaw_deg: 75}}
    - {name: c6, shape: box, size_m: [0.5, 0.5, 0.5], material: carton, pose: {x: 2.8, y: -0.9, yaw_deg: 30}}
    - {name: c7, shape: box, size_m: [0.6, 0.4, 0.4], material: carton, pose: {x: 4.2, y: 0.4}}
    - {name: c8, shape: box, size_m: [0.4, 0.3, 0.3], material: carton, pose: {x: 5.5, y: -0.5, yaw_deg: 60}}
sensors:
  - {preset: helpmate_spiral, name: spiral, rpm: 750}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -7, y: 0}
mission:
  goal: {x: 8, y: 0}
  time_limit_s: 90

# 15 m through the boxes; 1.5 times that at an average of 0.4 m/s or more: under 57 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 57
