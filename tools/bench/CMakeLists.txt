find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET_BENCH REQUIRED IMPORTED_TARGET bullet)

# Benchmarks may link any dependency for their baselines (DESIGN.md).
add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE crossbench_sim crossbench_warnings benchmark::benchmark PkgConfig::BULLET_BENCH)
target_compile_definitions(physics_bench PRIVATE CROSSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_package(embree 3 REQUIRED)
add_executable(laser_bench laser_bench.cpp)
target_link_libraries(laser_bench PRIVATE crossbench_sim crossbench_warnings benchmark::benchmark embree)
target_compile_definitions(laser_bench PRIVATE CROSSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# OctoMap is the peer baseline of the map benchmark only (Debian's liboctomap-dev).
find_package(octomap REQUIRED)
add_executable(map_bench map_bench.cpp)
target_include_directories(map_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(map_bench PRIVATE crossbench_sim crossbench_mapping crossbench_warnings benchmark::benchmark ${OCTOMAP_LIBRARIES})
target_compile_definitions(map_bench PRIVATE CROSSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The whole closed loop, as `crossbench run` does it.
find_package(nlohmann_json 3 REQUIRED)
add_executable(mission_bench mission_bench.cpp)
target_link_libraries(mission_bench PRIVATE crossbench_tools crossbench_warnings benchmark::benchmark nlohmann_json::nlohmann_json)
target_compile_definitions(mission_bench PRIVATE CROSSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Surfel registration beside PCL's ICP, GICP and NDT on the same pair of simulated scans.
add_executable(registration_bench registration_bench.cpp)
target_include_directories(registration_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(registration_bench PRIVATE crossbench_tools crossbench_warnings benchmark::benchmark ${OCTOMAP_LIBRARIES})
target_compile_definitions(registration_bench PRIVATE CROSSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Scan-to-map odometry on one simulated sequence: surfel registration beside PCL's methods.
add_executable(sequence_bench sequence_bench.cpp)
target_link_libraries(sequence_bench PRIVATE crossbench_tools crossbench_warnings benchmark::benchmark)
target_compile_definitions(sequence_bench PRIVATE CROSSBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The stages of one navigator plan; the cell-by-cell crossability is the sweep's baseline.
add_executable(planning_bench planning_bench.cpp)
target_link_libraries(planning_bench PRIVATE crossbench_navigation crossbench_warnings benchmark::benchmark)
