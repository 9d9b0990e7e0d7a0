# daemon_tests: dockpilotd's parts without a socket (router, store, migrations, validation,
# the App's routes). daemon_integration_tests: starts the real dockpilotd binary on loopback.
file(GLOB DOCKPILOT_DAEMON_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*Test.cpp)
add_executable(daemon_tests ${DOCKPILOT_DAEMON_UNIT_TESTS})
target_link_libraries(daemon_tests PRIVATE dockpilot_daemon GTest::gtest GTest::gtest_main)
target_include_directories(daemon_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # Eventually.hpp
target_compile_options(daemon_tests PRIVATE ${DOCKPILOT_WARNINGS})
target_compile_definitions(daemon_tests PRIVATE DOCKPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dockpilot_discover(daemon_tests daemon_unit TIMEOUT ${DOCKPILOT_T300} LABELS daemon unit)

file(GLOB DOCKPILOT_DAEMON_IT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
add_executable(daemon_integration_tests ${DOCKPILOT_DAEMON_IT_SOURCES})
target_link_libraries(daemon_integration_tests PRIVATE dockpilot_asio dockpilot_can
                      dockpilot_test_support nlohmann_json::nlohmann_json GTest::gtest
                      GTest::gtest_main)
target_include_directories(daemon_integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/integration)
target_compile_options(daemon_integration_tests PRIVATE ${DOCKPILOT_WARNINGS})
target_compile_definitions(daemon_integration_tests PRIVATE DOCKPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DOCKPILOTD="$<TARGET_FILE:dockpilotd>"
                           DOCKPILOT_TRUCKSIM="$<TARGET_FILE:dockpilot-trucksim>")
add_dependencies(daemon_integration_tests dockpilotd dockpilot-trucksim)
# Timing (wall-clock assertions, WALLCLOCK in tools/sanitize.sh): CanRun.* (stop latencies,
# frame periods on the bus) and OnlineReplanning.* (a verdict within 1 s of wall clock), serially.
set(_it_timing "CanRun.*:OnlineReplanning.*")
dockpilot_discover(daemon_integration_tests it FILTER "-${_it_timing}" TIMEOUT ${DOCKPILOT_T300}
                   LABELS integration)
dockpilot_discover(daemon_integration_tests it_timing FILTER "${_it_timing}"
                   TIMEOUT ${DOCKPILOT_T300} LABELS integration timing SERIAL)

# The scenario harness (tools/harness/drive_scenario.py, also docker/compose.yaml's harness
# service) against a real dockpilotd on a loopback port with a temporary database.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME harness_drive_scenario
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/harness/drive_scenario.py
                 --daemon $<TARGET_FILE:dockpilotd>)
set_tests_properties(harness_drive_scenario PROPERTIES TIMEOUT ${DOCKPILOT_T300} LABELS integration)

# The soak and fault test (issue 14 item 6), short version: tools/bench/daemon_soak.py for 150 s
# against the real dockpilotd and dockpilot-trucksim on the datagram CAN transport (runs with
# injected CAN faults and emergency stops, latches reset, plans, 20 WebSocket clients, pushed
# objects, malformed requests); exits non-zero when a check fails (daemon death, 5xx, a fault
# that did not stop the run, deadline misses not explained by the machine, RSS growth > 20 %,
# PRAGMA integrity_check). The 30-minute run and its figures: docs/daemon.md.
add_test(NAME daemon_soak_short
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/bench/daemon_soak.py
                 --daemon $<TARGET_FILE:dockpilotd> --trucksim $<TARGET_FILE:dockpilot-trucksim>
                 --seconds 150)
math(EXPR DOCKPILOT_SOAK_TIMEOUT "420 * ${DOCKPILOT_TIMEOUT_SCALE}")
set_tests_properties(daemon_soak_short PROPERTIES TIMEOUT ${DOCKPILOT_SOAK_TIMEOUT} RUN_SERIAL TRUE
                     LABELS "integration;soak;timing")
