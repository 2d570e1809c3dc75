# quadtune_add_isa_object(LEVEL SOURCE...): SOURCE compiled for x86-64-LEVEL (v3: AVX2 and FMA;
# v4: AVX-512) into one relocatable object of libquadtune.a whose only global symbols are its two
# entries, quadtune_fly_gradient_x86_64_LEVEL and quadtune_fly_ensemble_x86_64_LEVEL.
#
# Without FMA contraction, so that every operation rounds as in the portable build. The objects
# become one (ld -r; --force-group-allocation turns the COMDAT groups of inline functions into
# plain sections) in which every other symbol is made local (objcopy), so that the linker can
# never pick a function compiled for the wider set for the portable code's calls. With tests, a
# ctest check that it is so (cmake/check_gradient_kernel.cmake).
function(quadtune_add_isa_object level)
  set(kernel quadtune_gradient_x86_64_${level})
  set(gradient_entry quadtune_fly_gradient_x86_64_${level})
  set(ensemble_entry quadtune_fly_ensemble_x86_64_${level})
  add_library(${kernel} OBJECT ${ARGN})
  target_include_directories(${kernel} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  # The library's other include directories (the test-only law's, with QUADTUNE_TEST_LAW).
  target_include_directories(${kernel}
                             PRIVATE $<TARGET_PROPERTY:quadtune,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(${kernel} PRIVATE Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json)
  target_compile_options(${kernel} PRIVATE -march=x86-64-${level} -mtune=generic
                                           -ffp-contract=off -fno-gnu-unique)
  target_compile_definitions(${kernel} PRIVATE QUADTUNE_ISA_OBJECT
                                               QUADTUNE_GRADIENT_ENTRY=${gradient_entry}
                                               QUADTUNE_ENSEMBLE_ENTRY=${ensemble_entry})
  # The library's public definitions (QUADTUNE_LIBMVEC, ...): the object sees the headers as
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
    COMMAND ${CMAKE_OBJCOPY} --keep-global-symbol=${gradient_entry}
            --keep-global-symbol=${ensemble_entry} ${partial} ${object}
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
                     -DOBJECT=${object} -DENTRIES=${gradient_entry},${ensemble_entry}
                     -P ${PROJECT_SOURCE_DIR}/cmake/check_gradient_kernel.cmake)
  endif()
endfunction()
