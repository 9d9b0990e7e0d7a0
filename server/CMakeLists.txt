# dockpilot_io: the edge. JSON codecs, loading and validating input, shared by the CLI and the
# daemon. Depends on core/, never the reverse.
file(GLOB_RECURSE DOCKPILOT_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
if(DOCKPILOT_IO_SOURCES)
  add_library(dockpilot_io STATIC ${DOCKPILOT_IO_SOURCES})
  target_compile_options(dockpilot_io PRIVATE ${DOCKPILOT_WARNINGS})
  set(_scope PUBLIC)
else()
  add_library(dockpilot_io INTERFACE)
  set(_scope INTERFACE)
endif()
target_include_directories(dockpilot_io ${_scope} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dockpilot_io ${_scope} dockpilot_core nlohmann_json::nlohmann_json)
add_subdirectory(daemon)
# Data files (data/selector_v1.json, web/dist, default scenes) are found at run time by
# io::data_dir(): in a build tree through this marker, which names the checkout; an installed
# prefix has them in share/dockpilot. Nothing source-specific is compiled into the binaries.
file(WRITE ${CMAKE_BINARY_DIR}/dockpilot-source-dir "${PROJECT_SOURCE_DIR}\n")
