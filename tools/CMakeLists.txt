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

# Files the binary carries (tools/embed_files.cmake): the report page and the scenario
# templates of `crossbench new`.
set(CROSSBENCH_EMBEDDED
  kReportHtml=report/report.html kReportJs=report/report.js
  kTemplateFlat=templates/flat.yaml kTemplatePlanetary=templates/planetary.yaml
  kTemplateLab=templates/lab.yaml kTemplateRubble=templates/rubble.yaml)
set(_embed_entries "")
set(_embed_files "")
foreach(entry IN LISTS CROSSBENCH_EMBEDDED)
  string(FIND "${entry}" "=" _eq)
  math(EXPR _start "${_eq} + 1")
  string(SUBSTRING "${entry}" 0 ${_eq} _name)
  string(SUBSTRING "${entry}" ${_start} -1 _file)
  list(APPEND _embed_entries "${_name}=${CMAKE_CURRENT_SOURCE_DIR}/${_file}")
  list(APPEND _embed_files ${_file})
endforeach()
string(REPLACE ";" "\\;" _embed_arg "${_embed_entries}")
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/generated/embedded_files.hpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${PROJECT_BINARY_DIR}/generated/embedded_files.hpp
          "-DENTRIES=${_embed_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_files.cmake
  DEPENDS ${_embed_files} embed_files.cmake
  COMMENT "Embedding the report page and the scenario templates")
# three.js for the report's 3D view: Debian's libjs-three, copied beside each report.
set(CROSSBENCH_THREE_JS_DIR /usr/share/javascript/three CACHE PATH "three.min.js and examples/js/ of libjs-three")

# Everything the CLI does, as a library so that tests drive the same code.
add_library(crossbench_tools
  calibrate_command.cpp
  eval_command.cpp
  expectations.cpp
  fault_report.cpp
  go_to_goal.cpp
  map_pictures.cpp
  map_truth.cpp
  navigator_setup.cpp
  new_command.cpp
  optimal_path.cpp
  picture_drawing.cpp
  point_cloud_file.cpp
  preview_command.cpp
  prior_map.cpp
  progress.cpp
  provenance.cpp
  run_command.cpp
  run_record.cpp
  run_report.cpp
  scan_command.cpp
  scenario_world.cpp
  start_scan.cpp
  suite_command.cpp
  sweep_command.cpp
  trajectory_eval.cpp
  validate_command.cpp
  scenario/overrides.cpp
  scenario/scenario.cpp
  scenario/yaml_reader.cpp
  ${PROJECT_BINARY_DIR}/generated/embedded_files.hpp
)
set_source_files_properties(new_command.cpp PROPERTIES
  COMPILE_DEFINITIONS "CROSSBENCH_ROVER_URDF=\"${PROJECT_SOURCE_DIR}/robot/models/field_rover.urdf\"")
set_source_files_properties(run_report.cpp PROPERTIES
  COMPILE_DEFINITIONS "CROSSBENCH_THREE_JS_DIR=\"${CROSSBENCH_THREE_JS_DIR}\"")
target_include_directories(crossbench_tools PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(crossbench_tools
  PUBLIC crossbench_sim crossbench_mapping crossbench_navigation yaml-cpp
  PRIVATE crossbench_warnings nlohmann_json::nlohmann_json)

add_executable(crossbench cli/main.cpp)
target_link_libraries(crossbench PRIVATE crossbench_tools crossbench_warnings)

add_subdirectory(bench)
