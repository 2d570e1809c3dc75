# A project of your own that uses quadtune as a library (README "Use as a library"):
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<quadtune prefix>
cmake_minimum_required(VERSION 3.25)
project(quadtune_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(quadtune 0.1 CONFIG REQUIRED)
add_executable(hover_margins hover_margins.cpp)
target_link_libraries(hover_margins PRIVATE quadtune::quadtune)
