# dockpilotd: the service daemon. dockpilot_asio holds the compiled Asio/Beast implementation
# (one TU), dockpilot_daemon everything else, so tests link the same code as the binary.
find_package(Boost 1.74 REQUIRED)
find_package(SQLiteCpp REQUIRED)
find_package(spdlog REQUIRED)
# HTTPS/WSS (Beast ssl_stream over Asio's OpenSSL binding) and the SHA-256 of hashed tokens:
# Debian's libssl-dev (tools/bootstrap.sh).
find_package(OpenSSL REQUIRED)

add_library(dockpilot_asio STATIC AsioImpl.cpp)
target_compile_definitions(dockpilot_asio PUBLIC BOOST_ASIO_SEPARATE_COMPILATION
                                                 BOOST_BEAST_SEPARATE_COMPILATION)
target_link_libraries(dockpilot_asio PUBLIC Boost::boost Threads::Threads OpenSSL::SSL
                                            OpenSSL::Crypto)

file(GLOB DOCKPILOT_DAEMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM DOCKPILOT_DAEMON_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/AsioImpl.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(dockpilot_daemon STATIC ${DOCKPILOT_DAEMON_SOURCES})
target_include_directories(dockpilot_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dockpilot_daemon PUBLIC dockpilot_core dockpilot_io dockpilot_can dockpilot_asio
                      nlohmann_json::nlohmann_json
                      SQLiteCpp spdlog::spdlog)
target_compile_options(dockpilot_daemon PRIVATE ${DOCKPILOT_WARNINGS})

add_executable(dockpilotd main.cpp)
target_link_libraries(dockpilotd PRIVATE dockpilot_daemon)
target_compile_options(dockpilotd PRIVATE ${DOCKPILOT_WARNINGS})
