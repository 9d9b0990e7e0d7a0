# dockpilot_can: the CAN message set (api/can/dockpilot.dbc) as a codec, the SocketCAN and datagram
# transports on Boost.Asio, and the candump log. Used by the daemon and dockpilot-trucksim.
find_package(Boost 1.74 REQUIRED)
file(GLOB DOCKPILOT_CAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dockpilot_can STATIC ${DOCKPILOT_CAN_SOURCES})
target_include_directories(dockpilot_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dockpilot_can PUBLIC Boost::headers Threads::Threads)
target_compile_options(dockpilot_can PRIVATE ${DOCKPILOT_WARNINGS})
target_compile_features(dockpilot_can PUBLIC cxx_std_20)
