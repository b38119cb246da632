# A slow link: every slice arrives 0.25-0.35 s late (delay 0.25 s, jitter 0.1 s), and the
# scanner's clock runs 20 ms ahead of the robot's. The maps place each return with the
# pose at its (shifted) stamp, so the late data still lands where it belongs; the rover
# must still thread the narrow world's 1.4 m gap.
name: fault_latency
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 20, size_y_m: 20, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    - {name: wall_south, shape: box, size_m: [0.3, 10.3, 1.0], material: concrete, pose: {x: 0, y: -4.85}}
    - {name: wall_north, shape: box, size_m: [0.3, 8.3, 1.0], material: concrete, pose: {x: 0, y: 5.85}}
sensors:
  - {preset: rotating_utm30, name: utm30}
faults:
  - {type: latency, sensor: utm30, delay_s: 0.25, jitter_s: 0.1, clock_offset_s: 0.02}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -5, y: 0}
mission:
  goal: {x: 5, y: 0}
  time_limit_s: 90

# As narrow.yaml (10.2 m through the gap, 1.5 x that at 0.3 m/s: 51 s); the late data
# costs no time when the maps place it right.
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 51
