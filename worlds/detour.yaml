# A wall across the way with a gap at one end: going straight at the goal runs into it, so
# the navigator must map the wall and plan round it. Flat floor, rotating UTM-30.
name: detour
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 30, size_y_m: 30, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    # 8 m of wall from y = -6 to y = 2 at x = 0; the way round is north of y = 2.
    - {name: wall, shape: box, size_m: [0.3, 8.0, 1.2], material: concrete, pose: {x: 0, y: -2}}
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -6, y: 0}
mission:
  goal: {x: 6, y: 0}
  # The detour round the wall's end is about 2 x hypot(6, 2.8) = 13.2 m; at 0.4 m/s or more
  # that is under 35 s; 90 s leaves time for turning and replanning.
  time_limit_s: 90

# Round the wall's end, 2 x hypot(6, 2.3) = 12.9 m at least; 1.5 times that at 0.4 m/s is
# 48 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 48
