find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(assimp REQUIRED)

add_library(crossbench_robot
  input_error.cpp
  mesh_file.cpp
  resource_path.cpp
  robot_model.cpp
  triangle_mesh.cpp
)
target_include_directories(crossbench_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crossbench_robot
  PUBLIC Eigen3::Eigen
  PRIVATE crossbench_warnings urdfdom::urdfdom_model console_bridge::console_bridge assimp::assimp)
