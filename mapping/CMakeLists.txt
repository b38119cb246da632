# The autonomy's maps: sees robot/ messages and Eigen only (Ceres and PCL will come in with
# the surfel map, inside .cpp files).
add_library(crossbench_mapping
  crossability.cpp
  drivability.cpp
  elevation_map.cpp
  grid_window.cpp
  map_builder.cpp
  occupancy_map.cpp
  occupancy_table.cpp
  pose_buffer.cpp
  scan_projection.cpp
  self_filter.cpp
  surfel_map.cpp
  surfel_registration.cpp
)
target_include_directories(crossbench_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crossbench_mapping
  PUBLIC crossbench_robot Eigen3::Eigen
  PRIVATE crossbench_warnings)
