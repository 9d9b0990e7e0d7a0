# Google Benchmarks: one executable per source file, bench_<name>.
file(GLOB DOCKPILOT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${DOCKPILOT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dockpilot_core benchmark::benchmark benchmark::benchmark_main)
  target_compile_options(${name} PRIVATE ${DOCKPILOT_WARNINGS})
endforeach()
