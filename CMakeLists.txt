cmake_minimum_required(VERSION 3.25)
project(curvetrace VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CT_WERROR "Treat warnings as errors (on in CI)" OFF)
option(CT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CT_BUILD_TESTS "Build the test suite" ON)
option(CT_BUILD_BENCH "Build the benchmarks" ON)
option(CT_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments every library)" OFF)
# The OpenImageIO code as a module loaded on first use (src/image/image_module.h), so that
# processes which never touch an image start in milliseconds. OFF links it into ct_image,
# the default of the fuzz build: libFuzzer's coverage of code loaded after start-up is
# unreliable.
if(CT_FUZZ)
  set(_ct_image_module_default OFF)
else()
  set(_ct_image_module_default ON)
endif()
option(CT_IMAGE_MODULE "Load the OpenImageIO backend with dlopen on first use (else link it in)"
       ${_ct_image_module_default})

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)

add_subdirectory(src/curves)
add_subdirectory(src/scene)
add_subdirectory(src/geometry)
add_subdirectory(src/render)
add_subdirectory(src/image)
add_subdirectory(src/cli)

if(CT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Fuzz entry points: libFuzzer binaries with CT_FUZZ, else plain replay programs
# run by CTest over the checked-in seeds and regression inputs.
if(CT_FUZZ OR CT_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
