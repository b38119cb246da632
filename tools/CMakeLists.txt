find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE CROSSBENCH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CROSSBENCH_GIT_COMMIT)
  set(CROSSBENCH_GIT_COMMIT "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type_upper)
set(CROSSBENCH_BUILD_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type_upper}}")
string(STRIP "${CROSSBENCH_BUILD_FLAGS}" CROSSBENCH_BUILD_FLAGS)
configure_file(build_info.hpp.in ${PROJECT_BINARY_DIR}/generated/tools/build_info.hpp @ONLY)

# The report page's template, carried by the binary (tools/report/embed.cmake).
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/generated/report_assets.hpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${PROJECT_BINARY_DIR}/generated/report_assets.hpp
          -DHTML=${CMAKE_CURRENT_SOURCE_DIR}/report/report.html
          -DJS=${CMAKE_CURRENT_SOURCE_DIR}/report/report.js -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed.cmake
  DEPENDS report/report.html report/report.js report/embed.cmake
  COMMENT "Embedding the report page")
# three.js for the report's 3D view: Debian's libjs-three, copied beside each report.
set(CROSSBENCH_THREE_JS_DIR /usr/share/javascript/three CACHE PATH "three.min.js and examples/js/ of libjs-three")

# Everything the CLI does, as a library so that tests drive the same code.
add_library(crossbench_tools
  eval_command.cpp
  expectations.cpp
  fault_report.cpp
  go_to_goal.cpp
  map_pictures.cpp
  map_truth.cpp
  optimal_path.cpp
  picture_drawing.cpp
  point_cloud_file.cpp
  preview_command.cpp
  progress.cpp
  provenance.cpp
  run_command.cpp
  run_record.cpp
  run_report.cpp
  scan_command.cpp
  start_scan.cpp
  suite_command.cpp
  sweep_command.cpp
  trajectory_eval.cpp
  validate_command.cpp
  scenario/overrides.cpp
  scenario/scenario.cpp
  scenario/yaml_reader.cpp
  ${PROJECT_BINARY_DIR}/generated/report_assets.hpp
)
set_source_files_properties(run_report.cpp PROPERTIES
  COMPILE_DEFINITIONS "CROSSBENCH_THREE_JS_DIR=\"${CROSSBENCH_THREE_JS_DIR}\"")
target_include_directories(crossbench_tools PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(crossbench_tools
  PUBLIC crossbench_sim crossbench_mapping crossbench_navigation yaml-cpp
  PRIVATE crossbench_warnings nlohmann_json::nlohmann_json)

add_executable(crossbench cli/main.cpp)
target_link_libraries(crossbench PRIVATE crossbench_tools crossbench_warnings)

add_subdirectory(bench)
