cmake_minimum_required(VERSION 3.25)
project(crossbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings are errors for project code only; dependencies come in as SYSTEM includes.
add_library(crossbench_warnings INTERFACE)
target_compile_options(crossbench_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(robot)
add_subdirectory(sim)
add_subdirectory(mapping)
add_subdirectory(navigation)
add_subdirectory(tools)
add_subdirectory(tests)
