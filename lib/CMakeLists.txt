# libquadtune: the math (model, control, reference, sim, metrics) and the I/O edge (io/).
file(GLOB_RECURSE QUADTUNE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadtune STATIC ${QUADTUNE_SOURCES})
add_library(quadtune::quadtune ALIAS quadtune)
target_include_directories(quadtune PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:include>)
# A native build's instruction set is part of the headers' ABI (Eigen's alignment of fixed-size
# types, the ensemble's lane width kLaneWidth): a program built against an installed native
# libquadtune compiles with the same -march=native (a consumer without it crashed).
if(QUADTUNE_NATIVE)
  target_compile_options(quadtune INTERFACE -march=native)
endif()
target_link_libraries(quadtune PUBLIC Eigen3::Eigen Ceres::ceres NLopt::nlopt PkgConfig::IPOPT nlohmann_json::nlohmann_json
                                      OpenMP::OpenMP_CXX)
# glibc's libmvec (part of libc6-dev): vector sin, cos and asin for the ensemble lanes
# (lanes.hpp); without it the lanes call the scalar libm one by one.
find_library(QUADTUNE_MVEC_LIBRARY mvec)
if(QUADTUNE_MVEC_LIBRARY AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(quadtune PUBLIC QUADTUNE_LIBMVEC)
  target_link_libraries(quadtune PUBLIC mvec)
endif()

# The per-ISA objects (QUADTUNE_GRADIENT_KERNELS; lib/isa_objects/, cmake/QuadtuneIsaObject.cmake):
# the gradient flight, the ensemble flight and the quadrotor laws' gradient and ensemble
# instances compiled for x86-64-v3 (AVX2, FMA) and x86-64-v4 (AVX-512), picked at run time by
# gradient_kernels.cpp and ensemble_kernels.cpp on a processor that has the instructions.
# The quadrotor laws' sources (src/control/laws/, one per law): compiled into the library and
# into each per-ISA object.
file(GLOB QUADTUNE_QUADROTOR_LAW_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/control/laws/*.cpp)
# The test-only law (tests/laws/): a law added with its own files and one list entry, built into
# the library and the tools of a build that asks for it (the asan preset), never a release.
if(QUADTUNE_TEST_LAW)
  file(GLOB test_law_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/laws/*.cpp)
  target_sources(quadtune PRIVATE ${test_law_sources})
  list(APPEND QUADTUNE_QUADROTOR_LAW_SOURCES ${test_law_sources})
  target_include_directories(quadtune PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/tests>)
  target_compile_definitions(quadtune PUBLIC QUADTUNE_TEST_LAW)
endif()
if(QUADTUNE_GRADIENT_KERNELS)
  if(NOT CMAKE_LINKER OR NOT CMAKE_OBJCOPY)
    message(FATAL_ERROR "QUADTUNE_GRADIENT_KERNELS needs GNU ld and objcopy (binutils)")
  endif()
  target_compile_definitions(quadtune PRIVATE QUADTUNE_GRADIENT_KERNELS)
  include(${PROJECT_SOURCE_DIR}/cmake/QuadtuneIsaObject.cmake)
  foreach(level v3 v4)
    quadtune_add_isa_object(${level} isa_objects/gradient_entry.cpp isa_objects/ensemble_entry.cpp
                            ${QUADTUNE_QUADROTOR_LAW_SOURCES})
  endforeach()
endif()
