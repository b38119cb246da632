# A 12 deg ramp (1.3 m over 6 m) up onto a plateau, on gently rough ground.
name: slope
seed: 1
world:
  materials:
    - {name: gravel, friction: 0.75, rolling_resistance: 0.05, reflectivity: 0.4}
  terrain:
    size_x_m: 30
    size_y_m: 20
    resolution_m: 0.1
    material: gravel
    generators:
      - {type: ramp, direction_deg: 0, from_m: -2, to_m: 4, height_m: 1.3}
      - {type: fractal, rms_height_m: 0.02, hurst: 0.8, min_wavelength_m: 0.4, max_wavelength_m: 4}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -8, y: 0}
mission:
  goal: {x: 9, y: 0}
  # The go-to-goal controller has only wheel odometry, which overshoots by a few percent on
  # a climb (tyre slip, pitch lag): a 1 m tolerance until the navigation stack localizes.
  tolerance_m: 1.0
  time_limit_s: 60

# 17 m, the second half up the 12 deg ramp: at an average of 0.4 m/s, under 45 s.
expect:
  result: success
  reason: goal_reached
  max_time_s: 45
