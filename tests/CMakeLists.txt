find_package(GTest REQUIRED)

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
