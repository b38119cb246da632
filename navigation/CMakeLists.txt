# Cost maps, planners, path following: sees robot/ and mapping/ only (OMPL will come in
# inside .cpp files).
add_library(crossbench_navigation
  cost_map.cpp
  grid_astar.cpp
  navigator.cpp
  path_follower.cpp
  planning_grid.cpp
)
target_include_directories(crossbench_navigation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crossbench_navigation
  PUBLIC crossbench_mapping crossbench_robot Eigen3::Eigen
  PRIVATE crossbench_warnings)
