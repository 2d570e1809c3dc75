# What the tools and quadtune-bench share at their edge (exit codes, the signal policy, strict
# command-line checks, mission and robust options, the progress line): one small target.
add_library(quadtune-tool-support INTERFACE)
target_include_directories(quadtune-tool-support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadtune-tool-support INTERFACE quadtune CLI11::CLI11)

# MPI ranks for quadtune-tune and quadtune-bench (issue 13, tools/common/mpi_batch.hpp) when
# QUADTUNE_MPI. Link it first: Debian's Ipopt pulls in MUMPS's sequential build, whose libraries
# define stub MPI_Init/MPI_Comm_rank (rank 0 of 1); linked after them, libmpi's would lose the
# symbol lookup and every rank would think it is rank 0.
add_library(quadtune-mpi-support INTERFACE)
if(QUADTUNE_MPI)
  target_compile_definitions(quadtune-mpi-support INTERFACE QUADTUNE_MPI)
  target_link_libraries(quadtune-mpi-support INTERFACE MPI::MPI_CXX)
endif()

add_executable(quadtune-sim simulate/main.cpp)
target_link_libraries(quadtune-sim PRIVATE quadtune-tool-support)
add_executable(quadtune-tune tune/main.cpp)
target_link_libraries(quadtune-tune PRIVATE quadtune-mpi-support quadtune-tool-support)
add_executable(quadtune-linearize linearize/main.cpp)
target_link_libraries(quadtune-linearize PRIVATE quadtune-tool-support)
add_executable(quadtune-report report/main.cpp report/document.cpp report/sections.cpp
                               report/svg_plot.cpp)
target_link_libraries(quadtune-report PRIVATE quadtune-tool-support)
