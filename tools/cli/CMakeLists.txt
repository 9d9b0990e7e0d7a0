# dockpilot: the command line (simulate, plan, bench, generate, render, ...). One source per
# subcommand; main.cpp dispatches.
file(GLOB DOCKPILOT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dockpilot ${DOCKPILOT_CLI_SOURCES})
target_link_libraries(dockpilot PRIVATE dockpilot_core dockpilot_io dockpilot_ompl Threads::Threads)
target_compile_options(dockpilot PRIVATE ${DOCKPILOT_WARNINGS})
