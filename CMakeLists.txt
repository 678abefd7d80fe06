cmake_minimum_required(VERSION 3.19)
# The one place the version is set: the library (MLSALE_VERSION), the run summaries, the CMake
# package (mlsaleConfigVersion.cmake) and mlsale.pc all take it from here.
project(mlsale VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: every number this project reports is measured on optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MLSALE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MLSALE_BUILD_BENCH "Build benchmarks in bench/" ON)
option(MLSALE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(MlsaleDependencies)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(MLSALE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib)
add_subdirectory(drivers)
# cmake --install: libraries, headers, drivers, cases, tools, the CMake package and mlsale.pc
# (docs/install.md).
include(MlsaleInstall)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(MLSALE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MLSALE_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_subdirectory(tests/fuzz)
endif()
if(MLSALE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
