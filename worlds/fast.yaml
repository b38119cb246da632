# A fast traverse of the lab floor at up to 3 m/s, the seed report's speed limit, by the lab
# rover (the field rover geared to 3.4 m/s) with the spiral scanner: 30 m along a corridor
# with carton boxes to weave past. At 3 m/s the spiral's 12 m reach is 4 s of warning.
name: fast
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.015, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: carton, friction: 0.6, rolling_resistance: 0.1, reflectivity: 0.7, critical_incidence_deg: 75}
  terrain: {size_x_m: 40, size_y_m: 12, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: carton1, shape: box, size_m: [0.6, 0.6, 0.6], material: carton, pose: {x: -6, y: 1.2}}
    - {name: carton2, shape: box, size_m: [0.6, 0.6, 0.6], material: carton, pose: {x: 0, y: -1.4}}
    - {name: carton3, shape: box, size_m: [0.6, 0.6, 0.6], material: carton, pose: {x: 6, y: 1.0}}
    - {name: wall_north, shape: box, size_m: [40, 0.2, 2.0], material: carton, pose: {x: 0, y: 4}}
    - {name: wall_south, shape: box, size_m: [40, 0.2, 2.0], material: carton, pose: {x: 0, y: -4}}
sensors:
  - {preset: helpmate_spiral, name: spiral, rpm: 750}
robot:
  urdf: ../robot/models/lab_rover.urdf
  start: {x: -15, y: 0}
controller:
  max_speed_mps: 3.0
  max_yaw_rate_radps: 1.5
  slow_down_distance_m: 3.0
mission:
  goal: {x: 15, y: 0}
  # The traverse ends anywhere within 1 m of the corridor's far end: the point here is the
  # speed, and odometry, the only localization until SLAM, slips about 2 % at 3 m/s.
  tolerance_m: 1.0
  time_limit_s: 40

# 30 m at an average of at least 2 m/s: 15 s; the cartons cost a little length, well
# inside 1.5 times the optimal path.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 15
