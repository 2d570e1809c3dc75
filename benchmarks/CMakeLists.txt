find_package(benchmark REQUIRED)
add_executable(quadtune-benchmarks closed_loop_benchmark.cpp handwritten_baseline.cpp)
target_link_libraries(quadtune-benchmarks PRIVATE quadtune benchmark::benchmark)
