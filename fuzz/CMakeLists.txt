# Fuzz targets (issue 9): built only with -DTRICERT_FUZZ=ON and clang (libFuzzer), in a
# build tree of their own where every library is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt).
#   fuzz_scenario: the scenario reader, seeded with the shipped scenarios
#   fuzz_cli:      the command line's parsing, seeded with fuzz/seeds/cli
# CTest runs each for TRICERT_FUZZ_SECONDS (default 30); the long run is documented in
# the README.
set(TRICERT_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs under ctest")
set(TRICERT_FUZZ_RUNS -1 CACHE STRING "Inputs each fuzz target runs under ctest (-1: until the time limit)")

add_executable(tricert_fuzz_scenario fuzz_scenario.cc)
target_link_libraries(tricert_fuzz_scenario PRIVATE tricert_sim)
add_executable(tricert_fuzz_cli fuzz_cli.cc)
target_link_libraries(tricert_fuzz_cli PRIVATE tricert_cli)
foreach(t tricert_fuzz_scenario tricert_fuzz_cli)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

# Corpora live in the build tree (the fuzzer adds to them); seeds come from the repository.
set(_corpus ${CMAKE_BINARY_DIR}/fuzz-corpus)
file(MAKE_DIRECTORY ${_corpus}/scenario ${_corpus}/cli ${CMAKE_BINARY_DIR}/fuzz-artifacts)
file(GLOB _scenario_seeds ${CMAKE_SOURCE_DIR}/scenarios/*.toml)
file(COPY ${_scenario_seeds} DESTINATION ${_corpus}/scenario-seeds)
add_test(NAME fuzz_scenario
         COMMAND tricert_fuzz_scenario -max_total_time=${TRICERT_FUZZ_SECONDS} -runs=${TRICERT_FUZZ_RUNS}
                 -max_len=65536 -timeout=10 -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz-artifacts/scenario- -rss_limit_mb=2048 -print_final_stats=1
                 ${_corpus}/scenario ${_corpus}/scenario-seeds)
add_test(NAME fuzz_cli
         COMMAND tricert_fuzz_cli -max_total_time=${TRICERT_FUZZ_SECONDS} -runs=${TRICERT_FUZZ_RUNS}
                 -max_len=2048 -timeout=10 -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz-artifacts/cli- -rss_limit_mb=2048 -print_final_stats=1
                 ${_corpus}/cli ${CMAKE_SOURCE_DIR}/fuzz/seeds/cli)
set_tests_properties(fuzz_scenario fuzz_cli PROPERTIES WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
