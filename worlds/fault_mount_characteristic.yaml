# The report's fuzzy, doubled contours: the rotating scanner's mount encoder reports angles
# off by a characteristic (0.57 sin phi - 0.34 cos phi + 0.23 sin 2phi deg). The rover
# drives down a hall 3 m wide between walls 4 m high; every wall comes out of the fan's two
# passes as two surfaces, up to 11 cm apart at 5 m. It still finds its way.
#
# The fix the report needed: stand the rover at the start, where the fan's back half, which
# looks over the top at 45 deg and more, sees the walls above it as the front half does, and
#   crossbench calibrate worlds/fault_mount_characteristic.yaml --out utm30_calibration.yaml
# then name that file in the sensor (`calibration: utm30_calibration.yaml`): the autonomy
# takes the characteristic's odd harmonics, the ones that double contours, out of every
# return's angles (CLI test: TheMountCalibrationMergesTheDoubledWalls).
name: fault_mount_characteristic
seed: 1
autonomy: navigator
world:
  materials:
    - {name: floor, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.5, critical_incidence_deg: 82}
    - {name: concrete, friction: 0.8, rolling_resistance: 0.02, reflectivity: 0.6, critical_incidence_deg: 82}
  terrain: {size_x_m: 30, size_y_m: 14, resolution_m: 0.1, material: floor, generators: [{type: flat}]}
  objects:
    # x = -10 .. 10; inner faces at y = -1.5 and 1.5.
    - {name: wall_south, shape: box, size_m: [20.0, 0.3, 4.0], material: concrete, pose: {x: 0, y: -1.65}}
    - {name: wall_north, shape: box, size_m: [20.0, 0.3, 4.0], material: concrete, pose: {x: 0, y: 1.65}}
    - {name: crate, shape: box, size_m: [0.6, 0.8, 0.6], material: concrete, pose: {x: 1, y: 0.8}}
sensors:
  - {preset: rotating_utm30, name: utm30}
faults:
  - {type: angle_characteristic, sensor: utm30, characteristic_deg: [0.57, -0.34, 0.23, 0]}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -7, y: 0}
mission:
  goal: {x: 7, y: 0}
  time_limit_s: 60

# 14 m down the hall round the crate at about 0.45 m/s or more: under 40 s.
expect:
  result: success
  reason: goal_reached
  max_time_s: 40
