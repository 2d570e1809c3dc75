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
