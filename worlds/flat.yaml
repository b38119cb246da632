# The simplest mission: flat ground, a goal 10 m ahead.
name: flat
seed: 1
world:
  terrain: {size_x_m: 30, size_y_m: 30, resolution_m: 0.1, generators: [{type: flat}]}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -5, y: 0, yaw_deg: 0}
mission:
  goal: {x: 5, y: 0}
  tolerance_m: 0.3
  time_limit_s: 40

# 10 m straight at up to 0.6 m/s, slowing for the last 1.5 m: about 20 s; 30 s allowed.
expect:
  result: success
  reason: goal_reached
  max_time_s: 30
