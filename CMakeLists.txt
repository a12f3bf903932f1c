cmake_minimum_required(VERSION 3.25)
project(tricert VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Certifies the state-constrained flight controller of a tilt-rotor tricopter")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRICERT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TRICERT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TRICERT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TRICERT_FUZZ "Build the libFuzzer targets (clang; every library with the fuzzer's coverage and ASan + UBSan)" OFF)
# The host controller also instantiated on the analysis types (common/scalars.h: the interval,
# MPFR, and firmware/'s fixed point and float32 error enclosure): the tests and the firmware
# numerics analysis (`tricert numerics`, firmware/) need them. The flight list is double,
# float; the freestanding check and the Cortex-M7 build never see the others. Always on for
# the host build (one configuration: the binary's numerics command needs it).
set(TRICERT_EXTENDED_SCALARS ON)

# Floating-point contraction is pinned everywhere (doc 05: the firmware comparison needs it).
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
if(TRICERT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRICERT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TRICERT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TRICERT_SANITIZE OR TRICERT_FUZZ)
  # Under ASan, Eigen stops trusting glibc's 16-byte malloc alignment and switches to its own
  # offset-prefixed allocator, while Debian's libpagmo (built without ASan) allocates the Eigen
  # members of pagmo::cmaes with plain malloc: the destructor inlined in our code then frees
  # them the other way (a heap-buffer-overflow in handmade_aligned_free). Keep the library's
  # choice, which is true on x86-64 glibc and in ASan's allocator (both align to 16).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
# CGAL::CGAL (adds -frounding-math): linked by tricert_attainability alone (verify/).
find_package(CGAL 5.5 REQUIRED)
# montecarlo/: falsification by CMA-ES (its headers include Eigen).
find_package(Pagmo REQUIRED)
# montecarlo/: campaigns across Open MPI ranks (doc 04 "Scale"). On by default when MPI is
# found; the binary built with it still runs without mpirun (MPI is joined only under it),
# and -DTRICERT_MPI=OFF builds without MPI at all.
find_package(MPI QUIET COMPONENTS CXX)
option(TRICERT_MPI "Distributed Monte-Carlo campaigns with MPI (Open MPI)" ${MPI_CXX_FOUND})
if(TRICERT_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(controller)
add_subdirectory(sim)
add_subdirectory(verify)
add_subdirectory(firmware)
add_subdirectory(montecarlo)
add_subdirectory(optimize)
add_subdirectory(reports)
add_subdirectory(tools/tricert)

if(TRICERT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRICERT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TRICERT_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
