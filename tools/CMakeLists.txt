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

# quadtune-sim, quadtune-linearize and quadtune-report load no C++ shared library but libstdc++
# itself (ldd: libm, libgomp, libc). Linking the C++ runtime into them spares its loading and
# relocation at every start: quadtune-sim's default run against the hand-written loop's process
# 1.25 -> 1.18 (issue 15, README Benchmarks). Not for the tools that use Ceres: glog's shared
# library brings the shared libstdc++, and a process would then hold two copies of it; a test
# per tool fails if ldd lists one for these three. Not under the sanitizers, whose runtimes
# expect the shared one.
include(CheckLinkerFlag)
check_linker_flag(CXX "-static-libstdc++" QUADTUNE_HAS_STATIC_LIBSTDCXX)
if(QUADTUNE_HAS_STATIC_LIBSTDCXX AND NOT QUADTUNE_SANITIZE AND NOT QUADTUNE_FUZZ)
  foreach(tool quadtune-sim quadtune-linearize quadtune-report)
    target_link_options(${tool} PRIVATE -static-libstdc++ -static-libgcc)
    if(QUADTUNE_BUILD_TESTS)
      add_test(NAME tools-one-cxx-runtime-${tool} COMMAND ldd $<TARGET_FILE:${tool}>)
      set_tests_properties(tools-one-cxx-runtime-${tool} PROPERTIES
                           FAIL_REGULAR_EXPRESSION "libstdc\\+\\+")
    endif()
  endforeach()
endif()
