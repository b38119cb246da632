find_package(PkgConfig REQUIRED)
# Bullet's CMake config gives relative paths on Debian; its pkg-config file is right.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(PNG REQUIRED)
find_package(embree 3 REQUIRED)
# Elevation files: libtiff reads the pixels, libgeotiff registers the GeoTIFF tags and keys
# (it has no CMake or pkg-config file on Debian).
pkg_check_modules(TIFF REQUIRED IMPORTED_TARGET libtiff-4)
find_library(GEOTIFF_LIBRARY geotiff REQUIRED)

add_library(crossbench_sim
  heightfield.cpp
  imu_model.cpp
  laser/embree_scene.cpp
  laser/laser_model.cpp
  laser/scan_pattern.cpp
  elevation_raster.cpp
  faults.cpp
  geotiff_file.cpp
  physics_world.cpp
  wheel_terrain_contact.cpp
  png_image.cpp
  random_stream.cpp
  simulator.cpp
  terrain_builder.cpp
  verdicts.cpp
  wheel_odometry.cpp
  world.cpp
)
target_include_directories(crossbench_sim PUBLIC ${PROJECT_SOURCE_DIR})
# Bullet stays private: no public header of sim/ includes it.
target_link_libraries(crossbench_sim
  PUBLIC crossbench_robot Eigen3::Eigen
  PRIVATE crossbench_warnings PkgConfig::BULLET PNG::PNG embree PkgConfig::TIFF ${GEOTIFF_LIBRARY})
# The laser's per-return square root inline, without the branch that sets errno (nothing
# reads errno; the results are the same bits).
set_source_files_properties(laser/laser_model.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
