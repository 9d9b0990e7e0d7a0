# libFuzzer targets (DOCKPILOT_FUZZ=ON, clang): one executable per parser, built with
# -fsanitize=fuzzer,address,undefined. tools/fuzz.sh builds them, assembles the seed corpora and
# runs them; the ctest tests here replay the seeds and every regression input once.
set(DOCKPILOT_FUZZ_TARGETS fuzz_http_router fuzz_json_bodies fuzz_foxglove fuzz_can_frame fuzz_dbc
                           fuzz_candump)
foreach(t ${DOCKPILOT_FUZZ_TARGETS})
  add_executable(${t} ${t}.cpp)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${t} PRIVATE ${DOCKPILOT_WARNINGS})
  target_compile_definitions(${t} PRIVATE DOCKPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # -runs=0: every file of the directory once, no fuzzing.
  set(_dir ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  add_test(NAME ${t}_regressions COMMAND ${t} -runs=0 ${_dir})
endforeach()
foreach(t fuzz_http_router fuzz_json_bodies fuzz_foxglove)
  target_link_libraries(${t} PRIVATE dockpilot_daemon)
endforeach()
foreach(t fuzz_can_frame fuzz_dbc fuzz_candump)
  target_link_libraries(${t} PRIVATE dockpilot_can)
endforeach()
