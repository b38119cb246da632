# The seed report's industrial lab, seen by the spiral scanner (Table 1) on the mast: bright
# orange manipulators, seen far, and dark glittering control cabinets, the report's failure
# modes: dark, they echo only within about 4 m; glittering, only head on. A carton and a
# dark box stand between them.
name: lab
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.015, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: carton, friction: 0.6, rolling_resistance: 0.1, reflectivity: 0.7, critical_incidence_deg: 75}
    - {name: dark_carton, friction: 0.6, rolling_resistance: 0.1, reflectivity: 0.1, critical_incidence_deg: 75}
    - {name: steel, friction: 0.4, rolling_resistance: 0.01, reflectivity: 0.9, specular: true, specular_cone_deg: 6}
    - {name: orange_paint, friction: 0.5, rolling_resistance: 0.01, reflectivity: 0.9, critical_incidence_deg: 80}
    - {name: cabinet_black, friction: 0.4, rolling_resistance: 0.01, reflectivity: 0.15, specular: true, specular_cone_deg: 8}
  terrain: {size_x_m: 20, size_y_m: 14, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: carton1, shape: box, size_m: [0.6, 0.4, 0.4], material: carton, pose: {x: 0, y: 1.5, yaw_deg: 10}}
    - {name: carton2, shape: box, size_m: [0.6, 0.4, 0.8], material: carton, pose: {x: 1.5, y: -1.8}}
    - {name: dark_box, shape: box, size_m: [0.5, 0.5, 0.5], material: dark_carton, pose: {x: 3, y: 1.2, yaw_deg: 30}}
    - {name: cabinet, shape: box, size_m: [0.6, 1.2, 1.8], material: steel, pose: {x: 5, y: -2.5}}
    - {name: control_cabinet1, shape: box, size_m: [0.8, 0.5, 2.0], material: cabinet_black, pose: {x: -2, y: -5.5}}
    - {name: control_cabinet2, shape: box, size_m: [0.8, 0.5, 2.0], material: cabinet_black, pose: {x: 2, y: 5.5}}
    # Manipulators: a pedestal and an arm reaching out over the floor at 1.2 m.
    - {name: robot1_base, shape: cylinder, radius_m: 0.3, length_m: 0.9, material: orange_paint, pose: {x: -3.5, y: 3.5}}
    - {name: robot1_arm, shape: box, size_m: [1.2, 0.2, 0.2], material: orange_paint, pose: {x: -3.0, y: 3.5, z: 1.1, yaw_deg: -30}}
    - {name: robot2_base, shape: cylinder, radius_m: 0.3, length_m: 0.9, material: orange_paint, pose: {x: 1, y: -4}}
    - {name: robot2_arm, shape: box, size_m: [1.2, 0.2, 0.2], material: orange_paint, pose: {x: 1.5, y: -3.6, z: 1.1, yaw_deg: 40}}
    - {name: wall_north, shape: box, size_m: [20, 0.2, 2.5], material: carton, pose: {x: 0, y: 6.9}}
    - {name: wall_south, shape: box, size_m: [20, 0.2, 2.5], material: carton, pose: {x: 0, y: -6.9}}
sensors:
  - {preset: helpmate_spiral, name: spiral, rpm: 750}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -6, y: 0}
mission:
  goal: {x: 7, y: 0}
  time_limit_s: 60

# 13 m across the lab between the cartons and the cabinet: a path of up to 1.5 x 13 m at an
# average of 0.4 m/s or more takes under 50 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 50
