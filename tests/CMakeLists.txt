# Tests mirror the source tree: tests/core/<family>/<Type>Test.cpp tests core/<family>/<Type>.
include(GoogleTest)
# Sanitizer builds (DOCKPILOT_SANITIZE, docs/sanitizers.md) run the tests several times slower:
# every test timeout below is multiplied by DOCKPILOT_TIMEOUT_SCALE (measured slowdowns: see the
# doc). Labels name the test families, so tools/sanitize.sh can pick them (ctest -L).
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
file(GLOB_RECURSE DOCKPILOT_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*Test.cpp)
add_executable(core_tests ${DOCKPILOT_CORE_TESTS})
target_link_libraries(core_tests PRIVATE dockpilot_core GTest::gtest GTest::gtest_main)
target_compile_options(core_tests PRIVATE ${DOCKPILOT_WARNINGS})
target_compile_definitions(core_tests PRIVATE DOCKPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${DOCKPILOT_T600} LABELS core)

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
  add_dependencies(io_tests dockpilot)
  gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${DOCKPILOT_T600} LABELS io)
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
  gtest_discover_tests(can_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${DOCKPILOT_T300} LABELS can)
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
  add_test(NAME hmi_fps COMMAND ${DOCKPILOT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/hmi_fps.mjs)
  # Both drive the truck and a browser: serial, so they neither share the cores with each other
  # nor measure frames per second while the other renders.
  set_tests_properties(hmi_e2e hmi_e2e_operator hmi_fps PROPERTIES ENVIRONMENT "${_hmi_env}"
                       TIMEOUT ${DOCKPILOT_T900} RUN_SERIAL TRUE LABELS hmi)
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
