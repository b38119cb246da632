# A starting scenario: a rubble field like the DARPA Robotics Challenge's, broken concrete
# and blocks on rough ground, with waypoints to visit in order. Written by
# `crossbench new --template rubble`. Keys and units: worlds/README.md.
name: my_rubble_field
seed: 3
autonomy: navigator

world:
  materials:
    - {name: concrete, friction: 0.7, rolling_resistance: 0.03, reflectivity: 0.55, critical_incidence_deg: 84}
  terrain:
    size_x_m: 24
    size_y_m: 16
    resolution_m: 0.05      # fine enough for 10 cm rocks
    material: concrete
    clear_zones: [{x: -9, y: 0, radius_m: 1.2}, {x: 0, y: 3, radius_m: 1.0}, {x: 9, y: 0, radius_m: 1.2}]
    generators:
      - {type: fractal, rms_height_m: 0.02, hurst: 0.7, min_wavelength_m: 0.2, max_wavelength_m: 4}
      - {type: rocks, count: 200, min_radius_m: 0.05, max_radius_m: 0.2, height_ratio: 0.5}
  objects:
    - {name: block1, shape: box, size_m: [0.4, 0.2, 0.2], material: concrete, pose: {x: -5, y: 0.4, yaw_deg: 20}}
    - {name: block2, shape: box, size_m: [0.4, 0.2, 0.2], material: concrete, pose: {x: 3, y: -0.3, yaw_deg: 110}}
    - {name: slab, shape: box, size_m: [1.2, 0.8, 0.15], material: concrete, pose: {x: 4, y: 2.5, yaw_deg: 25}}

robot:
  urdf: "@ROVER_URDF@"
  start: {x: -9, y: 0}

sensors:
  - {preset: rotating_utm30, name: utm30}

mission:
  waypoints:                # visited in order; the last is the goal
    - {x: 0, y: 3}
    - {x: 9, y: 0}
  time_limit_s: 150

# (Add faults: to see how the rover copes with a failing sensor; see worlds/README.md.)
expect:
  result: success
  reason: goal_reached
  max_time_s: 120
