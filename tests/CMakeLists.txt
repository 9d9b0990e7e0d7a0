# Tests mirror the source tree: tests/core/<family>/<Type>Test.cpp tests core/<family>/<Type>.
include(GoogleTest)
# Sanitizer builds (DOCKPILOT_SANITIZE, docs/sanitizers.md) run the tests several times slower:
# every test timeout below is multiplied by DOCKPILOT_TIMEOUT_SCALE (measured slowdowns: see the
# doc). Labels name the test families, so tools/sanitize.sh can pick them (ctest -L), and the
# kinds (README.md, "Tests"): unit (in-process, fast: ctest -L unit), integration (real processes:
# dockpilotd, dockpilot-trucksim), cli (the dockpilot CLI as a process), timing (wall-clock
# assertions, run serially: RUN_SERIAL), hmi (a browser), slow (in-process but minutes long).
# Never name a label so that it contains daemon, can or integration: sanitize.sh selects by the
# regex 'daemon|can|integration'.
if(DOCKPILOT_SANITIZE STREQUAL "address")
  set(DOCKPILOT_TIMEOUT_SCALE 4)
elseif(DOCKPILOT_SANITIZE STREQUAL "thread")
  set(DOCKPILOT_TIMEOUT_SCALE 8)
else()
  set(DOCKPILOT_TIMEOUT_SCALE 1)
endif()
math(EXPR DOCKPILOT_T300 "300 * ${DOCKPILOT_TIMEOUT_SCALE}")
math(EXPR DOCKPILOT_T600 "600 * ${DOCKPILOT_TIMEOUT_SCALE}")
math(EXPR DOCKPILOT_T900 "900 * ${DOCKPILOT_TIMEOUT_SCALE}")

# dockpilot_discover(<target> <group> TIMEOUT <s> LABELS <label>... [FILTER <gtest filter>]
#                    [SERIAL]): gtest_discover_tests of the tests of <target> that FILTER selects,
# with every label. A test executable whose tests are of several kinds is discovered once per kind
# (disjoint filters). The labels are set by a script ctest includes after the discovered tests:
# gtest_discover_tests(PROPERTIES LABELS a;b) would split the list into property names.
function(dockpilot_discover target group)
  cmake_parse_arguments(A "SERIAL" "FILTER;TIMEOUT" "LABELS" ${ARGN})
  set(serial)
  if(A_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "${A_FILTER}"
                       TEST_LIST dockpilot_tests_${group} PROPERTIES TIMEOUT ${A_TIMEOUT} ${serial})
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${target}_${group}_labels.cmake")
  file(WRITE "${script}" "if(dockpilot_tests_${group})\n  set_tests_properties(\${dockpilot_tests_${group}} PROPERTIES LABELS \"${A_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
endfunction()
file(GLOB_RECURSE DOCKPILOT_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*Test.cpp)
add_executable(core_tests ${DOCKPILOT_CORE_TESTS})
target_link_libraries(core_tests PRIVATE dockpilot_core GTest::gtest GTest::gtest_main)
target_compile_options(core_tests PRIVATE ${DOCKPILOT_WARNINGS})
target_compile_definitions(core_tests PRIVATE DOCKPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# OnlineParkingSimulation/DynamicSuite: ten online parking scenes per instance, minutes in all.
set(_slow_core "OnlineParkingSimulation/DynamicSuite.*")
dockpilot_discover(core_tests core_unit FILTER "-${_slow_core}" TIMEOUT ${DOCKPILOT_T600}
                   LABELS core unit)
dockpilot_discover(core_tests core_slow FILTER "${_slow_core}" TIMEOUT ${DOCKPILOT_T600}
                   LABELS core slow)

file(GLOB_RECURSE DOCKPILOT_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*Test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cli/*Test.cpp)
if(DOCKPILOT_IO_TESTS)
  # expat: a real XML parser to check that the SVG output is well-formed.
  find_package(EXPAT REQUIRED)
  add_executable(io_tests ${DOCKPILOT_IO_TESTS})
  target_link_libraries(io_tests PRIVATE dockpilot_io GTest::gtest GTest::gtest_main EXPAT::EXPAT)
  target_compile_options(io_tests PRIVATE ${DOCKPILOT_WARNINGS})
  target_compile_definitions(io_tests PRIVATE DOCKPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             DOCKPILOT_CLI="$<TARGET_FILE:dockpilot>")
  # The OMPL rows' tests skip in a build without the peers (DOCKPILOT_WITH_OMPL=OFF).
  set_source_files_properties(cli/BenchClrrtCliTest.cpp cli/BenchPlanCliTest.cpp PROPERTIES
                              COMPILE_DEFINITIONS DOCKPILOT_WITH_OMPL=$<BOOL:${DOCKPILOT_WITH_OMPL}>)
  add_dependencies(io_tests dockpilot)
  # tests/cli: the suites that run the dockpilot CLI as a process.
  set(_cli "*Cli.*:ParkingSample.*")
  dockpilot_discover(io_tests io_unit FILTER "-${_cli}" TIMEOUT ${DOCKPILOT_T600} LABELS io unit)
  dockpilot_discover(io_tests io_cli FILTER "${_cli}" TIMEOUT ${DOCKPILOT_T600} LABELS io cli)
endif()

# CAN message set, transports, candump log and the simulated truck (tests/can). The process tests
# start the real dockpilot-trucksim (DOCKPILOT_TRUCKSIM).
if(TARGET dockpilot_can)
  # The trucksim process helper shared by can_tests and daemon_integration_tests (tests/support).
  add_library(dockpilot_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/TruckSimProcess.cpp)
  target_include_directories(dockpilot_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(dockpilot_test_support PUBLIC GTest::gtest)  # Eventually.hpp
  target_compile_options(dockpilot_test_support PRIVATE ${DOCKPILOT_WARNINGS})
  target_compile_definitions(dockpilot_test_support
                             PRIVATE DOCKPILOT_TRUCKSIM="$<TARGET_FILE:dockpilot-trucksim>")
  add_dependencies(dockpilot_test_support dockpilot-trucksim)

  file(GLOB DOCKPILOT_CAN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/can/*Test.cpp)
  add_executable(can_tests ${DOCKPILOT_CAN_TESTS})
  target_link_libraries(can_tests PRIVATE dockpilot_can dockpilot_trucksim dockpilot_test_support
                        GTest::gtest GTest::gtest_main)
  target_compile_options(can_tests PRIVATE ${DOCKPILOT_WARNINGS})
  target_compile_definitions(can_tests PRIVATE DOCKPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             DOCKPILOT_TRUCKSIM="$<TARGET_FILE:dockpilot-trucksim>")
  add_dependencies(can_tests dockpilot-trucksim)
  # TruckSimProcess.*: the real dockpilot-trucksim process. Timing (wall-clock assertions, see
  # WALLCLOCK in tools/sanitize.sh): its 100 Hz feedback rate, and PiMutex's real-time waiter.
  set(_can_timing "TruckSimProcess.FeedbackAt100Hz*:PiMutex.*")
  dockpilot_discover(can_tests can_unit FILTER "-TruckSimProcess.*:${_can_timing}"
                     TIMEOUT ${DOCKPILOT_T300} LABELS can unit)
  dockpilot_discover(can_tests can_process FILTER "TruckSimProcess.*-${_can_timing}"
                     TIMEOUT ${DOCKPILOT_T300} LABELS can integration)
  dockpilot_discover(can_tests can_timing FILTER "${_can_timing}" TIMEOUT ${DOCKPILOT_T300}
                     LABELS can timing SERIAL)
endif()

add_subdirectory(server)

# The browser HMI end to end (tests/web): headless Debian chromium via playwright-core against the
# real dockpilotd with the simulated truck; screenshots in build/test-artifacts/hmi. hmi_fps prints
# the map's frames per second with a 2000-node tree and 20 Hz telemetry.
find_program(DOCKPILOT_NODE node)
if(DOCKPILOT_NODE AND TARGET hmi)
  set(_hmi_env "DOCKPILOTD=$<TARGET_FILE:dockpilotd>"
               "DOCKPILOT_ARTIFACTS=${CMAKE_BINARY_DIR}/test-artifacts/hmi")
  add_test(NAME hmi_e2e COMMAND ${DOCKPILOT_NODE} --test --test-reporter=spec
                                ${CMAKE_CURRENT_SOURCE_DIR}/web/hmi.e2e.test.mjs)
  add_test(NAME hmi_e2e_operator COMMAND ${DOCKPILOT_NODE} --test --test-reporter=spec
                                         ${CMAKE_CURRENT_SOURCE_DIR}/web/hmi_operator.e2e.test.mjs)
  add_test(NAME hmi_e2e_choice COMMAND ${DOCKPILOT_NODE} --test --test-reporter=spec
                                       ${CMAKE_CURRENT_SOURCE_DIR}/web/hmi_choice.e2e.test.mjs)
  add_test(NAME hmi_fps COMMAND ${DOCKPILOT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/hmi_fps.mjs)
  # Both drive the truck and a browser: serial, so they neither share the cores with each other
  # nor measure frames per second while the other renders.
  set_tests_properties(hmi_e2e hmi_e2e_operator hmi_e2e_choice hmi_fps PROPERTIES ENVIRONMENT "${_hmi_env}"
                       TIMEOUT ${DOCKPILOT_T900} RUN_SERIAL TRUE LABELS hmi)
  set_tests_properties(hmi_fps PROPERTIES LABELS "hmi;timing")  # frames per second
  # The real daemon's answers against api/openapi.yaml (docs/api.md): no browser, drives the
  # simulated truck briefly.
  # It reads the description through @redocly/cli 2, which needs Node >= 20.19.
  execute_process(COMMAND ${DOCKPILOT_NODE} --version OUTPUT_VARIABLE _node_version
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX REPLACE "^v" "" _node_version "${_node_version}")
  if(_node_version VERSION_GREATER_EQUAL 20.19)
    add_test(NAME api_conformance COMMAND ${DOCKPILOT_NODE} --test --test-reporter=spec
                                          ${CMAKE_CURRENT_SOURCE_DIR}/web/api_conformance.test.mjs)
    set_tests_properties(api_conformance PROPERTIES ENVIRONMENT "${_hmi_env}"
                         TIMEOUT ${DOCKPILOT_T900} LABELS "api;integration")
  else()
    message(WARNING "node ${_node_version} < 20.19 (@redocly/cli 2): api_conformance not registered")
  endif()
else()
  message(WARNING "node or the hmi target missing: the HMI end-to-end tests are not registered")
endif()

# The installed tree on its own (tests/install/install_test.sh, docs/install.md): installs into a
# temporary prefix, moves it, hides the source and build trees, runs the installed CLI and daemon.
# Needs the HMI in the prefix (the daemon's / is checked), so only with the hmi target.
if(TARGET hmi)
  add_test(NAME install_prefix COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                                       ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_prefix PROPERTIES TIMEOUT ${DOCKPILOT_T300} LABELS install)
endif()
