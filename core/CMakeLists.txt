# dockpilot_core: the algorithms. Depends on Eigen and the standard library only. Installed with
# its headers (include/dockpilot/<family>/) and exported as dockpilot::core (cmake/Install.cmake).
file(GLOB_RECURSE DOCKPILOT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dockpilot_core STATIC ${DOCKPILOT_CORE_SOURCES})
add_library(dockpilot::core ALIAS dockpilot_core)
set_target_properties(dockpilot_core PROPERTIES EXPORT_NAME core OUTPUT_NAME dockpilot_core)
target_include_directories(dockpilot_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dockpilot_core PUBLIC Eigen3::Eigen)
target_compile_options(dockpilot_core PRIVATE ${DOCKPILOT_WARNINGS})
target_compile_features(dockpilot_core PUBLIC cxx_std_20)
