cmake_minimum_required(VERSION 3.25)
project(quadtune VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(QUADTUNE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(QUADTUNE_BUILD_TESTS "Build the Catch2 tests" ON)
option(QUADTUNE_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(QUADTUNE_PYTHON "Build the Python package (pybind11; Debian pybind11-dev)" ON)
option(QUADTUNE_BUILD_TOOLS "Build the command-line tools and quadtune-bench" ON)
option(QUADTUNE_FUZZ "Build the libFuzzer targets (clang; ASan + UBSan)" OFF)
option(QUADTUNE_TEST_LAW "Build the test-only law of tests/laws/ into the library and tools" OFF)
# MPI (Open MPI: Debian libopenmpi-dev, openmpi-bin): on when found, unless switched off.
find_package(MPI COMPONENTS CXX QUIET)
option(QUADTUNE_MPI "Spread quadtune-bench and quadtune-tune over MPI ranks (mpirun, srun)"
       ${MPI_CXX_FOUND})
# -march=native: for a build that runs where it was built (AVX2/AVX-512 on this
# machine); the portable default runs on any x86-64 and is what CI tests.
option(QUADTUNE_NATIVE "Optimise for this machine's processor (-march=native)" OFF)
# The tuner's exact gradients also compiled for AVX2 and AVX-512 and picked at run time
# (lib/isa_objects/): x86-64 with GCC and GNU binutils, in a portable build without
# the sanitizers (a native build's own Jets are already as wide as its registers).
set(QUADTUNE_GRADIENT_KERNELS_DEFAULT OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND NOT QUADTUNE_NATIVE AND NOT QUADTUNE_SANITIZE AND NOT QUADTUNE_FUZZ)
  set(QUADTUNE_GRADIENT_KERNELS_DEFAULT ON)
endif()
option(QUADTUNE_GRADIENT_KERNELS "Gradient kernels for x86-64-v3 and -v4, chosen at run time"
       ${QUADTUNE_GRADIENT_KERNELS_DEFAULT})

# Every dependency is a Debian package installed by scripts/install-deps; nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)          # ceres::Jet for exact Jacobians and gradients
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_compile_options(-Wall -Wextra -Wpedantic)
# -fno-math-errno lets sin/cos pairs fuse into sincos and sqrt inline; unlike -ffast-math it
# keeps IEEE semantics, NaN and infinity (failure detection needs them).
add_compile_options(-fno-math-errno)
if(QUADTUNE_NATIVE)
  add_compile_options(-march=native)
  # GCC 12's AVX-512 intrinsics pass a deliberately undefined merge operand (`__m512d __Y = __Y`),
  # which -Wuninitialized reports wherever Eigen's or the lanes' AVX-512 code is inlined: about
  # 800 false warnings a native build (GCC bug 105593). The portable build, which CI runs, keeps
  # both warnings.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endif()
# GCC's generic x86-64 tuning zeroes a fixed-size block of more than 128 bytes with `rep stosq`,
# which takes tens of cycles to start. Every ceres::Jet<double, 18> that an Eigen state
# default-constructs zeroes its 144 bytes of derivatives, so the portable PID gradient spent
# about a third of its time there. Vector stores up to 2 KiB instead (docs/benchmarks.md).
# Only how memory is cleared changes.
# Copies likewise: a native build tuned for AMD Zen 1 (-march=native picks -mtune=znver1) copied
# each Jet's 160 bytes of derivatives with a call to memcpy, 20 % of the native PID gradient's
# time on such a processor; vector moves up to 2 KiB instead (docs/benchmarks.md). Only how
# memory is copied changes.
include(CheckCXXCompilerFlag)
foreach(operation MEMSET MEMCPY)
  string(TOLOWER ${operation} name)
  set(flag "-m${name}-strategy=vector_loop:2048:noalign,libcall:-1:noalign")
  check_cxx_compiler_flag("${flag}" QUADTUNE_HAS_${operation}_STRATEGY)
  if(QUADTUNE_HAS_${operation}_STRATEGY)
    add_compile_options("${flag}")
  endif()
endforeach()
if(QUADTUNE_FUZZ)
  # Coverage instrumentation for libFuzzer everywhere; the targets link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(QUADTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# No -ffast-math anywhere: failure detection relies on non-finite checks (std::isfinite).

if(QUADTUNE_PYTHON)
  # The extension module links the static library into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

if(QUADTUNE_BUILD_TESTS OR QUADTUNE_FUZZ)
  enable_testing()
endif()
add_subdirectory(lib)
if(QUADTUNE_BUILD_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(benchmarks)  # quadtune-bench always; the micro-benchmarks if the option is on
endif()
if(QUADTUNE_PYTHON)
  add_subdirectory(python)
endif()
if(QUADTUNE_FUZZ)
  add_subdirectory(fuzz)
endif()

# The installable package: headers, library, tools and quadtuneConfig.cmake, so that another
# project can find_package(quadtune CONFIG) and link quadtune::quadtune.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS quadtune EXPORT quadtuneTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY lib/include/quadtune DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(QUADTUNE_BUILD_TOOLS)
  install(TARGETS quadtune-sim quadtune-tune quadtune-linearize quadtune-report quadtune-bench
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT quadtuneTargets NAMESPACE quadtune::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadtune)
configure_package_config_file(cmake/quadtuneConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/quadtuneConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadtune)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/quadtuneConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/quadtuneConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/quadtuneConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadtune)
if(QUADTUNE_BUILD_TESTS)
  add_subdirectory(tests)
  # MPI: 2 ranks write what one process writes; an interrupted MPI run leaves a
  # whole report; a lost rank ends the job and leaves nothing.
  if(QUADTUNE_MPI AND QUADTUNE_BUILD_TOOLS)
    foreach(mode equal interrupt rank-lost)
      add_test(NAME mpi-${mode}
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test-mpi ${mode}
                       $<TARGET_FILE:quadtune-bench> $<TARGET_FILE:quadtune-tune>
                       ${MPIEXEC_EXECUTABLE})
      # One MPI job at a time (each takes both ranks' cores and times its signals), and a
      # bound on each (the script also bounds every wait).
      set_tests_properties(mpi-${mode} PROPERTIES RESOURCE_LOCK mpi TIMEOUT 900)
    endforeach()
  endif()
  # The installed package builds a consumer project (not under the sanitizers: the consumer
  # would need their runtime).
  if(NOT QUADTUNE_SANITIZE)
    add_test(NAME install-and-consume
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test-install ${CMAKE_BINARY_DIR}
                     ${Python_EXECUTABLE})
  endif()
endif()
