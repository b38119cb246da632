# Cost maps, planners, path following: sees robot/ and mapping/ only; OMPL only inside
# ompl_planner.cpp.
add_library(crossbench_navigation
  cost_map.cpp
  grid_astar.cpp
  navigator.cpp
  ompl_planner.cpp
  path_follower.cpp
  sensor_health.cpp
  planning_grid.cpp
  prior_route.cpp
)
target_include_directories(crossbench_navigation PUBLIC ${PROJECT_SOURCE_DIR})
find_package(ompl REQUIRED)
target_include_directories(crossbench_navigation SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(crossbench_navigation
  PUBLIC crossbench_mapping crossbench_robot Eigen3::Eigen
  PRIVATE crossbench_warnings ${OMPL_LIBRARIES})
