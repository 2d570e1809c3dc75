# libquadtune: the math (model, control, reference, sim, metrics) and the I/O edge (io/).
file(GLOB_RECURSE QUADTUNE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadtune STATIC ${QUADTUNE_SOURCES})
add_library(quadtune::quadtune ALIAS quadtune)
target_include_directories(quadtune PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:include>)
target_link_libraries(quadtune PUBLIC Eigen3::Eigen Ceres::ceres NLopt::nlopt PkgConfig::IPOPT nlohmann_json::nlohmann_json
                                      OpenMP::OpenMP_CXX)
