# libFuzzer targets (LASS_FUZZ=ON, clang++; docs/fuzzing.md). The libraries are already built
# with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt); these link libFuzzer.
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE lass_api)

add_executable(fuzz_http fuzz_http.cpp)
target_link_libraries(fuzz_http PRIVATE lass_server)

foreach(target fuzz_scenario fuzz_http)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
