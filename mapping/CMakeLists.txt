# The autonomy's maps: sees robot/ messages and Eigen only; PCL (the registration baselines)
# stays inside pcl_registration.cpp, Ceres inside pose_graph.cpp and mount_calibration.cpp.
# Through pkg-config: Debian's PCLConfig.cmake drags in VTK, whose targets want MPI.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCL_REGISTRATION REQUIRED IMPORTED_TARGET pcl_registration>=1.13)
find_package(Ceres 2.1 REQUIRED)
add_library(crossbench_mapping
  crossability.cpp
  crossability_sweep.cpp
  drivability.cpp
  elevation_map.cpp
  grid_window.cpp
  ground_grid.cpp
  ground_patch.cpp
  ground_refinement.cpp
  map_builder.cpp
  occupancy_map.cpp
  occupancy_table.cpp
  mixed_pixel_filter.cpp
  mount_calibration.cpp
  pcl_registration.cpp
  pose_graph.cpp
  point_map.cpp
  pose_buffer.cpp
  scan_deskew.cpp
  scan_projection.cpp
  self_filter.cpp
  surfel_map.cpp
  surfel_occupancy.cpp
  surfel_registration.cpp
  surfel_slam.cpp
)
target_include_directories(crossbench_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crossbench_mapping
  PUBLIC crossbench_robot Eigen3::Eigen
  PRIVATE crossbench_warnings PkgConfig::PCL_REGISTRATION Ceres::ceres)
# PCL's templates instantiate Eigen code that GCC 12 warns about in our translation unit
# (maybe-uninitialized in JacobiSVD, array-bounds in SSE loads): theirs, not ours.
set_source_files_properties(pcl_registration.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-array-bounds")
