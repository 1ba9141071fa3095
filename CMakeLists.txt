cmake_minimum_required(VERSION 3.25)
project(sightline VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SIGHTLINE_WITH_DDS "Build the Fast DDS layer and tools" ON)
option(SIGHTLINE_WITH_GUI "Build the ImGui/OpenGL front end" ON)
option(SIGHTLINE_WITH_BENCH "Build the Google Benchmark targets" ON)
set(SIGHTLINE_SANITIZE "" CACHE STRING "Sanitizers: '', 'address,undefined' or 'thread'")
option(SIGHTLINE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; use with SIGHTLINE_SANITIZE)" OFF)

# Warnings for our own code only (generated and third-party code keep their own).
add_library(sightline_warnings INTERFACE)
target_compile_options(sightline_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(SIGHTLINE_SANITIZE)
  # -g1: line tables, all a sanitizer's stack trace needs, at a fraction of -g's compile time.
  add_compile_options(-fsanitize=${SIGHTLINE_SANITIZE} -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${SIGHTLINE_SANITIZE})
  if(SIGHTLINE_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

if(SIGHTLINE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in all of our code
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(core)
if(SIGHTLINE_WITH_DDS)
  add_subdirectory(idl)
  add_subdirectory(dds)
endif()
add_subdirectory(app)
add_subdirectory(tests)
if(SIGHTLINE_WITH_BENCH)
  add_subdirectory(bench)
endif()
