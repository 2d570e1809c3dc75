find_package(Catch2 2 REQUIRED)
include(Catch)
file(GLOB QUADTUNE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The benchmarks' hand-written loop, held to the library's mission (handwritten_yardstick_test).
add_executable(quadtune-tests main.cpp ${QUADTUNE_TESTS}
                              ${PROJECT_SOURCE_DIR}/benchmarks/handwritten_baseline.cpp)
target_include_directories(quadtune-tests PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
target_link_libraries(quadtune-tests PRIVATE quadtune Catch2::Catch2)
# The internal gradient-flight interface (lib/src/tune/gradient_flight.hpp) for the kernel test.
target_include_directories(quadtune-tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
if(QUADTUNE_GRADIENT_KERNELS)
  target_compile_definitions(quadtune-tests PRIVATE QUADTUNE_GRADIENT_KERNELS)
endif()
target_compile_definitions(quadtune-tests PRIVATE
  QUADTUNE_SIM_BINARY="$<TARGET_FILE:quadtune-sim>"
  QUADTUNE_TUNE_BINARY="$<TARGET_FILE:quadtune-tune>"
  QUADTUNE_LINEARIZE_BINARY="$<TARGET_FILE:quadtune-linearize>"
  QUADTUNE_REPORT_BINARY="$<TARGET_FILE:quadtune-report>"
  QUADTUNE_BENCH_BINARY="$<TARGET_FILE:quadtune-bench>"
  QUADTUNE_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  QUADTUNE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
add_dependencies(quadtune-tests quadtune-sim quadtune-tune quadtune-linearize quadtune-report
                 quadtune-bench)
# Tests tagged [long] assert an optimizer's outcome after a long run (hundreds of missions);
# the code they run is covered by shorter tests, so the sanitizer preset skips their label
# (CMakePresets.json) and the release preset runs them.
catch_discover_tests(quadtune-tests TEST_SPEC "~[long]" TEST_LIST quadtune_tests)
catch_discover_tests(quadtune-tests TEST_SPEC "[long]" TEST_LIST quadtune_long_tests
                     PROPERTIES LABELS long)
