# A ramp crossable only along its slope: an embankment 1 m high rising at 15 deg towards +x,
# for a careful robot that rolls at most 10 deg. Driven straight up it pitches 15 deg (under
# the 25 deg climb limit); driven diagonally, as the straight line to the goal would, it
# rolls 10.7 deg. So the plan climbs heading east and takes the diagonal below and above.
name: ramp
seed: 1
autonomy: navigator
world:
  materials:
    - {name: gravel, friction: 0.8, rolling_resistance: 0.03, reflectivity: 0.5, critical_incidence_deg: 84}
  terrain:
    size_x_m: 24
    size_y_m: 24
    resolution_m: 0.1
    material: gravel
    generators:
      # 1 m over 3.73 m (15 deg), from x = -1 to x = 2.73, held beyond.
      - {type: ramp, direction_deg: 0, from_m: -1, to_m: 2.73, height_m: 1.0}
mapping:
  roll_deg: 10
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -6, y: -5, yaw_deg: 45}
mission:
  goal: {x: 6, y: 5}
  time_limit_s: 120

# The straight line is 15.6 m; east up the ramp and the diagonals either side add under a
# metre. At an average of 0.4 m/s or more, 1.5 times that takes under 60 s.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 60
  no_tip_over: true
