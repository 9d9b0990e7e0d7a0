# A project outside DockPilot using the installed core library (tests/install/install_test.sh):
# find_package(dockpilot) with CMAKE_PREFIX_PATH set to the install prefix.
cmake_minimum_required(VERSION 3.20)
project(dockpilot_consumer LANGUAGES CXX)
find_package(dockpilot 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dockpilot::core)
