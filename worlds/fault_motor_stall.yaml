# The rotating mount's motor stalls from 5 s to 12 s: the UTM-30's fan keeps sweeping one
# plane (a 2D scan through the mount axis). The navigator sees every line come with the
# same encoder angles, drives at half speed on what it mapped before and what the one plane
# shows, and resumes when the mount turns again; it still goes round the detour's wall.
name: fault_motor_stall
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 30, size_y_m: 30, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: wall, shape: box, size_m: [0.3, 8.0, 1.2], material: concrete, pose: {x: 0, y: -2}}
sensors:
  - {preset: rotating_utm30, name: utm30}
faults:
  - {type: motor_stall, sensor: utm30, at_s: 5, until_s: 12}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -6, y: 0}
mission:
  goal: {x: 6, y: 0}
  time_limit_s: 120

# The detour (12.9 m at least, 1.5 x that at 0.4 m/s: 48 s) with 7 s at half speed: 52 s.
# The first line after the stall starts the run of equal ones; eight more take 0.2 s at 40
# lines per second, and the next autonomy tick comes within 0.05 s: noticed within 0.3 s.
expect:
  result: success
  reason: goal_reached
  max_detection_latency_s: 0.3
  max_time_s: 52
