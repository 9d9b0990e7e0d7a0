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
option(DOCKPILOT_FUZZ "Build the libFuzzer targets (tests/fuzz) with ASan+UBSan, nothing else" OFF)

if(DOCKPILOT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DOCKPILOT_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Every library the targets link carries the coverage instrumentation and the sanitizers;
  # -fno-sanitize-recover makes UBSan findings crash, so libFuzzer stops and keeps the input.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # The fuzz build is a separate tree (build-fuzz/): the tests, benchmarks, CLI, trucksim and HMI
  # are the normal build's business and would only lengthen the clang build.
  set(DOCKPILOT_BUILD_TESTS OFF)
  set(DOCKPILOT_BUILD_BENCH OFF)
endif()

# Sanitizer builds (tools/sanitize.sh, docs/sanitizers.md), each in its own build tree:
#   address: AddressSanitizer (with LeakSanitizer) + UndefinedBehaviorSanitizer; UB aborts the
#            process (-fno-sanitize-recover), so a finding fails the test that ran into it.
#   thread:  ThreadSanitizer.
# Applied to every target (core, server, tools, tests, benchmarks) through the global options.
set(DOCKPILOT_SANITIZE "" CACHE STRING "Sanitizer build: address (ASan+UBSan), thread (TSan) or empty")
set_property(CACHE DOCKPILOT_SANITIZE PROPERTY STRINGS "" address thread)
if(DOCKPILOT_SANITIZE)
  if(DOCKPILOT_FUZZ)
    message(FATAL_ERROR "DOCKPILOT_FUZZ brings its own sanitizers: leave DOCKPILOT_SANITIZE empty")
  endif()
  if(DOCKPILOT_SANITIZE STREQUAL "address")
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
  elseif(DOCKPILOT_SANITIZE STREQUAL "thread")
    add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
    add_link_options(-fsanitize=thread)
  else()
    message(FATAL_ERROR "DOCKPILOT_SANITIZE=${DOCKPILOT_SANITIZE}: expected address or thread")
  endif()
endif()

# Warnings apply to our own targets only (third-party headers are included as SYSTEM).
set(DOCKPILOT_WARNINGS -Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# OMPL serves only the benchmark peers (tools/ompl_peers): on by default when it is installed.
find_package(ompl QUIET)
option(DOCKPILOT_WITH_OMPL "Build the OMPL peers of the planning benchmark" ${ompl_FOUND})

include(GNUInstallDirs)
add_subdirectory(core)
add_subdirectory(server)
add_subdirectory(server/can)
if(DOCKPILOT_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(server/trucksim)
add_subdirectory(tools)
add_subdirectory(web)
include(cmake/Install.cmake)

if(DOCKPILOT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(DOCKPILOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
