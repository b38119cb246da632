# A rubble field like the DARPA Robotics Challenge's: broken concrete (rocks of 10-40 cm,
# most under the 8.5 cm the tyres climb, some not) and cinder blocks lying about on rough
# ground. The way through threads between what the rover cannot drive over.
name: rubble
seed: 3
autonomy: navigator
world:
  materials:
    - {name: concrete, friction: 0.7, rolling_resistance: 0.03, reflectivity: 0.55, critical_incidence_deg: 84}
  terrain:
    size_x_m: 24
    size_y_m: 16
    resolution_m: 0.05
    material: concrete
    clear_zones: [{x: -9, y: 0, radius_m: 1.2}, {x: 9, y: 0, radius_m: 1.2}]
    generators:
      - {type: fractal, rms_height_m: 0.02, hurst: 0.7, min_wavelength_m: 0.2, max_wavelength_m: 4}
      - {type: rocks, count: 250, min_radius_m: 0.05, max_radius_m: 0.2, height_ratio: 0.5}
  objects:
    - {name: block1, shape: box, size_m: [0.4, 0.2, 0.2], material: concrete, pose: {x: -5, y: 0.4, yaw_deg: 20}}
    - {name: block2, shape: box, size_m: [0.4, 0.2, 0.2], material: concrete, pose: {x: -2, y: -0.8, yaw_deg: 70}}
    - {name: block3, shape: box, size_m: [0.4, 0.2, 0.2], material: concrete, pose: {x: 0.5, y: 0.2, yaw_deg: 35}}
    - {name: block4, shape: box, size_m: [0.4, 0.2, 0.2], material: concrete, pose: {x: 3, y: -0.3, yaw_deg: 110}}
    - {name: block5, shape: box, size_m: [0.4, 0.2, 0.2], material: concrete, pose: {x: 5.5, y: 1.0, yaw_deg: 5}}
    - {name: slab, shape: box, size_m: [1.2, 0.8, 0.15], material: concrete, pose: {x: 1.5, y: 2.0, yaw_deg: 25}}
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -9, y: 0}
# Wheel odometry cannot see the slip when a wheel spins against broken concrete (on seed 3
# the wheels turn 0.28 m against a rock in the first 4 s): the rover localizes by SLAM, and
# it stands still at its start until the first 3D scan is in, so that it drives and plans
# from a scan that registration corrects (a robot at rest needs no settling delay for its
# tilt). On odometry seeds 1-6 pass on about half; held with SLAM all six.
localization: {method: slam, start_hold_s: 3, start_delay_s: 0}
mission:
  goal: {x: 9, y: 0}
  time_limit_s: 150

# 18 m across; threading the rubble, 1.5 times that at an average of 0.3 m/s or more (the
# follower slows on rough ground): under 90 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 90
