cmake_minimum_required(VERSION 3.20)
project(dockpilot VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(DOCKPILOT_BUILD_TESTS "Build the tests" ON)
option(DOCKPILOT_BUILD_BENCH "Build the Google Benchmarks" ON)

# Warnings apply to our own targets only (third-party headers are included as SYSTEM).
set(DOCKPILOT_WARNINGS -Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(core)
add_subdirectory(server)
add_subdirectory(server/can)
add_subdirectory(server/trucksim)
add_subdirectory(tools)
add_subdirectory(web)

if(DOCKPILOT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(DOCKPILOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
