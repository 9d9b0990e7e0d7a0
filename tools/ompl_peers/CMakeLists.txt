# dockpilot_ompl: OMPL's control planners set up on DockPilot's model and checker, as peers for
# the planning benchmark. OMPL stays out of core/ (core depends on Eigen and std only). Without
# OMPL (DOCKPILOT_WITH_OMPL=OFF) the library is a stub that reports the peers as unavailable.
if(NOT DOCKPILOT_WITH_OMPL)
  add_library(dockpilot_ompl STATIC OmplControlPeerStub.cpp)
  target_include_directories(dockpilot_ompl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dockpilot_ompl PUBLIC dockpilot_core)
  target_compile_options(dockpilot_ompl PRIVATE ${DOCKPILOT_WARNINGS})
  return()
endif()
find_package(ompl REQUIRED)
add_library(dockpilot_ompl STATIC OmplControlPeer.cpp)
target_include_directories(dockpilot_ompl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(dockpilot_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
# OMPL_LIBRARIES also names Boost libraries (serialization, ...) whose -dev packages we do not
# need: link libompl itself, which brings its own runtime dependencies.
find_library(DOCKPILOT_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
target_link_libraries(dockpilot_ompl PUBLIC dockpilot_core ${DOCKPILOT_OMPL_LIBRARY})
target_compile_options(dockpilot_ompl PRIVATE ${DOCKPILOT_WARNINGS})
