# dockpilot_core: the algorithms. Depends on Eigen and the standard library only.
file(GLOB_RECURSE DOCKPILOT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dockpilot_core STATIC ${DOCKPILOT_CORE_SOURCES})
target_include_directories(dockpilot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dockpilot_core PUBLIC Eigen3::Eigen)
target_compile_options(dockpilot_core PRIVATE ${DOCKPILOT_WARNINGS})
target_compile_features(dockpilot_core PUBLIC cxx_std_20)
