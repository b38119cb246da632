# A starting scenario: flat ground and one box between the rover and its goal.
# Written by `crossbench new --template flat`. Every key is documented, with units and
# defaults, in worlds/README.md; check this file with `crossbench validate FILE`, look at it
# with `crossbench preview FILE --out preview.png`, run it with `crossbench run FILE`.
name: my_flat_world
seed: 1                     # every random draw (terrain, noise, faults) follows from it
autonomy: navigator         # maps, cost-optimal plans, path following; or go_to_goal

world:
  materials:                # the ground and objects refer to these by name
    - {name: asphalt, friction: 0.8, rolling_resistance: 0.015, reflectivity: 0.3, critical_incidence_deg: 82}
    - {name: cardboard, friction: 0.6, rolling_resistance: 0.1, reflectivity: 0.7, critical_incidence_deg: 75}
  terrain:
    size_x_m: 20            # centred on the origin
    size_y_m: 12
    resolution_m: 0.1
    material: asphalt
    generators: [{type: flat}]
  objects:
    - {name: box, shape: box, size_m: [0.8, 1.2, 0.6], material: cardboard, pose: {x: 0, y: 0.3, yaw_deg: 15}}

robot:
  urdf: "@ROVER_URDF@"      # the shipped four-wheel field rover
  start: {x: -6, y: 0, yaw_deg: 0}

sensors:
  # The mapping paper's Hokuyo UTM-30LX-EW on a mount turning at 0.5 rev/s.
  - {preset: rotating_utm30, name: utm30}

mission:
  goal: {x: 6, y: 0}
  tolerance_m: 0.4
  time_limit_s: 60

# faults:                   # sensor failures to inject, e.g. the laser dying after 10 s:
#   - {type: breakdown, sensor: utm30, at_s: 10}

expect:                     # what must happen; `crossbench suite` checks it
  result: success
  reason: goal_reached
  max_time_s: 45
