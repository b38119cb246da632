# A starting scenario: a planetary analogue field (rolling ground, craters, rocks), as in the
# mapping paper's field test. Written by `crossbench new --template planetary`. Keys and units:
# worlds/README.md. Check: `crossbench validate FILE`; look: `crossbench preview FILE --out
# preview.png`; run: `crossbench run FILE` (its report.html shows the maps and a 3D view).
name: my_planetary_field
seed: 1
autonomy: navigator

world:
  materials:
    - {name: regolith, friction: 0.7, rolling_resistance: 0.04, reflectivity: 0.35, critical_incidence_deg: 82}
    - {name: basalt, friction: 0.9, rolling_resistance: 0.01, reflectivity: 0.15, critical_incidence_deg: 75}
  terrain:
    size_x_m: 40
    size_y_m: 40
    resolution_m: 0.1
    material: regolith
    clear_zones:            # random craters and rocks keep out of these discs
      - {x: -8, y: 0, radius_m: 2.5}
      - {x: 8, y: 0, radius_m: 2.0}
    generators:             # heights are summed, in order
      - {type: fractal, rms_height_m: 0.06, hurst: 0.8, min_wavelength_m: 0.4, max_wavelength_m: 16}
      - {type: craters, count: 6, min_radius_m: 1.5, max_radius_m: 3.5, depth_ratio: 0.15, rim_ratio: 0.04}
      - {type: rocks, count: 60, min_radius_m: 0.08, max_radius_m: 0.25, height_ratio: 0.5}
      # Real terrain instead: a GeoTIFF elevation model, cropped around `origin`:
      # - {type: geotiff, file: dem.tif, origin: {x: 503120, y: 5431870}, offset_m: -412}
  objects:
    - {name: boulder, shape: box, size_m: [1.2, 0.9, 0.8], pose: {x: 0, y: 4, yaw_deg: 20}, material: basalt}

robot:
  urdf: "@ROVER_URDF@"
  start: {x: -8, y: 0, yaw_deg: 0}

sensors:
  - {preset: rotating_utm30, name: utm30}

mission:
  goal: {x: 8, y: 0}
  tolerance_m: 0.5
  time_limit_s: 90

expect:
  result: success
  reason: goal_reached
  max_path_ratio: 1.5       # driven distance over the optimal path on the true map
  max_time_s: 60
