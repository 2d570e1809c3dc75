# What the tools and quadtune-bench share at their edge (exit codes, the signal policy, strict
# command-line checks, mission and robust options, the progress line): one small target.
add_library(quadtune-tool-support INTERFACE)
target_include_directories(quadtune-tool-support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadtune-tool-support INTERFACE quadtune CLI11::CLI11)

add_executable(quadtune-sim simulate/main.cpp)
target_link_libraries(quadtune-sim PRIVATE quadtune-tool-support)
add_executable(quadtune-tune tune/main.cpp)
target_link_libraries(quadtune-tune PRIVATE quadtune-tool-support)
add_executable(quadtune-linearize linearize/main.cpp)
target_link_libraries(quadtune-linearize PRIVATE quadtune-tool-support)
add_executable(quadtune-report report/main.cpp report/document.cpp report/sections.cpp
                               report/svg_plot.cpp)
target_link_libraries(quadtune-report PRIVATE quadtune-tool-support)
