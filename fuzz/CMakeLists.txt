#libFuzzer targets, built by the `fuzz` preset(clang, -fsanitize = fuzzer + ASan +
#UBSan).ctest runs each for a bounded time from the seed corpus(examples /, the report
#fixtures); a crash, leak, timeout or unexpected exception fails the test and leaves the
#reproducer in the build directory.
set(QUADTUNE_FUZZ_SECONDS 60 CACHE STRING "seconds each fuzz target runs under ctest")
foreach(target config report mission)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE quadtune)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_include_directories(${target}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${target}-corpus)
  add_test(NAME fuzz-${target}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:${target}_fuzzer> -max_total_time=${QUADTUNE_FUZZ_SECONDS}
                   -timeout=10 -rss_limit_mb=2048 -max_len=70000 -print_final_stats=1
                   ${corpus})
  set_tests_properties(fuzz-${target} PROPERTIES TIMEOUT 900)
endforeach()
#Seeds : the example configs and the report fixtures(copied, so the fuzzer may add to them).
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/config-corpus ${CMAKE_CURRENT_BINARY_DIR}/report-corpus
     ${CMAKE_CURRENT_BINARY_DIR}/mission-corpus)
file(GLOB config_seeds ${PROJECT_SOURCE_DIR}/examples/*.json ${PROJECT_SOURCE_DIR}/fuzz/seeds/config/*.json)
file(GLOB report_seeds ${PROJECT_SOURCE_DIR}/tests/fixtures/report/*.json
                       ${PROJECT_SOURCE_DIR}/fuzz/seeds/report/*.csv)
file(COPY ${config_seeds} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/config-corpus)
file(COPY ${report_seeds} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/report-corpus)
# Missions: the examples, the config seeds and one seed per signal type, law and option.
file(GLOB mission_seeds ${PROJECT_SOURCE_DIR}/examples/*.json ${PROJECT_SOURCE_DIR}/fuzz/seeds/config/*.json
                        ${PROJECT_SOURCE_DIR}/fuzz/seeds/mission/*.json)
file(COPY ${mission_seeds} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/mission-corpus)
