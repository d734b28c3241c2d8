cmake_minimum_required(VERSION 3.25)
project(dosator VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "DEM toolkit for the dosator capsule-filling process")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DOSATOR_NATIVE "Tune for the build machine (-march=native); off keeps binaries portable" OFF)
option(DOSATOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DOSATOR_BUILD_BENCH "Build the Google Benchmark suites" ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

add_library(dosator_warnings INTERFACE)
target_compile_options(dosator_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Wnon-virtual-dtor)
# Bitwise reproducibility across thread counts and builds of the same source: no value-changing
# floating-point optimisations. FMA contraction is kept off so that the kernels give the same bits
# whether or not the compiler decides to fuse (portable builds and -march=native agree). -fno-math-errno
# changes no value (it only stops sqrt setting errno for negative input), so sqrt is one instruction the
# compiler may move, vectorise or drop when its result is unused (both sides of a select).
add_library(dosator_fp INTERFACE)
target_compile_options(dosator_fp INTERFACE -ffp-contract=off -fno-fast-math -fno-math-errno)
if(DOSATOR_NATIVE)
  target_compile_options(dosator_fp INTERFACE -march=native)
endif()
if(DOSATOR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(engine)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analytic/CMakeLists.txt)
  add_subdirectory(analytic)
endif()
add_subdirectory(verification)
add_subdirectory(validation)
if(DOSATOR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/install.cmake)
