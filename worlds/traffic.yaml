# A person (a 0.5 m x 1.7 m cylinder) walks to and fro across the rover's path, and a crate
# stands beside it. The go-to-goal controller does not look: whether they meet depends on
# timing, which is the point of scripted motion (the navigation stack will have to look).
name: traffic
seed: 1
world:
  materials:
    - {name: asphalt, friction: 0.9, rolling_resistance: 0.015, reflectivity: 0.1}
    - {name: cloth, friction: 0.5, rolling_resistance: 0.1, reflectivity: 0.6}
    - {name: cardboard, friction: 0.6, rolling_resistance: 0.1, reflectivity: 0.7, critical_incidence_deg: 70}
  terrain: {size_x_m: 30, size_y_m: 30, material: asphalt, generators: [{type: flat}]}
  objects:
    - name: person
      shape: cylinder
      radius_m: 0.25
      length_m: 1.7
      material: cloth
      pose: {x: 2, y: -4}
      path: {waypoints: [{x: 2, y: -4}, {x: 2, y: 4}], speed_mps: 1.2, loop: true}
    - {name: crate, shape: box, size_m: [0.6, 0.4, 0.4], material: cardboard, pose: {x: 0, y: 2.5, yaw_deg: 15}}
robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -8, y: 0}
mission:
  goal: {x: 8, y: 0}
  time_limit_s: 60

# Built to end in the collision with the walker that crosses the rover's straight path: the
# go-to-goal controller does not look.
expect:
  result: failure
  reason: collision
  no_collision: false
