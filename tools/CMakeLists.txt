add_executable(quadtune-sim simulate/main.cpp)
target_link_libraries(quadtune-sim PRIVATE quadtune CLI11::CLI11)
