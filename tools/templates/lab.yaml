# A starting scenario: the seed report's indoor lab, seen by its spiral-scanning laser
# (Table 1): bright objects seen far, dark ones only near, glittering ones only head on.
# Written by `crossbench new --template lab`. Keys and units: worlds/README.md.
name: my_lab
seed: 1
autonomy: navigator

world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.015, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: carton, friction: 0.6, rolling_resistance: 0.1, reflectivity: 0.7, critical_incidence_deg: 75}
    - {name: orange_paint, friction: 0.5, rolling_resistance: 0.01, reflectivity: 0.9, critical_incidence_deg: 80}
    # Dark and glittering: echoes only within a few metres, and only near normal incidence.
    - {name: cabinet_black, friction: 0.4, rolling_resistance: 0.01, reflectivity: 0.15, specular: true, specular_cone_deg: 8}
  terrain: {size_x_m: 16, size_y_m: 10, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: carton, shape: box, size_m: [0.6, 0.4, 0.6], material: carton, pose: {x: 0, y: 1.2, yaw_deg: 10}}
    - {name: cabinet, shape: box, size_m: [0.8, 0.5, 2.0], material: cabinet_black, pose: {x: 2, y: -1.5}}
    - {name: robot_base, shape: cylinder, radius_m: 0.3, length_m: 0.9, material: orange_paint, pose: {x: -2, y: -2}}
    - {name: wall_north, shape: box, size_m: [16, 0.2, 2.5], material: carton, pose: {x: 0, y: 4.9}}
    - {name: wall_south, shape: box, size_m: [16, 0.2, 2.5], material: carton, pose: {x: 0, y: -4.9}}
    # A person walking across: a moving object on a scripted path.
    # - {name: person, shape: cylinder, radius_m: 0.25, length_m: 1.75, material: carton,
    #    path: {waypoints: [{x: 1, y: -4}, {x: 1, y: 4}], speed_mps: 1.0, loop: true}}

robot:
  urdf: "@ROVER_URDF@"
  start: {x: -6, y: 0}

sensors:
  # 25 kHz pulses, 360 deg around, nodding between the horizontal and 45 deg down.
  - {preset: helpmate_spiral, name: spiral, rpm: 750}

mission:
  goal: {x: 6, y: 0}
  time_limit_s: 60

expect:
  result: success
  reason: goal_reached
  max_time_s: 50
