cmake_minimum_required(VERSION 3.25)
project(lama VERSION 0.1.0 LANGUAGES CXX)

# LAMA testbed: Lozano-Perez's 1976 mechanical assembly system as working software.
# One library target per module (see ARCHITECTURE in the README), one `lama` executable.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(LAMA_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(LAMA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LAMA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(LAMA_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(LAMA_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LamaTargets)

# Fuzzing (scripts/fuzz.sh): every library is instrumented for libFuzzer's coverage and built with
# ASan + UBSan; only the fuzz targets link libFuzzer itself.
if(LAMA_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LAMA_BUILD_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# Bullet in double precision (Debian's bullet-float64 build); only engine/physics links it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET64 IMPORTED_TARGET bullet-float64)

enable_testing()

add_subdirectory(llama_runtime)
add_subdirectory(engine)
add_subdirectory(robots)
add_subdirectory(planner)
add_subdirectory(renders)
add_subdirectory(cli)
add_subdirectory(montecarlo)
if(LAMA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LAMA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(LAMA_BUILD_FUZZ)
  add_subdirectory(tests/llama/fuzz)
endif()
