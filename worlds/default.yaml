# The flagship world: a planetary analogue field, as in the mapping paper's field test.
# Rolling fractal ground, craters and scattered rocks; the rover crosses it to a goal 16 m away.
name: planetary
seed: 1
autonomy: navigator

world:
  materials:
    - {name: regolith, friction: 0.7, rolling_resistance: 0.04, reflectivity: 0.35, critical_incidence_deg: 82}
    - {name: basalt, friction: 0.9, rolling_resistance: 0.01, reflectivity: 0.15, critical_incidence_deg: 75}
  terrain:
    size_x_m: 40
    size_y_m: 40
    resolution_m: 0.1
    material: regolith
    clear_zones:
      - {x: -8, y: 0, radius_m: 2.5}   # the start
      - {x: 8, y: 0, radius_m: 2.0}    # the goal
    generators:
      - {type: fractal, rms_height_m: 0.06, hurst: 0.8, min_wavelength_m: 0.4, max_wavelength_m: 16}
      - {type: craters, count: 6, min_radius_m: 1.5, max_radius_m: 3.5, depth_ratio: 0.15, rim_ratio: 0.04}
      - {type: rocks, count: 60, min_radius_m: 0.08, max_radius_m: 0.25, height_ratio: 0.5}
  objects:
    - {name: boulder, shape: box, size_m: [1.2, 0.9, 0.8], pose: {x: 0, y: 4, yaw_deg: 20}, material: basalt}
    - {name: lander_leg, shape: cylinder, radius_m: 0.15, length_m: 1.5, pose: {x: 3, y: -5}, material: basalt}

robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -8, y: 0, yaw_deg: 0}
  laser_mount: laser_mount

# The mapping paper's scanner: a Hokuyo UTM-30LX-EW turning about the vertical at 0.5 rev/s.
sensors:
  - {preset: rotating_utm30, name: utm30}

mission:
  goal: {x: 8, y: 0}
  tolerance_m: 0.5
  time_limit_s: 90

# The full stack (maps, plans, path following) crosses 16 m of field. Its path may be up to
# 1.5 times the straight line (24 m), and it averages at least 0.4 m/s of its 0.6 m/s limit
# between turns: 60 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 60
