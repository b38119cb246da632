# The mapping paper's field test: the goal is given in a coarse prior map of the field (its
# terrain at 2 m cells, surveyed before), and the field itself is unknown at the start. A
# ridge 0.6 m high and 6 m wide, steep-sided, runs 30 m across the way, longer than the 24 m
# local map, with its one gap at its north end. The local map alone never sees round it;
# the prior shows the way.
name: prior_map
seed: 1
autonomy: navigator
world:
  materials:
    - {name: regolith, friction: 0.8, rolling_resistance: 0.03, reflectivity: 0.5, critical_incidence_deg: 84}
  terrain:
    size_x_m: 60
    size_y_m: 40
    resolution_m: 0.1
    material: regolith
    generators:
      - {type: flat}
      # x from 3 to 9 m, y from -20 to 10 m: the ridge; y from 10 to 20 m is the gap.
      - {type: step, direction_deg: 0, at_m: 3, height_m: 0.6, region: {x_m: [3, 9], y_m: [-20, 10]}}
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -25, y: -5}
mission:
  goal: {x: 25, y: -5}
  prior_map: {cell_m: 2.0}
  time_limit_s: 300

# Round the ridge's end, at least hypot(28, 15) + hypot(16, 15) + 6 = 59.7 m; 1.5 times that at
# an average of 0.4 m/s or more takes under 220 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 220
