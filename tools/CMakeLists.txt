add_executable(quadtune-sim simulate/main.cpp)
target_link_libraries(quadtune-sim PRIVATE quadtune CLI11::CLI11)
add_executable(quadtune-tune tune/main.cpp)
target_link_libraries(quadtune-tune PRIVATE quadtune CLI11::CLI11)
