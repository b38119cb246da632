find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

function(crossbench_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE crossbench_tools crossbench_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CROSSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CROSSBENCH_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

include(GoogleTest)
crossbench_test(vehicle_test unit vehicle_test.cpp)
crossbench_test(robot_model_test unit robot_model_test.cpp)
crossbench_test(terrain_test unit terrain_test.cpp)
crossbench_test(odometry_test unit odometry_test.cpp)
crossbench_test(scenario_test unit scenario_test.cpp)
crossbench_test(cli_test closed_loop cli_test.cpp)
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_test crossbench)
crossbench_test(authoring_test closed_loop authoring_test.cpp)
add_dependencies(authoring_test crossbench)
crossbench_test(mesh_file_test unit mesh_file_test.cpp)
# PCL's own readers check the exported point-cloud map (pkg-config, as in mapping/).
pkg_check_modules(PCL_IO REQUIRED IMPORTED_TARGET pcl_io>=1.13)
crossbench_test(exports_test unit exports_test.cpp)
target_link_libraries(exports_test PRIVATE PkgConfig::PCL_IO)
crossbench_test(verdicts_test unit verdicts_test.cpp)
crossbench_test(imu_test unit imu_test.cpp)
crossbench_test(worlds_test closed_loop worlds_test.cpp)
crossbench_test(world_test unit world_test.cpp)
crossbench_test(laser_test unit laser_test.cpp)
crossbench_test(mixed_pixel_test unit mixed_pixel_test.cpp)
crossbench_test(random_stream_test unit random_stream_test.cpp)
crossbench_test(occupancy_test unit occupancy_test.cpp)
crossbench_test(elevation_test unit elevation_test.cpp)
crossbench_test(elevation_file_test unit elevation_file_test.cpp)
crossbench_test(map_truth_test unit map_truth_test.cpp)
crossbench_test(navigation_test unit navigation_test.cpp)
crossbench_test(trajectory_eval_test unit trajectory_eval_test.cpp)
crossbench_test(surfel_test unit surfel_test.cpp)
crossbench_test(slam_test unit slam_test.cpp)
crossbench_test(ground_refinement_test unit ground_refinement_test.cpp)
crossbench_test(autonomy_wrappers_test unit autonomy_wrappers_test.cpp)
crossbench_test(localization_jump_test closed_loop localization_jump_test.cpp)
crossbench_test(navigator_test unit navigator_test.cpp)
crossbench_test(pose_graph_test unit pose_graph_test.cpp)
crossbench_test(faults_test unit faults_test.cpp)
crossbench_test(dead_reckoning_faults_test unit dead_reckoning_faults_test.cpp)
crossbench_test(sensor_health_test unit sensor_health_test.cpp)

# The mission suite: every shipped scenario, closed loop, against its expect: block.
file(GLOB CROSSBENCH_WORLDS ${PROJECT_SOURCE_DIR}/worlds/*.yaml)
add_test(NAME MissionSuite
         COMMAND crossbench suite ${CROSSBENCH_WORLDS} -j 2 --out ${PROJECT_BINARY_DIR}/test_tmp/suite
                 --junit ${PROJECT_BINARY_DIR}/test_tmp/suite/junit.xml)
set_tests_properties(MissionSuite PROPERTIES LABELS closed_loop)

# The run report in a real browser: Debian's Chromium driven by playwright-core (npm, installed
# by tools/install-deps into tests/browser/node_modules). Screenshots in test_tmp/browser.
find_program(NODE_EXECUTABLE node REQUIRED)
add_test(NAME ReportInBrowser
         COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_test.js
                 $<TARGET_FILE:crossbench> ${PROJECT_SOURCE_DIR}/worlds/narrow.yaml
                 ${PROJECT_BINARY_DIR}/test_tmp/browser)
set_tests_properties(ReportInBrowser PROPERTIES LABELS closed_loop TIMEOUT 300)
# The same on a run with SLAM, whose report draws the SLAM's path beside the odometry.
add_test(NAME ReportInBrowserWithSlam
         COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_test.js
                 $<TARGET_FILE:crossbench> ${PROJECT_SOURCE_DIR}/worlds/rubble.yaml
                 ${PROJECT_BINARY_DIR}/test_tmp/browser_slam)
set_tests_properties(ReportInBrowserWithSlam PROPERTIES LABELS closed_loop TIMEOUT 300)
