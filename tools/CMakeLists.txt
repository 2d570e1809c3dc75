add_executable(quadtune-sim simulate/main.cpp)
target_link_libraries(quadtune-sim PRIVATE quadtune CLI11::CLI11)
add_executable(quadtune-tune tune/main.cpp)
target_link_libraries(quadtune-tune PRIVATE quadtune CLI11::CLI11)
add_executable(quadtune-linearize linearize/main.cpp)
target_link_libraries(quadtune-linearize PRIVATE quadtune CLI11::CLI11)
add_executable(quadtune-report report/main.cpp report/document.cpp report/sections.cpp
                               report/svg_plot.cpp)
target_link_libraries(quadtune-report PRIVATE quadtune CLI11::CLI11)
