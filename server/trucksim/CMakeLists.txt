# dockpilot-trucksim: the simulated truck on the CAN bus. The TruckSim logic is a library so that
# can_tests can drive it in simulated time as well as through the real process.
add_library(dockpilot_trucksim STATIC TruckSim.cpp)
target_include_directories(dockpilot_trucksim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dockpilot_trucksim PUBLIC dockpilot_core dockpilot_can)
target_compile_options(dockpilot_trucksim PRIVATE ${DOCKPILOT_WARNINGS})

add_executable(dockpilot-trucksim main.cpp)
target_link_libraries(dockpilot-trucksim PRIVATE dockpilot_trucksim)
target_compile_options(dockpilot-trucksim PRIVATE ${DOCKPILOT_WARNINGS})
