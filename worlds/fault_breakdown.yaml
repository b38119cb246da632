# The report's laser died before its final test. Here it dies at 7 s, while the rover runs
# at 1 m/s down a corridor 1.6 m wide (0.37 m either side of its tyres, within twice its
# braking distance): the navigator must notice the silence, stop without touching a wall,
# wait, and end the mission as stopped_safely when the scanner has not come back in 3 s.
name: fault_breakdown
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 30, size_y_m: 30, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    # x = -2 .. 6; inner faces at y = -0.8 and 0.8.
    - {name: wall_south, shape: box, size_m: [8.0, 0.3, 1.0], material: concrete, pose: {x: 2, y: -0.95}}
    - {name: wall_north, shape: box, size_m: [8.0, 0.3, 1.0], material: concrete, pose: {x: 2, y: 0.95}}
sensors:
  - {preset: rotating_utm30, name: utm30}
faults:
  # At 7 s the rover is 2.8 m into the corridor at 1 m/s (a fault-free run).
  - {type: breakdown, sensor: utm30, at_s: 7.0}
controller: {max_speed_mps: 1.0}
planner: {caution_cost: 0}  # no slowing near the walls: the test is at full speed
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -6, y: 0}
mission:
  goal: {x: 10, y: 0}
  recovery_timeout_s: 3
  time_limit_s: 60

# Stopped within the corridor, untouched; the silence noticed after six slice periods of
# the UTM-30 (0.15 s) at the next autonomy tick (0.05 s): 0.2 s. The run ends 3 s after the
# stop, by 7 + 0.2 + 3 + 0.05 = 10.25 s; 11 s allowed.
expect:
  result: failure
  reason: stopped_safely
  no_collision: true
  max_detection_latency_s: 0.2
  max_time_s: 11
