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

# The kernels (QUADTUNE_GRADIENT_KERNELS; lib/gradient_module/): the gradient flight, the
# ensemble flight (4 or 8 lanes) and the laws' gradient and ensemble instantiations compiled for
# x86-64-v3 (AVX2, FMA) and x86-64-v4 (AVX-512), without FMA contraction so that every operation
# rounds as in the portable build. Each level's objects become one relocatable object (ld -r;
# --force-group-allocation turns the COMDAT groups of inline functions into plain sections) in
# which every symbol but the two entries is made local (objcopy), so no function compiled for
# AVX2 or AVX-512 can be chosen by the linker for the portable code's calls. The object goes into
# libquadtune.a; gradient_kernels.cpp and ensemble_kernels.cpp call its entries on a processor
# that has the instructions.
if(QUADTUNE_GRADIENT_KERNELS)
  if(NOT CMAKE_LINKER OR NOT CMAKE_OBJCOPY)
    message(FATAL_ERROR "QUADTUNE_GRADIENT_KERNELS needs GNU ld and objcopy (binutils)")
  endif()
  target_compile_definitions(quadtune PRIVATE QUADTUNE_GRADIENT_KERNELS)
  foreach(level v3 v4)
    set(kernel quadtune_gradient_x86_64_${level})
    add_library(${kernel} OBJECT gradient_module/gradient_module.cpp
                                 gradient_module/ensemble_entry.cpp src/control/cascade_pid.cpp
                                 src/control/backstepping.cpp src/control/adaptive_backstepping.cpp)
    target_include_directories(${kernel} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${kernel} PRIVATE Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json)
    target_compile_options(${kernel} PRIVATE -march=x86-64-${level} -mtune=generic
                                             -ffp-contract=off -fno-gnu-unique)
    target_compile_definitions(${kernel} PRIVATE QUADTUNE_GRADIENT_MODULE
                                                 QUADTUNE_GRADIENT_ENTRY=quadtune_fly_gradient_x86_64_${level}
                                                 QUADTUNE_ENSEMBLE_ENTRY=quadtune_fly_ensemble_x86_64_${level})
    # The library's public definitions (QUADTUNE_LIBMVEC, ...): the kernels see the headers as
    # every user of the library does.
    target_compile_definitions(${kernel}
                               PRIVATE $<TARGET_PROPERTY:quadtune,INTERFACE_COMPILE_DEFINITIONS>)
    if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${kernel} PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
    endif()
    set(partial ${CMAKE_CURRENT_BINARY_DIR}/${kernel}.partial.o)
    set(object ${CMAKE_CURRENT_BINARY_DIR}/${kernel}.o)
    add_custom_command(
      OUTPUT ${object}
      COMMAND ${CMAKE_LINKER} -r --force-group-allocation -o ${partial} $<TARGET_OBJECTS:${kernel}>
      COMMAND ${CMAKE_OBJCOPY} --keep-global-symbol=quadtune_fly_gradient_x86_64_${level}
              --keep-global-symbol=quadtune_fly_ensemble_x86_64_${level} ${partial} ${object}
      DEPENDS ${kernel} $<TARGET_OBJECTS:${kernel}>
      COMMAND_EXPAND_LISTS
      COMMENT "Kernel ${level}: one object, every symbol but its two entries local")
    set_source_files_properties(${object} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
    target_sources(quadtune PRIVATE ${object})
    if(QUADTUNE_BUILD_TESTS)
      # Its only global symbols are the two entries, and the static initialisers the loader runs
      # (<iostream>'s, from ceres/jet.h) use no instruction of the wider set.
      add_test(NAME gradient-kernel-${level}-isolated
               COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJDUMP=${CMAKE_OBJDUMP}
                       -DOBJECT=${object} -DENTRIES=quadtune_fly_gradient_x86_64_${level},quadtune_fly_ensemble_x86_64_${level}
                       -P ${PROJECT_SOURCE_DIR}/cmake/check_gradient_kernel.cmake)
    endif()
  endforeach()
endif()
