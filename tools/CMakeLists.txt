# What the tools and quadtune-bench share at their edge (exit codes, the signal policy, strict
# command-line checks, mission and robust options, the progress line): one small target.
add_library(quadtune-tool-support INTERFACE)
target_include_directories(quadtune-tool-support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadtune-tool-support INTERFACE quadtune CLI11::CLI11)

# MPI ranks for quadtune-tune and quadtune-bench (tools/common/mpi_batch.hpp) when
# QUADTUNE_MPI. Link it first: Debian's Ipopt pulls in MUMPS's sequential build, whose libraries
# define stub MPI_Init/MPI_Comm_rank (rank 0 of 1); linked after them, libmpi's would lose the
# symbol lookup and every rank would think it is rank 0.
add_library(quadtune-mpi-support INTERFACE)
if(QUADTUNE_MPI)
  target_compile_definitions(quadtune-mpi-support INTERFACE QUADTUNE_MPI)
  target_link_libraries(quadtune-mpi-support INTERFACE MPI::MPI_CXX)
endif()

# quadtune-sim compiles as an object library, which takes quadtune-tool-support's usage
# requirements (headers, definitions, -fopenmp, a native build's -march) without its link line,
# so that the executable can be linked fully static (below).
add_library(quadtune-sim-objects OBJECT simulate/main.cpp)
target_link_libraries(quadtune-sim-objects PRIVATE quadtune-tool-support)
add_executable(quadtune-sim $<TARGET_OBJECTS:quadtune-sim-objects>)
add_executable(quadtune-tune tune/main.cpp)
target_link_libraries(quadtune-tune PRIVATE quadtune-mpi-support quadtune-tool-support)
add_executable(quadtune-linearize linearize/main.cpp)
target_link_libraries(quadtune-linearize PRIVATE quadtune-tool-support)
add_executable(quadtune-report report/main.cpp report/document.cpp report/sections.cpp
                               report/svg_plot.cpp)
target_link_libraries(quadtune-report PRIVATE quadtune-tool-support)

# quadtune-sim is a static executable: no dynamic loader, and no libstdc++, libm, libmvec or libc
# to map and relocate at each start: a short run's start-up is a visible share of it (figures in
# docs/benchmarks-history.md). It links libquadtune's archive and, when the
# library uses it, libmvec's (the ensemble lanes' vector sin, cos and asin); none of the shared
# libraries on quadtune's link line (glog, NLopt, Ipopt, libgomp), which a static link refuses
# and the simulation never calls: were it to call one, this link would fail on its undefined
# symbols. The reports are the same to the bit. A test checks there is no dynamic section. The
# sanitizer and fuzz builds keep the dynamic link, as their runtimes are shared libraries.
if(QUADTUNE_SANITIZE OR QUADTUNE_FUZZ)
  target_link_libraries(quadtune-sim PRIVATE quadtune-tool-support)
else()
  get_target_property(quadtune_links quadtune LINK_LIBRARIES)
  set(static_mvec "")
  if("mvec" IN_LIST quadtune_links)
    set(static_mvec mvec)
  endif()
  target_link_libraries(quadtune-sim PRIVATE $<TARGET_FILE:quadtune> ${static_mvec} m)
  target_link_options(quadtune-sim PRIVATE -static)
  add_dependencies(quadtune-sim quadtune)
  if(QUADTUNE_BUILD_TESTS)
    add_test(NAME tools-static-quadtune-sim COMMAND ${CMAKE_READELF} -d $<TARGET_FILE:quadtune-sim>)
    set_tests_properties(tools-static-quadtune-sim PROPERTIES
                         PASS_REGULAR_EXPRESSION "There is no dynamic section")
  endif()
endif()

# quadtune-linearize and quadtune-report load no C++ shared library but libstdc++ itself (ldd:
# libm, libgomp, libc). Linking the C++ runtime into them spares its loading and relocation at
# every start (quadtune-sim's default run against the hand-written loop's process went 1.25 ->
# 1.18 that way). They stay dynamic for libgomp, which Eigen's products in the linear analysis
# call. Not for the tools that use Ceres: glog's shared library brings the shared libstdc++, and
# a process would then hold two copies of it; a test per tool fails if ldd lists one for these
# two. Not under the sanitizers, whose runtimes expect the shared one.
include(CheckLinkerFlag)
check_linker_flag(CXX "-static-libstdc++" QUADTUNE_HAS_STATIC_LIBSTDCXX)
if(QUADTUNE_HAS_STATIC_LIBSTDCXX AND NOT QUADTUNE_SANITIZE AND NOT QUADTUNE_FUZZ)
  foreach(tool quadtune-linearize quadtune-report)
    target_link_options(${tool} PRIVATE -static-libstdc++ -static-libgcc)
    if(QUADTUNE_BUILD_TESTS)
      add_test(NAME tools-one-cxx-runtime-${tool} COMMAND ldd $<TARGET_FILE:${tool}>)
      set_tests_properties(tools-one-cxx-runtime-${tool} PROPERTIES
                           FAIL_REGULAR_EXPRESSION "libstdc\\+\\+")
    endif()
  endforeach()
endif()
