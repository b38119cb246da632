# A step that can be descended but not climbed: the rover starts on a plateau whose edge
# (x = 0) drops 0.18 m, more than its wheels climb (half their 0.17 m radius) but less than
# they drop off (1.2 radii). Out to the first waypoint it may go straight down; the way back
# must round to the one ramp, 3 m wide at y = 3..6, so the way back differs from the way out.
name: step
seed: 1
autonomy: navigator
world:
  materials:
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain:
    size_x_m: 24
    size_y_m: 20
    # 5 cm so that the edge is a step (a 74 deg face), not a slope a wheel might claw up.
    resolution_m: 0.05
    material: concrete
    generators:
      # The plateau: x <= 0 is 0.18 m up ...
      - {type: step, direction_deg: 180, at_m: 0, height_m: 0.18}
      # ... and the ramp down from its edge, 2.5 m long (4 deg), beside the way out.
      - {type: ramp, direction_deg: 180, from_m: -2.5, to_m: 0, height_m: 0.18,
         region: {x_m: [0.01, 2.5], y_m: [3, 6]}}
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -4, y: 0}
mission:
  waypoints: [{x: 4, y: 0}, {x: -4, y: 0}]
  # Out 8 m, back by the ramp about 13 m: 21 m at 0.4 m/s or more is about 50 s.
  time_limit_s: 120

# 21 m (out 8, back 13 round the ramp's end) at an average of 0.4 m/s or more, 1.5 times the
# optimal path allowed: under 80 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 80
