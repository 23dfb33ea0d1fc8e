cmake_minimum_required(VERSION 3.25)
project(pavtrainer VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PAV_WERROR "Treat compiler warnings as errors" OFF)
option(PAV_BUILD_TESTS "Build the Catch2 tests" ON)
option(PAV_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" ON)

# Warnings go on every target of ours through this interface library, not
# through global flags, so third-party code is not affected.
add_library(pav_warnings INTERFACE)
target_compile_options(pav_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                                              $<$<BOOL:${PAV_WERROR}>:-Werror>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
if(PAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# The install layout: bin/pavtrainer, its data in share/pavtrainer (trainer/session/assets.hpp looks there).
include(GNUInstallDirs)
set(PAV_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/pavtrainer)

add_subdirectory(core)
add_subdirectory(avoidance)
add_subdirectory(vehicle)
add_subdirectory(input)
add_subdirectory(haptics)
add_subdirectory(recordings)
add_subdirectory(trainer)

if(PAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/packaging.cmake)
