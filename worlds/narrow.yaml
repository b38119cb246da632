# A narrow passage: a wall across the whole field with one gap 1.4 m wide. The rover is
# 0.86 m across its tyres, so the gap leaves 27 cm either side; the planner's footprint keeps
# its centre 0.43 m from the gap's sides, a corridor 54 cm wide at the 0.1 m planning grid.
name: narrow
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 20, size_y_m: 20, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    # x = 0, 0.3 m thick, 1 m high; the gap is y = 0.3 .. 1.7.
    - {name: wall_south, shape: box, size_m: [0.3, 10.3, 1.0], material: concrete, pose: {x: 0, y: -4.85}}
    - {name: wall_north, shape: box, size_m: [0.3, 8.3, 1.0], material: concrete, pose: {x: 0, y: 5.85}}
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -5, y: 0}
mission:
  goal: {x: 5, y: 0}
  time_limit_s: 90

# Through the gap, a metre off the straight line: about 10.2 m. 1.5 times that at an
# average of 0.3 m/s or more (the follower slows in the gap's caution zone): under 51 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 51
