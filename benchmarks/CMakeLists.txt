# quadtune-bench, the batch comparison of controllers: a tool, always built.
add_executable(quadtune-bench bench_main.cpp)
# `mpirun -np N quadtune-bench` spreads the flights over N ranks when MPI is found.
target_link_libraries(quadtune-bench PRIVATE quadtune-mpi-support quadtune-tool-support)

# Throughput micro-benchmarks (printed, never asserted).
if(QUADTUNE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(quadtune-benchmarks closed_loop_benchmark.cpp handwritten_baseline.cpp
                                     linear_benchmark.cpp)
  target_link_libraries(quadtune-benchmarks PRIVATE quadtune benchmark::benchmark)
  # kernel_gradient/ flies the internal gradient-flight interface (lib/src/tune/gradient_flight.hpp).
  target_include_directories(quadtune-benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  # The hand-written loop as a whole process: the yardstick for quadtune-sim's whole run.
  add_executable(quadtune-handwritten handwritten_main.cpp handwritten_baseline.cpp)
  if(QUADTUNE_BUILD_TESTS)
    # Its one option, --gains-as-data: anything else is refused with exit 2, nothing on stdout.
    add_test(NAME handwritten-refuses-unknown-argument
             COMMAND sh -c [=[out=$("$0" --gains 2>/dev/null); test $? -eq 2 && test -z "$out"]=]
                     $<TARGET_FILE:quadtune-handwritten>)
  endif()
  add_executable(quadtune-tune-benchmark tune_benchmark.cpp)
  target_link_libraries(quadtune-tune-benchmark PRIVATE quadtune)
endif()
