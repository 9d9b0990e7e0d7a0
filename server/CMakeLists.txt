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
# The selector file shipped with the repository (data/selector_v1.json) is found from the source
# tree unless DOCKPILOT_SELECTOR names another.
set_source_files_properties(io/SelectorJson.cpp PROPERTIES COMPILE_DEFINITIONS
                            DOCKPILOT_SOURCE_DIR_IO="${PROJECT_SOURCE_DIR}")
