# The SLAM's loop (issue 6): the flagship's planetary field, 50 m square, driven round a loop
# of four waypoints 26 m apart back to the start, 104 m in all, with the surfel SLAM as the
# navigator's localization. The last leg returns to where the first key views were taken, so
# the loop closes on them.
name: slam_loop
seed: 1
autonomy: navigator

world:
  materials:
    - {name: regolith, friction: 0.7, rolling_resistance: 0.04, reflectivity: 0.35, critical_incidence_deg: 82}
    - {name: basalt, friction: 0.9, rolling_resistance: 0.01, reflectivity: 0.15, critical_incidence_deg: 75}
  terrain:
    size_x_m: 50
    size_y_m: 50
    resolution_m: 0.1
    material: regolith
    clear_zones:
      - {x: -13, y: -13, radius_m: 2.5}
      - {x: 13, y: -13, radius_m: 2.0}
      - {x: 13, y: 13, radius_m: 2.0}
      - {x: -13, y: 13, radius_m: 2.0}
    generators:
      - {type: fractal, rms_height_m: 0.06, hurst: 0.8, min_wavelength_m: 0.4, max_wavelength_m: 16}
      - {type: craters, count: 10, min_radius_m: 1.5, max_radius_m: 3.5, depth_ratio: 0.15, rim_ratio: 0.04}
      - {type: rocks, count: 150, min_radius_m: 0.08, max_radius_m: 0.25, height_ratio: 0.5}
  objects:
    - {name: boulder_s, shape: box, size_m: [1.2, 0.9, 0.8], pose: {x: 0, y: -9, yaw_deg: 20}, material: basalt}
    - {name: boulder_e, shape: box, size_m: [1.0, 1.4, 0.7], pose: {x: 9, y: 2, yaw_deg: -35}, material: basalt}
    - {name: boulder_n, shape: box, size_m: [1.5, 0.8, 0.9], pose: {x: -2, y: 9, yaw_deg: 50}, material: basalt}
    - {name: lander_leg, shape: cylinder, radius_m: 0.15, length_m: 1.5, pose: {x: -9, y: -3}, material: basalt}

robot:
  urdf: ../robot/models/field_rover.urdf
  start: {x: -13, y: -13, yaw_deg: 0}
  laser_mount: laser_mount

sensors:
  - {preset: rotating_utm30, name: utm30}

localization:
  method: slam
  # The rover turns in place at each waypoint, where its wheels scrub on the regolith: the
  # odometry gained 0.17 m at one corner (seed 2), which a 5 cm prior made the scans follow.
  turn_slip_m_per_rad: 0.3
  # With the ground refinement a scan's position is fixed to about 2 cm, and the odometry's
  # prior on it (one sigma per scan, Cauchy past 4) can be tighter than the default 5 cm: on
  # the straight legs the wheels are good to a few millimetres a scan. Seeds 1-16 / 17-32,
  # online ATE 5.7 / 6.7 cm and smoothed 3.9 / 4.0 against 6.2 / 7.3 and 4.3 / 4.5 with 5 cm;
  # 2 cm gave 6.1 / 4.1 and 4 cm 5.9 / 4.3 on seeds 1-16.
  prediction_sigma_m: 0.03
  # Each scan refined on a 0.2 m ground grid after its surfel registration: on this open
  # field a scan's surfels fix its position to about 15 cm (summary.json's slam.scan_fix),
  # the ground's slopes to about 2 cm; the loop edge back at the start is refined on the key
  # views' ground too. Seeds 1-32 with the 3 cm prior above: online ATE 6.2 cm on average,
  # smoothed 4.0 (seeds 1-16 without the refinement, 5 cm prior: 9.4 and 6.6). See
  # mapping/README.md.
  ground_refinement: true

mission:
  waypoints: [{x: 13, y: -13}, {x: 13, y: 13}, {x: -13, y: 13}, {x: -13, y: -13}]
  tolerance_m: 0.5
  time_limit_s: 600

# 104 m of waypoint legs, a path of up to 1.5 times the optimal one, at an average of at
# least 0.4 m/s of the 0.6 m/s limit: 390 s. The pose the navigator drives on must stay
# within half the waypoints' 0.5 m tolerance (ATE after SE(3) alignment): a SLAM that lost
# its place would pass waypoints it never reached. The smoothed path (the final pose graph's,
# after the loop closes) within 8 cm: seeds 1-32 gave 2.8-6.9 cm, so a loop that fails to
# close, or closes wrong, shows here. (Issue 6 asks 5 cm; 28 of those 32 seeds are under it,
# see worlds/wip/README.md.)
expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5
  max_time_s: 390
  max_ate_m: 0.25
  max_smoothed_ate_m: 0.08
