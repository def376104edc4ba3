cmake_minimum_required(VERSION 3.22)
project(stride VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the controllers are benchmarked and run at 1 kHz.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STRIDE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STRIDE_BUILD_TESTS "Build the unit, conformance and integration tests" ON)
option(STRIDE_BUILD_BENCHMARKS "Build the Google Benchmark binaries under tests/bench" ON)

option(STRIDE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; instruments all code)" OFF)

add_compile_options(-Wall -Wextra)
if(STRIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STRIDE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STRIDE_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(StrideHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(Threads REQUIRED)
if(STRIDE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(STRIDE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Where every binary lands, so launch scripts and tests find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(STRIDE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# Libraries first, then the processes that use them. A component folder joins the build
# as soon as it has a CMakeLists.txt.
stride_add_subdirectories(
  common/math common/model common/qp idl common/bus common/app common/interface
  plant services/perception services/mpc services/wbc services/planners sim viewer
  experiments/campaign)

if(STRIDE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
