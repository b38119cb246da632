find_package(PkgConfig REQUIRED)
# Bullet's CMake config gives relative paths on Debian; its pkg-config file is right.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(PNG REQUIRED)
find_package(embree 3 REQUIRED)

add_library(crossbench_sim
  heightfield.cpp
  imu_model.cpp
  laser/embree_scene.cpp
  laser/laser_model.cpp
  laser/scan_pattern.cpp
  faults.cpp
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
  PRIVATE crossbench_warnings PkgConfig::BULLET PNG::PNG embree)
